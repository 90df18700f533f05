#include "texture_image.hpp"

#include <stb/stb_image.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>

#include "tonemap/encode.hpp"
#include "tonemap/io.hpp"

namespace hdrterrain {
namespace {

bool is_jpeg(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[3] = {};
  in.read(reinterpret_cast<char*>(magic), 3);
  return in && magic[0] == 0xFF && magic[1] == 0xD8 && magic[2] == 0xFF;
}

terrain::ColourImage read_jpeg(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  int w = 0, h = 0, channels = 0;
  const std::unique_ptr<unsigned char, void (*)(void*)> pixels(
      stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &channels, 3),
      stbi_image_free);
  if (!pixels)
    throw tonemap::IoError(path, std::string("corrupt JPEG (") + stbi_failure_reason() + ")");
  tonemap::check_dimensions(path, w, h);
  terrain::ColourImage out{path, w, h, {}};
  out.rgb.assign(pixels.get(), pixels.get() + static_cast<size_t>(w) * h * 3);
  return out;
}

}  // namespace

terrain::ColourImage read_colour_image(const std::string& path) {
  if (is_jpeg(path)) return read_jpeg(path);
  const tonemap::Image im = tonemap::read_image(path);
  terrain::ColourImage out{path, im.width, im.height, {}};
  out.rgb.resize(im.pixels() * 3);
  for (size_t i = 0; i < im.pixels(); ++i) {
    const float* p = im.pixel(i);
    for (int c = 0; c < 3; ++c) {
      const float linear = im.channels >= 3 ? p[c] : p[0];  // Y and YA: grey
      out.rgb[i * 3 + c] = static_cast<float>(
          255 * tonemap::srgb_encode(std::clamp(static_cast<double>(linear), 0.0, 1.0)));
    }
  }
  return out;
}

}  // namespace hdrterrain
