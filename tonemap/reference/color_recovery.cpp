#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tonemap/reference.hpp"

namespace tonemap {

void recover_color(const float* in, int channels, double lw, double ld, double saturation,
                   double* out) {
  for (int c = 0; c < 3; ++c) {
    // A black pixel has no colour to recover: it stays black (Ld is 0 there too). A burnt-out
    // Ld (the largest float) times a channel's factor (C / Lw)^saturation > 1 would pass the
    // float range of every output format: each channel stops at the largest float.
    out[c] = lw > 0 ? std::min(std::pow(sanitize_sample(in[c]) / lw, saturation) * ld,
                               double{std::numeric_limits<float>::max()})
                    : 0.0;
  }
  if (channels == 4) out[3] = sanitize_sample(in[3]);
}

ImageD color_recovery(const Image& image, const Plane& world_luminance,
                      const Plane& display_luminance, double saturation) {
  if (world_luminance.pixels() != image.pixels() || display_luminance.pixels() != image.pixels()) {
    throw std::invalid_argument("color_recovery: image and luminance sizes differ");
  }
  ImageD out(image.width, image.height, image.channels);
  for (size_t i = 0; i < image.pixels(); ++i) {
    recover_color(image.pixel(i), image.channels, world_luminance.data[i],
                  display_luminance.data[i], saturation, out.pixel(i));
  }
  return out;
}

}  // namespace tonemap
