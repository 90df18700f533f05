#include <cmath>
#include <limits>

#include "tonemap/reference.hpp"

namespace tonemap {

double sanitize_sample(float value) {
  if (std::isnan(value)) return 0.0;
  if (std::isinf(value)) return value > 0 ? std::numeric_limits<float>::max() : 0.0;
  return value < 0 ? 0.0 : value;
}

void count_sanitized(float value, SanitizeCounts& counts) {
  if (std::isnan(value)) {
    ++counts.nan;
  } else if (std::isinf(value)) {
    ++(value > 0 ? counts.positive_infinity : counts.negative_infinity);
  } else if (value < 0) {
    ++counts.negative;
  }
}

Plane luminance(const Image& image, SanitizeCounts* counts) {
  Plane out(image.width, image.height, 1);
  for (size_t i = 0; i < image.pixels(); ++i) {
    const float* p = image.pixel(i);
    if (counts) {
      for (int c = 0; c < 3; ++c) count_sanitized(p[c], *counts);
    }
    out.data[i] = pixel_luminance(p);
  }
  return out;
}

}  // namespace tonemap
