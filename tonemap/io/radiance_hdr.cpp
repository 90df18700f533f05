// Radiance RGBE (.hdr) through stb_image / stb_image_write.
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "io/atomic_file.hpp"
#include "io/stb_codec.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

namespace {

// stb_image (as Debian ships it) loops forever on a run-length count of 0, which a corrupt
// or truncated file produces (stb reads zeros past the end). Walk the scanline structure
// the way stb will decode it and refuse such files first.
void check_scanlines(const std::string& path, const std::vector<unsigned char>& bytes, int width,
                     int height) {
  if (width < 8 || width >= 32768) return;  // flat pixels: stb reads a fixed amount
  // The header ends with an empty line; the resolution line follows.
  size_t pos = 0;
  bool previous_empty = false;
  for (;;) {
    const size_t eol = std::find(bytes.begin() + pos, bytes.end(), '\n') - bytes.begin();
    if (eol >= bytes.size()) throw IoError(path, "truncated Radiance .hdr header");
    const bool empty = eol == pos;
    pos = eol + 1;
    if (previous_empty) break;  // that was the resolution line
    previous_empty = empty;
  }
  auto byte = [&](size_t at) -> int {
    if (at >= bytes.size()) throw IoError(path, "truncated Radiance .hdr file");
    return bytes[at];
  };
  for (int y = 0; y < height; ++y) {
    if (byte(pos) != 2 || byte(pos + 1) != 2 || (byte(pos + 2) & 0x80))
      return;                                                     // flat from here on
    if (((byte(pos + 2) << 8) | byte(pos + 3)) != width) return;  // stb reports it
    pos += 4;
    for (int channel = 0; channel < 4; ++channel) {
      for (int x = 0; x < width;) {
        const int count = byte(pos);
        if (count == 0)
          throw IoError(path, "corrupt Radiance .hdr data (zero run length in row " +
                                  std::to_string(y) + ")");
        const int run = count > 128 ? count - 128 : count;
        if (run > width - x) return;  // stb reports it
        pos += count > 128 ? 2 : 1 + static_cast<size_t>(count);
        x += run;
      }
    }
  }
  if (pos > bytes.size()) throw IoError(path, "truncated Radiance .hdr file");
}

}  // namespace

Image read_radiance_hdr(const std::string& path) {
  const std::vector<unsigned char> bytes = io::read_bytes(path);
  if (bytes.size() > static_cast<size_t>(INT32_MAX))
    throw IoError(path, "file too large (over 2 GiB)");
  if (bytes.size() < 2 || bytes[0] != '#' || bytes[1] != '?' ||
      !stbi_is_hdr_from_memory(bytes.data(), static_cast<int>(bytes.size()))) {
    throw IoError(path, "not a Radiance .hdr file (no #?RADIANCE or #?RGBE signature)");
  }
  int width = 0, height = 0, channels = 0;
  if (!stbi_info_from_memory(bytes.data(), static_cast<int>(bytes.size()), &width, &height,
                             &channels)) {
    throw IoError(path,
                  std::string("corrupt Radiance .hdr header (") + stbi_failure_reason() + ")");
  }
  check_dimensions(path, width, height);
  // stb_image decodes into one allocation of at most 2^31 bytes of float RGB.
  if (static_cast<unsigned long long>(width) * height * 3 * sizeof(float) >
      static_cast<unsigned long long>(INT32_MAX)) {
    throw IoError(path, "image too large for the Radiance reader (" + std::to_string(width) + "x" +
                            std::to_string(height) + "; at most 178956970 pixels)");
  }
  check_scanlines(path, bytes, width, height);
  io::StbDecoded decoded = io::stb_decode(path, bytes, true, "Radiance .hdr");
  Image image(decoded.width, decoded.height, 3);
  image.data = std::move(decoded.floats);
  return image;
}

void write_radiance_hdr(const std::string& path, const Image& image) {
  check_dimensions(path, image.width, image.height);
  std::vector<float> rgb(image.pixels() * 3);
  for (size_t i = 0; i < image.pixels(); ++i)
    std::memcpy(&rgb[3 * i], image.pixel(i), 3 * sizeof(float));
  std::vector<unsigned char> bytes;
  if (!stbi_write_hdr_to_func(io::append_to_bytes, &bytes, image.width, image.height, 3,
                              rgb.data())) {
    throw IoError(path, "cannot encode Radiance .hdr data");
  }
  io::write_bytes_atomically(path, bytes);
}

}  // namespace tonemap
