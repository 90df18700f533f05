// 8-bit PNG through stb_image / stb_image_write.
#include <stb_image_write.h>

#include "io/atomic_file.hpp"
#include "io/stb_codec.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

Image read_png(const std::string& path) {
  const std::vector<unsigned char> bytes = io::read_bytes(path);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || !std::equal(kSignature, kSignature + 8, bytes.begin())) {
    throw IoError(path, "not a PNG file");
  }
  const io::StbDecoded decoded = io::stb_decode(path, bytes, "PNG");
  const bool grey = decoded.channels <= 2;
  const bool alpha = decoded.channels == 2 || decoded.channels == 4;
  // Straight to float through a table: one lookup a sample, no double-precision copy.
  float srgb_to_linear[256];
  for (int v = 0; v < 256; ++v) srgb_to_linear[v] = static_cast<float>(srgb_decode(v / 255.0));
  Image image(decoded.width, decoded.height, alpha ? 4 : 3);
  for (size_t i = 0; i < image.pixels(); ++i) {
    const unsigned char* src = &decoded.bytes[i * decoded.channels];
    float* dst = image.pixel(i);
    for (int c = 0; c < 3; ++c) dst[c] = srgb_to_linear[grey ? src[0] : src[c]];
    if (alpha) dst[3] = src[decoded.channels - 1] / 255.0f;
  }
  return image;
}

void write_png(const std::string& path, const Image8& image) {
  check_dimensions(path, image.width, image.height);
  std::vector<unsigned char> bytes;
  if (!stbi_write_png_to_func(io::append_to_bytes, &bytes, image.width, image.height,
                              image.channels, image.data.data(), image.width * image.channels)) {
    throw IoError(path, "cannot encode PNG data");
  }
  io::write_bytes_atomically(path, bytes);
}

}  // namespace tonemap
