#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cpu/parallel.hpp"
#include "cpu/rows.hpp"

namespace tonemap::cpu {

namespace {

double checked_key_luminance(const KeyLuminance& key_luminance, double log_average) {
  const double key = key_luminance ? key_luminance(log_average) : log_average;
  if (!(std::isfinite(key) && key > 0)) {
    throw std::invalid_argument("tone_map: the key luminance must be finite and positive");
  }
  return key;
}

// The global operator without planes: one pass for the counts, the log-average and the largest
// Lw (for white = max; max(Lw) * scale is the largest L exactly, rounding being monotone),
// then one that maps each row in place.
FrameResult tone_map_global(Image& image, const ToneMapParams& params,
                            const KeyLuminance& key_luminance, const Options& options) {
  FrameResult result;
  std::vector<LuminanceRow> rows(image.height);
  std::vector<double> log_sums(image.height), largest(image.height, 0.0);
  const bool need_largest = params.white.mode == White::Mode::Max;
  const size_t width = static_cast<size_t>(image.width), row_samples = width * image.channels;
  parallel_rows_with_scratch(image.height, 4 * width, options, [&](int y, float* scratch) {
    const float* pixels = image.data.data() + y * row_samples;
    float* lw = scratch + 3 * width;
    luminance_row(pixels, image.channels, image.width, lw, rows[y], scratch);
    log_sums[y] = log2_sum_row(lw, image.width, params.delta, options.math);
    if (need_largest) largest[y] = largest_luminance(pixels, image.channels, image.width);
  });
  CompensatedSum sum;
  double largest_lw = 0.0;
  for (int y = 0; y < image.height; ++y) {
    const LuminanceRow& r = rows[y];
    result.sanitized.nan += r.nan;
    result.sanitized.positive_infinity += r.positive_infinity;
    result.sanitized.negative_infinity += r.negative_infinity;
    result.sanitized.negative += r.negative;
    largest_lw = std::max(largest_lw, largest[y]);
    sum.add(log_sums[y]);
  }
  const size_t n = image.pixels();
  result.log_average = n == 0 ? 1.0 : std::exp2(sum.total() / static_cast<double>(n));
  result.key_luminance = checked_key_luminance(key_luminance, result.log_average);
  const double scale = params.key / params.lifted_key_luminance(result.key_luminance);
  result.white = resolve_white(params.white, Plane(1, 1, 1, largest_lw * scale));
  global_operator(image, scale, result.white, params.saturation, options);
  fit_gamut(image, params.gamut, options);
  return result;
}

}  // namespace

FrameResult tone_map(Image& image, const ToneMapParams& params, const KeyLuminance& key_luminance,
                     const Options& options) {
  params.validate();
  if (image.channels != 3 && image.channels != 4) {
    throw std::invalid_argument("tone_map: the image needs RGB or RGBA channels");
  }
  if (params.zones == 0) return tone_map_global(image, params, key_luminance, options);

  FrameResult result;
  FloatPlane lw(image.width, image.height);
  result.sanitized = luminance(image, lw, options);
  result.log_average = image.empty() ? 1.0 : log_average(lw, params.delta, options);
  result.key_luminance = checked_key_luminance(key_luminance, result.log_average);
  result.white = std::numeric_limits<double>::infinity();  // burn-out is the global operator's
  SettledBlocks settled;
  if (params.auto_zones) {
    settled =
        settled_blocks(image, lw, params.key / params.lifted_key_luminance(result.key_luminance),
                       params.saturation, params.zone_tolerance, params.zones, options);
  }
  FloatPlane display(image.width, image.height);
  const LocalResult local =
      local_operator(lw, params.lifted_key_luminance(result.key_luminance), params,
                     params.auto_zones ? &settled : nullptr, display, options);
  result.zone_counts = local.zone_counts;
  result.zones_run = local.zones_run;
  result.settled_pixels = local.settled_pixels;
  color_recovery(image, display, params.saturation, options);
  fit_gamut(image, params.gamut, options);
  return result;
}

}  // namespace tonemap::cpu
