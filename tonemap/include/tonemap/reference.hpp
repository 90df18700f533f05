// The double-precision CPU reference of every stage of the tone-mapping pipeline.
// Each function is one stage; docs/operator.md defines them exactly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tonemap/params.hpp"
#include "tonemap/raster.hpp"

namespace tonemap {

// How many input samples the sanitiser replaced, by kind.
struct SanitizeCounts {
  size_t nan = 0;
  size_t positive_infinity = 0;
  size_t negative_infinity = 0;
  size_t negative = 0;
  size_t total() const { return nan + positive_infinity + negative_infinity + negative; }
};

// The value the reference uses for one input sample: NaN, -Inf and negatives become 0,
// +Inf becomes the largest finite float.
double sanitize_sample(float value);

// Rec. 709 / sRGB luminance of one linear RGB triple.
inline double rec709_luminance(double r, double g, double b) {
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

// Rec. 709 / sRGB luminance of the sanitised RGB channels.
Plane luminance(const Image& image, SanitizeCounts* counts = nullptr);

// Eq. 1: exp(mean(log(delta + Lw))), with compensated summation.
double log_average(const Plane& world_luminance, double delta);

// Eq. 2: L = key / log_average * Lw.
Plane scale_luminance(const Plane& world_luminance, double key, double log_average);

// The white point of Eq. 4 for this image in scaled-luminance units (+inf = no burn-out).
double resolve_white(const White& white, const Plane& scaled_luminance);

// Eq. 3 (white = inf) and Eq. 4: Ld = L (1 + L / white^2) / (1 + L).
Plane global_operator(const Plane& scaled_luminance, double white);

// Scale of zone i: s_i = 1.6^i.
double zone_scale(int zone);
// Radius in pixels of the discrete kernel of scale s: ceil(4 sigma), sigma = s / 4.
int gaussian_radius(double scale);
// Reinhard's Gaussian R(x, y, s) with alpha1 = 1 / (2 sqrt 2), as its 1-D separable factor
// integrated over each pixel and normalised to sum 1; index 0 is offset -radius.
std::vector<double> gaussian_kernel(double scale);
// Separable convolution with gaussian_kernel(scale), borders clamped to the edge.
Plane gaussian_blur(const Plane& plane, double scale);

struct LocalOperatorResult {
  Plane display;                    // Ld = L / (1 + V_m)
  Plane local_luminance;            // V_m
  Raster<std::uint8_t> zone;        // m per pixel
  std::vector<size_t> zone_counts;  // how many pixels chose each zone
};

// Eq. 4 and 5 with `zones` scales (1..8).
LocalOperatorResult local_operator(const Plane& scaled_luminance, double key, double phi,
                                   double epsilon, int zones);

// Eq. 6: C_d = (C_w / L_w)^saturation * L_d per channel; black where L_w = 0.
// Alpha, if present, is copied.
ImageD color_recovery(const Image& image, const Plane& world_luminance,
                      const Plane& display_luminance, double saturation);

}  // namespace tonemap
