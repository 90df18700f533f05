#include "tonemap/expand.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tonemap/encode.hpp"
#include "tonemap/reference.hpp"

namespace tonemap {

namespace {

double display_value(float v) {
  if (std::isnan(v)) return 0.0;
  return std::clamp(static_cast<double>(v), 0.0, 1.0);  // +Inf: 1, as display white
}

// What a finite channel holds past display white: over-bright lighting, a texture pack's
// radiance, in units of that white (linear: nothing encodes it).
double over_white(float v) {
  return std::isfinite(v) && v > 1.0f ? static_cast<double>(v) - 1.0 : 0.0;
}

// 2 / (sqrt((1 - Ld)^2 + 4 Ld / W^2) + 1 - Ld) = L / Ld: the conjugate of the textbook root
// (W^2 / 2)(Ld - 1 + sqrt(...)), whose two terms cancel for Ld below 1 and a large W.
double root_over_ld(double ld, double white) {
  const double rest = 1.0 - ld;
  return 2.0 / (std::sqrt(rest * rest + 4.0 * ld / (white * white)) + rest);
}

double clamped(double ld) {
  return std::isnan(ld) ? 0.0 : std::clamp(ld, 0.0, 1.0);
}

}  // namespace

double inverse_reinhard(double ld, double white) {
  const double d = clamped(ld);
  return d * root_over_ld(d, white);
}

double expansion_ratio(double ld, const Expansion& expansion) {
  return expansion.peak / expansion.white * root_over_ld(clamped(ld), expansion.white);
}

Image expand(const Image& display, const Expansion& expansion, bool srgb_input) {
  Image out(display.width, display.height, display.channels);
  for (size_t i = 0; i < display.pixels(); ++i) {
    const float* p = display.pixel(i);
    double rgb[3];
    for (int c = 0; c < 3; ++c) {
      const double v = display_value(p[c]);
      rgb[c] = (srgb_input ? srgb_decode(v) : v) + over_white(p[c]);
    }
    const double ratio = expansion_ratio(rec709_luminance(rgb[0], rgb[1], rgb[2]), expansion);
    float* q = out.pixel(i);
    for (int c = 0; c < 3; ++c)
      q[c] =
          static_cast<float>(std::min(rgb[c] * ratio, double{std::numeric_limits<float>::max()}));
    if (display.channels == 4) q[3] = static_cast<float>(sanitize_sample(p[3]));
  }
  return out;
}

}  // namespace tonemap
