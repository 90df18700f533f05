#include <cmath>
#include <stdexcept>

#include "tonemap/reference.hpp"

namespace tonemap {

ImageD color_recovery(const Image& image, const Plane& world_luminance,
                      const Plane& display_luminance, double saturation) {
  if (world_luminance.pixels() != image.pixels() || display_luminance.pixels() != image.pixels()) {
    throw std::invalid_argument("color_recovery: image and luminance sizes differ");
  }
  ImageD out(image.width, image.height, image.channels);
  for (size_t i = 0; i < image.pixels(); ++i) {
    const float* in = image.pixel(i);
    double* dst = out.pixel(i);
    const double lw = world_luminance.data[i];
    const double ld = display_luminance.data[i];
    for (int c = 0; c < 3; ++c) {
      // A black pixel has no colour to recover: it stays black (Ld is 0 there too).
      dst[c] = lw > 0 ? std::pow(sanitize_sample(in[c]) / lw, saturation) * ld : 0.0;
    }
    if (image.has_alpha()) dst[3] = sanitize_sample(in[3]);
  }
  return out;
}

}  // namespace tonemap
