// The fitting stage of Artusi et al. 2003: an operator's (world, display) pairs on the samples
// become a piecewise-linear curve in log world luminance, its knots placed where the error in
// display (8-bit sRGB-encoded) value is largest, so a few segments follow the operator where it
// bends. docs/operators.md, "The curve".
#pragma once

#include <cmath>
#include <span>
#include <vector>

namespace tonemap {

inline constexpr int kMaxSegments = 4096;

struct ToneCurve {
  // Between knots the curve is linear in log(Ld + kLogOffset) against log Lw: power laws
  // (tumblin99) are exact, and the relative error stays even from the darks to the white;
  // the offset (a third of the first 8-bit sRGB code's linear value) lets Ld = 0 be a knot.
  static constexpr double kLogOffset = 1e-4;
  static double between(double lo, double hi, double t) {
    return std::exp(std::log(lo + kLogOffset) +
                    t * (std::log(hi + kLogOffset) - std::log(lo + kLogOffset))) -
           kLogOffset;
  }

  std::vector<double> log_luminance;  // knots: natural log of world luminance, ascending
  std::vector<double> display;        // display luminance at each knot
  double display_at_zero = 0.0;       // the operator's value at Lw = 0
  std::vector<double> log_display;    // log(display + kLogOffset), what evaluate() reads

  // between() the knots; below the first knot linear in Lw from (0,
  // display_at_zero); above the last knot its value. Non-decreasing where the knots are.
  double evaluate(double world_luminance) const;
  // `size` (>= 2) values at points uniform in log Lw from the first knot to the last: the 1-D
  // texture a GPU reads instead of searching the knots.
  std::vector<double> uniform_table(int size) const;
  int segments() const { return log_luminance.size() < 2 ? 0 : int(log_luminance.size()) - 1; }
};

// The curve of at most `segments` segments (1..kMaxSegments) through the pairs with world > 0,
// knots at pairs: greedy splitting of the segment whose largest encoded error is largest, at
// that pair.
ToneCurve fit_curve(std::span<const double> world, std::span<const double> display, int segments,
                    double display_at_zero);

}  // namespace tonemap
