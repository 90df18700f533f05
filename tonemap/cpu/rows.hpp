// The row kernels that more than one stage runs (the global operator streams rows through
// the luminance, log-average and colour-recovery kernels without planes). Kernels that read
// pixels work on a row split into one contiguous row per channel in `scratch` (3 width
// floats): gcc 12 vectorises none of them over interleaved RGB.
#pragma once

#include "tonemap/cpu.hpp"

namespace tonemap::cpu {

struct LuminanceRow {
  unsigned nan = 0, positive_infinity = 0, negative_infinity = 0, negative = 0;
};
// luminance.cpp: Lw of `width` pixels of `channels` (3 or 4) samples into lw.
void luminance_row(const float* pixels, int channels, int width, float* lw, LuminanceRow& counts,
                   float* scratch);
// The largest Lw of a row in double, before its rounding to float (white = max).
double largest_luminance(const float* pixels, int channels, int width);

// log_average.cpp: the sum of log2(delta + Lw) over a row.
double log2_sum_row(const float* lw, int width, double delta, Math math);

// gamut.cpp: the reference's fit_gamut over the whole image in place (Clip: nothing), each
// pixel in double as the reference computes it, rounded to float once.
void fit_gamut(Image& image, Gamut gamut, const Options& options);
// color_recovery.cpp: Eq. 6 in place over a row, Ld given per pixel.
void recover_color_row(float* pixels, int channels, const float* display, int width,
                       float saturation, Math math, float* scratch);

// Between a row of pixels and its channels' rows (r, g, b each `width` floats of scratch).
inline void split_channels(const float* pixels, int channels, int width, float* scratch) {
  float *r = scratch, *g = scratch + width, *b = scratch + 2 * width;
  for (int x = 0; x < width; ++x) {
    const float* p = pixels + static_cast<size_t>(x) * channels;
    r[x] = p[0], g[x] = p[1], b[x] = p[2];
  }
}
inline void merge_channels(const float* scratch, int channels, int width, float* pixels) {
  const float *r = scratch, *g = scratch + width, *b = scratch + 2 * width;
  for (int x = 0; x < width; ++x) {
    float* p = pixels + static_cast<size_t>(x) * channels;
    p[0] = r[x], p[1] = g[x], p[2] = b[x];
  }
}

}  // namespace tonemap::cpu
