#include <gtest/gtest.h>

#include <cmath>

#include "tonemap/reference.hpp"

namespace {

tonemap::Plane plane_of(std::initializer_list<double> values) {
  tonemap::Plane p(static_cast<int>(values.size()), 1, 1);
  p.data.assign(values);
  return p;
}

TEST(LogAverage, GeometricMeanOfKnownValues) {
  // exp(mean(log x)) of {1, e, e^2} is e; delta shifts every value.
  EXPECT_NEAR(tonemap::log_average(plane_of({1.0, M_E, M_E * M_E}), 0.0), M_E, 1e-15 * M_E);
  const double d = 1e-5;
  EXPECT_NEAR(tonemap::log_average(plane_of({1.0 - d, 4.0 - d}), d), 2.0, 1e-15);
}

TEST(LogAverage, BlackImageIsDelta) {
  tonemap::Plane black(64, 32, 1, 0.0);
  EXPECT_DOUBLE_EQ(tonemap::log_average(black, 1e-5), 1e-5);
}

TEST(LogAverage, AccurateForHundredsOfMillionsOfTerms) {
  // 2^27 pixels: one at 1e30, the rest at 1e-3. The exact log-sum is known in closed form;
  // a naive double sum of 1.3e8 terms drifts by about 1e-9 relative, compensated stays ~1e-15.
  const size_t n = size_t{1} << 27;
  tonemap::Plane p(static_cast<int>(n >> 12), 1 << 12, 1, 1e-3);
  p.data[12345] = 1e30;
  const double exact_log =
      (std::log(1e30) + static_cast<double>(n - 1) * std::log(1e-3)) / static_cast<double>(n);
  EXPECT_NEAR(std::log(tonemap::log_average(p, 0.0)), exact_log, 1e-14 * std::abs(exact_log));
}

TEST(ScaleLuminance, MapsTheLogAverageToTheKey) {
  const tonemap::Plane lw = plane_of({0.5, 2.0, 8.0});
  const double avg = tonemap::log_average(lw, 0.0);
  const tonemap::Plane l = tonemap::scale_luminance(lw, 0.18, avg);
  EXPECT_NEAR(tonemap::log_average(l, 0.0), 0.18, 1e-15);
}

}  // namespace
