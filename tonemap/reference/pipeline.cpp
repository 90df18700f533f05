#include "tonemap/pipeline.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tonemap {

FrameResult tone_map(const Image& image, const ToneMapParams& params,
                     const KeyLuminance& key_luminance) {
  params.validate();
  if (image.channels < 3) throw std::invalid_argument("tone_map: the image needs RGB channels");
  FrameResult result;
  const Plane lw = luminance(image, &result.sanitized);
  result.log_average = log_average(lw, params.delta);
  result.key_luminance = key_luminance ? key_luminance(result.log_average) : result.log_average;
  if (!(std::isfinite(result.key_luminance) && result.key_luminance > 0)) {
    throw std::invalid_argument("tone_map: the key luminance must be finite and positive");
  }
  const Plane scaled = scale_luminance(lw, params.key, result.key_luminance);
  Plane display;
  if (params.zones == 0) {
    result.white = resolve_white(params.white, scaled);
    display = global_operator(scaled, result.white);
  } else {
    result.white = std::numeric_limits<double>::infinity();
    SettledBlocks settled;
    if (params.auto_zones) {
      settled = settled_blocks(image, lw, params.key / result.key_luminance, params.saturation,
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
  return result;
}

}  // namespace tonemap
