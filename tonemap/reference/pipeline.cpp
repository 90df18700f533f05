#include "tonemap/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace tonemap {

namespace {

void check(const Image& image, const ToneMapParams& params) {
  params.validate();
  if (image.channels < 3) throw std::invalid_argument("tone_map: the image needs RGB channels");
}

double checked_key_luminance(const KeyLuminance& key_luminance, double log_average) {
  const double key = key_luminance ? key_luminance(log_average) : log_average;
  if (!(std::isfinite(key) && key > 0)) {
    throw std::invalid_argument("tone_map: the key luminance must be finite and positive");
  }
  return key;
}

}  // namespace

FrameResult tone_map(const Image& image, const ToneMapParams& params,
                     const KeyLuminance& key_luminance) {
  check(image, params);
  FrameResult result;
  const Plane lw = luminance(image, &result.sanitized);
  result.log_average = log_average(lw, params.delta);
  result.key_luminance = checked_key_luminance(key_luminance, result.log_average);
  const double lifted = params.lifted_key_luminance(result.key_luminance);
  const Plane scaled = scale_luminance(lw, params.key, lifted);
  Plane display;
  if (params.zones == 0) {
    result.white = resolve_white(params.white, scaled);
    display = global_operator(scaled, result.white);
  } else {
    result.white = std::numeric_limits<double>::infinity();
    SettledBlocks settled;
    if (params.auto_zones) {
      settled = settled_blocks(image, lw, params.key / lifted, params.saturation,
                               params.zone_tolerance, gaussian_radius(zone_scale(params.zones - 1)),
                               kernel_mean_offset(params.zones));
    }
    LocalOperatorResult local =
        local_operator(scaled, params.key, params.phi, params.epsilon, params.zones,
                       params.auto_zones ? &settled : nullptr);
    display = std::move(local.display);
    result.zone_counts = std::move(local.zone_counts);
    result.zones_run = local.zones_run;
    result.settled_pixels = local.settled_pixels;
  }
  result.image = color_recovery(image, lw, display, params.saturation);
  fit_gamut(result.image, params.gamut);
  return result;
}

FrameResult tone_map_global_rows(const Image& image, const ToneMapParams& params,
                                 const KeyLuminance& key_luminance, const RowSink& row) {
  check(image, params);
  if (params.zones != 0) throw std::invalid_argument("tone_map_global_rows: zones must be 0");
  FrameResult result;
  // The first pass: luminance() (with its counts), log_average() and, for white = max, the
  // largest L: rounding is monotone, so max(Lw * f) = max(Lw) * f exactly.
  CompensatedSum sum;
  double max_lw = 0.0;
  const size_t n = image.pixels();
  for (size_t i = 0; i < n; ++i) {
    const float* p = image.pixel(i);
    for (int c = 0; c < 3; ++c) count_sanitized(p[c], result.sanitized);
    const double lw = pixel_luminance(p);
    sum.add(std::log(params.delta + lw));
    max_lw = std::max(max_lw, lw);
  }
  result.log_average = n == 0 ? 1.0 : std::exp(sum.total() / static_cast<double>(n));
  result.key_luminance = checked_key_luminance(key_luminance, result.log_average);
  const double factor = params.key / params.lifted_key_luminance(result.key_luminance);
  Plane largest(1, 1, 1, max_lw * factor);
  result.white = resolve_white(params.white, largest);

  std::vector<double> samples(static_cast<size_t>(image.width) * image.channels);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float* p = &image.at(x, y);
      const double lw = pixel_luminance(p);
      const double ld = global_display(lw * factor, result.white);
      recover_color(p, image.channels, lw, ld, params.saturation,
                    &samples[static_cast<size_t>(x) * image.channels]);
      fit_gamut(&samples[static_cast<size_t>(x) * image.channels], params.gamut);
    }
    row(y, samples.data());
  }
  return result;
}

}  // namespace tonemap
