#include "tonemap/encode.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "reference/hash.hpp"

namespace tonemap {

double srgb_encode(double linear) {
  const double v = std::clamp(std::isnan(linear) ? 0.0 : linear, 0.0, 1.0);
  if (v == 1.0) return 1.0;  // the formula gives 1 - 2^-53
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

double srgb_decode(double encoded) {
  const double v = std::clamp(std::isnan(encoded) ? 0.0 : encoded, 0.0, 1.0);
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

double dither_noise(int x, int y, int channel, unsigned seed) {
  const std::uint32_t pixel =
      hash32(static_cast<std::uint32_t>(x) ^ hash32(static_cast<std::uint32_t>(y) ^ seed));
  const std::uint32_t h = hash32(pixel + static_cast<std::uint32_t>(channel));
  // Triangular PDF on (-1, 1): the sum of two uniforms, h's 16-bit halves, centred.
  return ((h & 0xffffU) + (h >> 16) + 1.0) / 65536.0 - 1.0;
}

void encode_srgb8_row(const double* linear, int width, int channels, int y, bool dither,
                      unsigned seed, std::uint8_t* out) {
  for (int x = 0; x < width; ++x) {
    for (int c = 0; c < channels; ++c) {
      const double v = linear[x * channels + c];
      double encoded = c < 3 ? srgb_encode(v) : std::clamp(std::isnan(v) ? 0.0 : v, 0.0, 1.0);
      encoded *= 255.0;
      if (dither) encoded += dither_noise(x, y, c, seed);
      out[x * channels + c] = static_cast<std::uint8_t>(std::clamp(std::lround(encoded), 0L, 255L));
    }
  }
}

Image8 encode_srgb8(const ImageD& linear, bool dither, unsigned seed) {
  Image8 out(linear.width, linear.height, linear.channels);
  for (int y = 0; y < linear.height; ++y) {
    encode_srgb8_row(&linear.at(0, y), linear.width, linear.channels, y, dither, seed,
                     &out.at(0, y));
  }
  return out;
}

ImageD decode_srgb8(const Image8& encoded) {
  ImageD out(encoded.width, encoded.height, encoded.channels);
  for (size_t i = 0; i < encoded.data.size(); ++i) {
    const double v = encoded.data[i] / 255.0;
    out.data[i] = (i % encoded.channels) < 3 ? srgb_decode(v) : v;
  }
  return out;
}

}  // namespace tonemap
