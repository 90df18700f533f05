#include <cmath>
#include <stdexcept>
#include <vector>

#include "cpu/parallel.hpp"
#include "cpu/rows.hpp"
#include "cpu/simd_math.hpp"
#include "cpu/vectorised.hpp"

namespace tonemap::cpu {

namespace {

constexpr int kLanes = 8;  // independent partial sums: a vectorised loop without reassociation

// Σ log2(delta + Lw) over a row: the exponent and the mantissa's log summed in double, so the
// only rounding per term is of delta + Lw to float (2^-24 relative, 2^-24 / ln 2 in log2).
TONEMAP_CPU_VECTORISED
double log2_sum_polynomial(const float* lw, int width, double delta) {
  double lanes[kLanes] = {};
  int x = 0;
  for (; x + kLanes <= width; x += kLanes) {
    for (int k = 0; k < kLanes; ++k) {
      const Log2Parts p = log2_parts(static_cast<float>(delta + lw[x + k]));
      lanes[k] += static_cast<double>(p.exponent) + static_cast<double>(p.mantissa);
    }
  }
  double sum = 0.0;
  for (; x < width; ++x) {
    const Log2Parts p = log2_parts(static_cast<float>(delta + lw[x]));
    sum += static_cast<double>(p.exponent) + static_cast<double>(p.mantissa);
  }
  for (double lane : lanes) sum += lane;
  return sum;
}

double log2_sum_libm(const float* lw, int width, double delta) {
  double sum = 0.0;
  for (int x = 0; x < width; ++x) sum += std::log2(delta + lw[x]);
  return sum;
}

}  // namespace

double log2_sum_row(const float* lw, int width, double delta, Math math) {
  return (math == Math::Polynomial ? log2_sum_polynomial : log2_sum_libm)(lw, width, delta);
}

double log_average(const FloatPlane& world_luminance, double delta, const Options& options) {
  if (!(std::isfinite(delta) && delta >= 0)) {
    throw std::invalid_argument("delta: must be a finite number >= 0");
  }
  if (world_luminance.size() == 0) return 1.0;
  std::vector<double> rows(world_luminance.height());
  parallel_rows(world_luminance.height(), options, [&](int y) {
    rows[y] = log2_sum_row(world_luminance.row(y), world_luminance.width(), delta, options.math);
  });
  CompensatedSum sum;
  for (double r : rows) sum.add(r);
  return std::exp2(sum.total() / static_cast<double>(world_luminance.size()));
}

}  // namespace tonemap::cpu
