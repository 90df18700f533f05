#include "tonemap/gamma_ramp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tonemap {

namespace {

// The sRGB curve and its inverse extended past 1 along the power segment, as the GPU decodes
// its input (luminance.glsl's srgb_decoded_input).
double encode_extended(double v) {
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}
double decode_extended(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

}  // namespace

bool GammaRamp::identity() const {
  const int n = size();
  for (int c = 0; c < 3; ++c) {
    const std::vector<std::uint16_t>& entries = channel(c);
    for (int i = 0; i < n; ++i) {
      if (std::abs(entries[i] - 65535.0 * i / (n - 1)) > 1.0) return false;
    }
  }
  return true;
}

double GammaRamp::at(int c, double v) const {
  if (!(v >= 0.0)) return v;
  const std::vector<std::uint16_t>& entries = channel(c);
  const int n = size();
  if (v >= 1.0) return entries[n - 1] / 65535.0 * v;
  const double position = v * (n - 1);
  const int i = std::min(static_cast<int>(position), n - 2);
  const double f = position - i;
  return ((1.0 - f) * entries[i] + f * entries[i + 1]) / 65535.0;
}

GammaRamp GammaRamp::from_gamma(double red, double green, double blue, int size) {
  if (!(red > 0 && green > 0 && blue > 0) || size < 2)
    throw std::invalid_argument("GammaRamp::from_gamma: exponents must be > 0, size >= 2");
  GammaRamp ramp;
  const double gamma[3] = {red, green, blue};
  for (int c = 0; c < 3; ++c) {
    std::vector<std::uint16_t>& entries = ramp.channel(c);
    entries.resize(static_cast<size_t>(size));
    for (int i = 0; i < size; ++i) {
      const double v = std::pow(static_cast<double>(i) / (size - 1), 1.0 / gamma[c]);
      entries[i] = static_cast<std::uint16_t>(std::lround(v * 65535.0));
    }
  }
  return ramp;
}

void apply_gamma_ramp(Image& image, const GammaRamp& ramp, bool srgb_input) {
  if (ramp.empty()) return;
  if (!ramp.well_formed())
    throw std::invalid_argument("apply_gamma_ramp: the channels need the same size, >= 2");
  const int channels = std::min(image.channels, 3);
  for (size_t i = 0; i < image.pixels(); ++i) {
    float* p = image.pixel(i);
    for (int c = 0; c < channels; ++c) {
      const double v = p[c];
      if (!std::isfinite(v) || v < 0.0) continue;  // as they are: the pipeline sanitises them
      p[c] = static_cast<float>(srgb_input ? ramp.at(c, v)
                                           : decode_extended(ramp.at(c, encode_extended(v))));
    }
  }
}

}  // namespace tonemap
