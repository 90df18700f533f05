// Radiance RGBE (.hdr) through stb_image / stb_image_write.
#include <stb_image.h>
#include <stb_image_write.h>

#include <cstring>

#include "io/atomic_file.hpp"
#include "io/stb_codec.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

Image read_radiance_hdr(const std::string& path) {
  const std::vector<unsigned char> bytes = io::read_bytes(path);
  if (bytes.size() < 2 || bytes[0] != '#' || bytes[1] != '?' ||
      !stbi_is_hdr_from_memory(bytes.data(), static_cast<int>(bytes.size()))) {
    throw IoError(path, "not a Radiance .hdr file (no #?RADIANCE or #?RGBE signature)");
  }
  io::StbDecoded decoded = io::stb_decode(path, bytes, true, "Radiance .hdr");
  Image image(decoded.width, decoded.height, 3);
  image.data = std::move(decoded.floats);
  return image;
}

void write_radiance_hdr(const std::string& path, const Image& image) {
  check_dimensions(path, image.width, image.height);
  std::vector<float> rgb(image.pixels() * 3);
  for (size_t i = 0; i < image.pixels(); ++i) std::memcpy(&rgb[3 * i], image.pixel(i), 3 * sizeof(float));
  std::vector<unsigned char> bytes;
  if (!stbi_write_hdr_to_func(io::append_to_bytes, &bytes, image.width, image.height, 3, rgb.data())) {
    throw IoError(path, "cannot encode Radiance .hdr data");
  }
  io::write_bytes_atomically(path, bytes);
}

}  // namespace tonemap
