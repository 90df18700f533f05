#include <cmath>
#include <limits>
#include <stdexcept>

#include "tonemap/reference.hpp"

namespace tonemap {

LocalOperatorResult local_operator(const Plane& scaled_luminance, double key, double phi,
                                   double epsilon, int zones, const SettledBlocks* settled) {
  if (zones < 1 || zones > kMaxZones) {
    throw std::invalid_argument("local_operator: zones must be in 1..8");
  }
  const size_t n = scaled_luminance.pixels();
  constexpr std::uint8_t kUnassigned = 0xff;
  LocalOperatorResult result;
  result.local_luminance = Plane(scaled_luminance.width, scaled_luminance.height, 1);
  result.zone =
      Raster<std::uint8_t>(scaled_luminance.width, scaled_luminance.height, 1, kUnassigned);
  result.zone_counts.assign(zones, 0);

  size_t unassigned = n;
  if (settled) {
    for (int y = 0; y < scaled_luminance.height; ++y) {
      for (int x = 0; x < scaled_luminance.width; ++x) {
        if (!settled->pixel(x, y)) continue;
        const size_t p = static_cast<size_t>(y) * scaled_luminance.width + x;
        result.zone.data[p] = LocalOperatorResult::kSettled;
        result.local_luminance.data[p] = scaled_luminance.data[p];
        ++result.settled_pixels;
        --unassigned;
      }
    }
  }
  if (unassigned == 0) {
    result.display = global_operator(scaled_luminance, std::numeric_limits<double>::infinity());
    return result;
  }
  Plane current = gaussian_blur(scaled_luminance, zone_scale(0));
  result.zones_run = 1;
  for (int i = 0; i + 1 < zones && unassigned > 0; ++i) {
    const Plane next = gaussian_blur(scaled_luminance, zone_scale(i + 1));
    ++result.zones_run;
    const double s = zone_scale(i);
    const double sharpening = std::exp2(phi) * key / (s * s);
    for (size_t p = 0; p < n; ++p) {
      if (result.zone.data[p] != kUnassigned) continue;
      const double v = current.data[p];
      const double activity = (v - next.data[p]) / (sharpening + v);
      if (std::abs(activity) > epsilon) {
        result.zone.data[p] = static_cast<std::uint8_t>(i);
        result.local_luminance.data[p] = v;
        ++result.zone_counts[i];
        --unassigned;
      }
    }
    current = next;
  }
  // Pixels whose activity never exceeded epsilon take the largest scale computed. When every
  // pixel found its zone early, the larger blurs were never needed.
  for (size_t p = 0; p < n && unassigned > 0; ++p) {
    if (result.zone.data[p] != kUnassigned) continue;
    result.zone.data[p] = static_cast<std::uint8_t>(zones - 1);
    result.local_luminance.data[p] = current.data[p];
    ++result.zone_counts[zones - 1];
  }

  result.display = scaled_luminance;
  for (size_t p = 0; p < n; ++p) {
    double& ld = result.display.data[p];
    const double v = result.local_luminance.data[p];
    // inf / (1 + inf) is the limit 1 (an absurd key); V is a weighted mean of L, so V = inf
    // with a finite L means L is tiny beside it: 0.
    ld = std::isinf(ld) ? 1.0 : std::isinf(v) ? 0.0 : ld / (1.0 + v);
  }
  return result;
}

}  // namespace tonemap
