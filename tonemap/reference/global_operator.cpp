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

double global_display(double l, double white) {
  // Written as (l / (1 + l)) * (1 + (l / w) / w) so that l up to 1e308 and w down to 1e-300
  // neither overflow nor lose the limit 1 of Eq. 3; an infinite l (an absurd key) takes
  // that limit.
  const double ratio = std::isinf(l) ? 1.0 : l / (1.0 + l);
  if (std::isinf(white)) return ratio;
  // A white point far below L burns out beyond any representable display value: capped at
  // the largest float, so that Ld stays finite (and colour recovery caps the channels).
  return std::min(ratio * (1.0 + (l / white) / white), double{std::numeric_limits<float>::max()});
}

Plane global_operator(const Plane& scaled_luminance, double white) {
  Plane out = scaled_luminance;
  for (double& l : out.data) l = global_display(l, white);
  return out;
}

}  // namespace tonemap
