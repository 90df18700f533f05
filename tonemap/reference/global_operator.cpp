#include <algorithm>
#include <cmath>
#include <limits>

#include "tonemap/reference.hpp"

namespace tonemap {

double resolve_white(const White& white, const Plane& scaled_luminance) {
  switch (white.mode) {
    case White::Mode::Infinite:
      return std::numeric_limits<double>::infinity();
    case White::Mode::Value:
      return white.value;
    case White::Mode::Max:
      break;
  }
  double max_l = 0.0;
  for (double v : scaled_luminance.data) max_l = std::max(max_l, v);
  // An all-black image has no white to burn out; +inf keeps Eq. 3 (and maps black to black).
  return max_l > 0 ? max_l : std::numeric_limits<double>::infinity();
}

Plane global_operator(const Plane& scaled_luminance, double white) {
  Plane out = scaled_luminance;
  const double inv_white2 = std::isinf(white) ? 0.0 : 1.0 / (white * white);
  for (double& l : out.data) {
    // Written as (l / (1 + l)) * (1 + l / w^2) so that l up to 1e308 neither overflows nor
    // loses the limit 1 of Eq. 3.
    l = (l / (1.0 + l)) * (1.0 + l * inv_white2);
  }
  return out;
}

}  // namespace tonemap
