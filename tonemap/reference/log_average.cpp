#include <cmath>
#include <stdexcept>

#include "tonemap/reference.hpp"

namespace tonemap {

double log_average(const Plane& world_luminance, double delta) {
  if (!(std::isfinite(delta) && delta >= 0)) {
    throw std::invalid_argument("delta: must be a finite number >= 0");
  }
  if (world_luminance.data.empty()) return 1.0;
  // Neumaier's compensated sum: the error stays at a few ulps for any image size, where a
  // naive running sum of 10^8 terms would lose about 8 digits.
  double sum = 0.0;
  double compensation = 0.0;
  for (double lw : world_luminance.data) {
    const double term = std::log(delta + lw);
    const double t = sum + term;
    compensation += std::abs(sum) >= std::abs(term) ? (sum - t) + term : (term - t) + sum;
    sum = t;
  }
  return std::exp((sum + compensation) / static_cast<double>(world_luminance.data.size()));
}

Plane scale_luminance(const Plane& world_luminance, double key, double log_average) {
  Plane out = world_luminance;
  const double factor = key / log_average;
  for (double& v : out.data) v *= factor;
  return out;
}

}  // namespace tonemap
