// The double-precision CPU reference of every stage of the tone-mapping pipeline.
// Each function is one stage; docs/operator.md defines them exactly.
#pragma once

#include <cmath>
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
// Counts `value` in `counts` if the sanitiser replaces it.
void count_sanitized(float value, SanitizeCounts& counts);

// Rec. 709 / sRGB luminance of one linear RGB triple.
inline double rec709_luminance(double r, double g, double b) {
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

// Rec. 709 / sRGB luminance of one pixel's sanitised RGB channels.
inline double pixel_luminance(const float* rgb) {
  return rec709_luminance(sanitize_sample(rgb[0]), sanitize_sample(rgb[1]),
                          sanitize_sample(rgb[2]));
}

// Rec. 709 / sRGB luminance of the sanitised RGB channels.
Plane luminance(const Image& image, SanitizeCounts* counts = nullptr);

// Neumaier's compensated sum: the error stays at a few ulps for any number of terms, where a
// naive running sum of 10^8 terms would lose about 8 digits.
struct CompensatedSum {
  double sum = 0.0;
  double compensation = 0.0;
  void add(double term) {
    const double t = sum + term;
    compensation += std::abs(sum) >= std::abs(term) ? (sum - t) + term : (term - t) + sum;
    sum = t;
  }
  double total() const { return sum + compensation; }
};

// Eq. 1: exp(mean(log(delta + Lw))), with compensated summation.
double log_average(const Plane& world_luminance, double delta);

// Eq. 2: L = key / log_average * Lw.
Plane scale_luminance(const Plane& world_luminance, double key, double log_average);

// The white point of Eq. 4 for this image in scaled-luminance units (+inf = no burn-out).
double resolve_white(const White& white, const Plane& scaled_luminance);

// Eq. 3 (white = inf) and Eq. 4: Ld = L (1 + L / white^2) / (1 + L).
Plane global_operator(const Plane& scaled_luminance, double white);
// The same for one pixel.
double global_display(double scaled_luminance, double white);

// Scale of zone i: s_i = 1.6^i.
double zone_scale(int zone);
// Radius in pixels of the discrete kernel of scale s: ceil(4 sigma), sigma = s / 4.
int gaussian_radius(double scale);
// Reinhard's Gaussian R(x, y, s) with alpha1 = 1 / (2 sqrt 2), as its 1-D separable factor
// integrated over each pixel and normalised to sum 1; index 0 is offset -radius.
std::vector<double> gaussian_kernel(double scale);
// Separable convolution with gaussian_kernel(scale), borders clamped to the edge.
Plane gaussian_blur(const Plane& plane, double scale);

// zones = auto (docs/operator.md §6a): the frame in blocks of kSettleBlock^2 pixels, and which
// blocks are settled, that is no choice of scale can move any of their display values (8-bit
// sRGB encoding, in [0, 1]) by `tolerance`: they take V = L, the global operator.
inline constexpr int kSettleBlock = 8;
struct SettledBlocks {
  int width = 0, height = 0;          // in blocks
  std::vector<std::uint8_t> settled;  // row-major, 1 = settled
  size_t unsettled = 0;
  bool pixel(int x, int y) const {
    return settled[static_cast<size_t>(y / kSettleBlock) * width + x / kSettleBlock] != 0;
  }
};

// The encoded span of display values n / (1 + V) over V in [window_min, window_max].
double zone_choice_span(double numerator, double window_min, double window_max);
// A bound on C_d (1 + V) over a block's channels: scale = key / L̄w, the block's largest
// luminance and largest (sanitised) channel.
double zone_numerator(double scale, double max_luminance, double max_channel, double saturation);
// The largest mean L1 offset sum_k w_k (|kx| + |ky|) of the kernels of zones 0..zones-1: V
// differs from the pixel's own L by at most this times the largest step between neighbours.
double kernel_mean_offset(int zones);
// What settled_blocks reads of each block (row-major, blocks_x * blocks_y): the smallest and
// largest Lw, the largest sanitised channel, and the largest step |Lw(p) - Lw(q)| between a
// pixel and its right or upper neighbour.
struct BlockStatistics {
  int width = 0, height = 0;  // in blocks
  std::vector<double> min_luminance, max_luminance, max_channel, max_step;
};
// The blocks of an image_width x image_height image, before any pixel: min +inf, the rest 0.
BlockStatistics empty_block_statistics(int image_width, int image_height);
// `radius`: the reach in pixels of the largest scale's kernel (gaussian_radius for the
// reference); windows are the blocks within ceil(radius / kSettleBlock) of each block.
// `mean_offset`: kernel_mean_offset for the reference.
SettledBlocks settled_blocks(const Image& image, const Plane& world_luminance, double scale,
                             double saturation, double tolerance, int radius, double mean_offset);
// The decision of settled_blocks from its statistics, for implementations that gather them
// their own way (the fast CPU path from float luminances).
SettledBlocks settled_from_statistics(const BlockStatistics& blocks, double scale,
                                      double saturation, double tolerance, int radius,
                                      double mean_offset);

struct LocalOperatorResult {
  static constexpr std::uint8_t kSettled = 0xfe;  // zone of a pixel of a settled block
  Plane display;                                  // Ld = L / (1 + V_m)
  Plane local_luminance;                          // V_m (L where settled)
  Raster<std::uint8_t> zone;                      // m per pixel, or kSettled
  std::vector<size_t> zone_counts;                // how many pixels chose each zone
  size_t settled_pixels = 0;                      // in settled blocks (zones = auto)
  int zones_run = 0;  // scales computed (fewer than zones when none was needed)
};

// Eq. 4 and 5 with `zones` scales (1..8). With `settled` (zones = auto), pixels of settled
// blocks take V = L, and larger scales are computed only while some other pixel is still
// without its zone.
LocalOperatorResult local_operator(const Plane& scaled_luminance, double key, double phi,
                                   double epsilon, int zones,
                                   const SettledBlocks* settled = nullptr);

// Eq. 6: C_d = (C_w / L_w)^saturation * L_d per channel, at most the largest float; black
// where L_w = 0. Alpha, if present, is copied (sanitised).
ImageD color_recovery(const Image& image, const Plane& world_luminance,
                      const Plane& display_luminance, double saturation);
// The same for one pixel of `channels` samples.
void recover_color(const float* in, int channels, double world_luminance, double display_luminance,
                   double saturation, double* out);

// The gamut stage (Gamut): a linear display colour with a channel past 1 brought into [0, 1]^3
// by scaling (divided by its largest channel) or by desaturating at constant Rec. 709
// luminance (C' = Y + t (C - Y), t = (1 - Y) / (max - Y); white where Y >= 1). Clip, and
// colours that fit, are left as they are. Alpha is not touched.
void fit_gamut(double* rgb, Gamut gamut);
void fit_gamut(ImageD& image, Gamut gamut);

}  // namespace tonemap
