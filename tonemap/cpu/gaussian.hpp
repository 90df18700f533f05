// The blurs a band of rows at a time: the local operator computes each zone's V for one band
// of rows while they are in cache, and bands go to threads independently (no barrier between
// zones).
#pragma once

#include <cstddef>

#include "tonemap/cpu.hpp"

namespace tonemap::cpu {

// The rows a band has, for the local operator and gaussian_blur.
inline constexpr int kBandRows = 64;

// The floats of scratch blur_band needs for bands of up to kBandRows rows `width` wide.
size_t blur_band_scratch(int width, int zone, const Options& options);

// Rows [y0, y1) (at most kBandRows) of zone `zone`'s blur of `in` into `out`, (y1 - y0) rows
// of in.width() floats, clamped into [0, FLT_MAX].
void blur_band(const FloatPlane& in, int y0, int y1, int zone, const Options& options, float* out,
               float* scratch);

}  // namespace tonemap::cpu
