#include <cmath>
#include <stdexcept>

#include "tonemap/reference.hpp"

namespace tonemap {

double log_average(const Plane& world_luminance, double delta) {
  if (!(std::isfinite(delta) && delta >= 0)) {
    throw std::invalid_argument("delta: must be a finite number >= 0");
  }
  if (world_luminance.data.empty()) return 1.0;
  CompensatedSum sum;
  for (double lw : world_luminance.data) sum.add(std::log(delta + lw));
  return std::exp(sum.total() / static_cast<double>(world_luminance.data.size()));
}

Plane scale_luminance(const Plane& world_luminance, double key, double log_average) {
  Plane out = world_luminance;
  const double factor = key / log_average;
  for (double& v : out.data) v *= factor;
  return out;
}

}  // namespace tonemap
