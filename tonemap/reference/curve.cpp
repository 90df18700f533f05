#include "tonemap/curve.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>

#include "tonemap/encode.hpp"

namespace tonemap {

double ToneCurve::evaluate(double lw) const {
  if (!(lw > 0) || log_luminance.empty()) return display_at_zero;
  const double x = std::log(lw);
  if (x <= log_luminance.front()) {
    return display_at_zero +
           (display.front() - display_at_zero) * std::exp(x - log_luminance.front());
  }
  if (x >= log_luminance.back()) return display.back();
  const size_t hi = static_cast<size_t>(
      std::upper_bound(log_luminance.begin(), log_luminance.end(), x) - log_luminance.begin());
  const size_t lo = hi - 1;
  const double t = (x - log_luminance[lo]) / (log_luminance[hi] - log_luminance[lo]);
  if (log_display.size() != display.size()) return between(display[lo], display[hi], t);
  return std::exp(log_display[lo] + t * (log_display[hi] - log_display[lo])) - kLogOffset;
}

std::vector<double> ToneCurve::uniform_table(int size) const {
  if (size < 2) throw std::invalid_argument("uniform_table: size must be at least 2");
  std::vector<double> table(static_cast<size_t>(size), display_at_zero);
  if (log_luminance.empty()) return table;
  const double x0 = log_luminance.front(), x1 = log_luminance.back();
  for (int i = 0; i < size; ++i) {
    const double x = x0 + (x1 - x0) * i / (size - 1);
    table[static_cast<size_t>(i)] = evaluate(std::exp(x));
  }
  return table;
}

namespace {

// A segment between knots a < b (indices of the sorted pairs) and where it is worst.
struct Segment {
  size_t a, b, worst;
  double error;
  bool operator<(const Segment& o) const { return error < o.error; }
};

// The sRGB encoding, continued above 1 with its slope there (1.055 / 2.4 per unit of ln Ld):
// a burnt-out Ld is clipped by the display, but colour recovery scales it by each channel's
// (C / Lw)^s, which may bring it back below 1. Clamping instead would leave every burnt sample
// without error, and the greedy split would spend its knots one by one at the plateau's edge.
double encoded(double display) {
  return display <= 1.0 ? srgb_encode(std::max(display, 0.0))
                        : 1.0 + 1.055 / 2.4 * std::log(display);
}

// The sorted pairs, with what every measure reads of them computed once: each point is measured
// once per level of splitting (about log2 of the segments), a few thousand times a frame.
struct Pairs {
  std::vector<double> x, y;
  std::vector<double> log_y;      // log(y + kLogOffset), as between() takes it
  std::vector<double> encoded_y;  // encoded(y)
};

Segment measure(const Pairs& p, size_t a, size_t b) {
  Segment s{a, b, a, 0.0};
  // Interpolated as evaluate() does: ToneCurve::between(y[a], y[b], t) with its logs hoisted.
  const double la = p.log_y[a], span = p.log_y[b] - p.log_y[a];
  const double xa = p.x[a], width = p.x[b] - p.x[a];
  for (size_t i = a + 1; i < b; ++i) {
    const double t = (p.x[i] - xa) / width;
    const double between = std::exp(la + t * span) - ToneCurve::kLogOffset;
    const double err = std::abs(encoded(between) - p.encoded_y[i]);
    if (err > s.error) {
      s.error = err;
      s.worst = i;
    }
  }
  return s;
}

}  // namespace

ToneCurve fit_curve(std::span<const double> world, std::span<const double> display, int segments,
                    double display_at_zero) {
  if (world.size() != display.size()) {
    throw std::invalid_argument("fit_curve: world and display differ in length");
  }
  if (segments < 1 || segments > kMaxSegments) {
    throw std::invalid_argument("--segments: " + std::to_string(segments) +
                                " is invalid (out of range; expected an integer from 1 to " +
                                std::to_string(kMaxSegments) + ")");
  }
  ToneCurve curve;
  curve.display_at_zero = display_at_zero;
  std::vector<size_t> order;
  for (size_t i = 0; i < world.size(); ++i) {
    if (world[i] > 0 && std::isfinite(world[i])) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return world[a] < world[b]; });
  // The sorted, distinct pairs (an operator is a function: equal Lw, equal Ld).
  Pairs pairs;
  std::vector<double>&x = pairs.x, &y = pairs.y;
  for (size_t i : order) {
    const double lx = std::log(world[i]);
    if (!x.empty() && lx == x.back()) continue;
    x.push_back(lx);
    y.push_back(display[i]);
  }
  if (x.empty()) return curve;
  for (double v : y) {
    pairs.log_y.push_back(std::log(v + ToneCurve::kLogOffset));
    pairs.encoded_y.push_back(encoded(v));
  }
  const size_t n = x.size();
  std::vector<char> knot(n, 0);
  knot[0] = 1;
  knot[n - 1] = 1;
  std::priority_queue<Segment> worst;
  if (x.size() > 2) worst.push(measure(pairs, 0, x.size() - 1));
  int count = x.size() > 1 ? 1 : 0;
  while (count < segments && !worst.empty() && worst.top().error > 0) {
    const Segment s = worst.top();
    worst.pop();
    knot[s.worst] = 1;
    ++count;
    if (s.worst - s.a > 1) worst.push(measure(pairs, s.a, s.worst));
    if (s.b - s.worst > 1) worst.push(measure(pairs, s.worst, s.b));
  }
  for (size_t i = 0; i < x.size(); ++i) {
    if (!knot[i]) continue;
    curve.log_luminance.push_back(x[i]);
    curve.display.push_back(y[i]);
    curve.log_display.push_back(pairs.log_y[i]);
  }
  return curve;
}

}  // namespace tonemap
