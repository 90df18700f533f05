#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace {

// The definition of docs/operator.md written out directly: non-separable 2-D convolution
// with the outer-product kernel, then the zone selection.
tonemap::Plane brute_force_blur(const tonemap::Plane& p, double s) {
  const std::vector<double> k = tonemap::gaussian_kernel(s);
  const int r = tonemap::gaussian_radius(s);
  tonemap::Plane out(p.width, p.height, 1);
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      double acc = 0.0;
      for (int j = -r; j <= r; ++j) {
        for (int i = -r; i <= r; ++i) {
          acc += k[i + r] * k[j + r] *
                 p.at(std::clamp(x + i, 0, p.width - 1), std::clamp(y + j, 0, p.height - 1));
        }
      }
      out.at(x, y) = acc;
    }
  }
  return out;
}

TEST(LocalOperator, MatchesTheDefinitionComputedByBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> log_l(-4.0, 4.0);
  tonemap::Plane l(37, 29, 1);
  for (double& v : l.data) v = std::pow(10.0, log_l(rng));
  for (int x = 10; x < 20; ++x) l.at(x, 14) = 1e5;  // a bright streak

  const double key = 0.18, phi = 8.0, epsilon = 0.05;
  for (int zones = 1; zones <= 8; ++zones) {
    std::vector<tonemap::Plane> v;
    for (int i = 0; i < zones; ++i) v.push_back(brute_force_blur(l, tonemap::zone_scale(i)));
    const tonemap::LocalOperatorResult r = tonemap::local_operator(l, key, phi, epsilon, zones);
    for (size_t p = 0; p < l.pixels(); ++p) {
      int m = zones - 1;
      for (int i = 0; i + 1 < zones; ++i) {
        const double s = tonemap::zone_scale(i);
        const double activity =
            (v[i].data[p] - v[i + 1].data[p]) / (std::exp2(phi) * key / (s * s) + v[i].data[p]);
        if (std::abs(activity) > epsilon) {
          m = i;
          break;
        }
      }
      ASSERT_EQ(r.zone.data[p], m) << "pixel " << p << ", zones " << zones;
      EXPECT_NEAR(r.local_luminance.data[p], v[m].data[p], 1e-12 * v[m].data[p]);
      EXPECT_NEAR(r.display.data[p], l.data[p] / (1 + v[m].data[p]), 1e-12);
    }
  }
}

TEST(LocalOperator, ConstantImageEqualsTheGlobalOperator) {
  // Every V_i equals L, all activities are 0, so m = Z - 1 and Ld = L / (1 + L).
  tonemap::Plane l(23, 11, 1, 0.7);
  for (int zones = 1; zones <= 8; ++zones) {
    const tonemap::LocalOperatorResult r = tonemap::local_operator(l, 0.18, 8.0, 0.05, zones);
    EXPECT_EQ(r.zone_counts[zones - 1], l.pixels());
    for (double d : r.display.data) EXPECT_NEAR(d, 0.7 / 1.7, 1e-15);
  }
}

TEST(LocalOperator, ZoneCountsAddUpAndEdgesPickSmallScales) {
  // A sharp step of 10^4: pixels beside it find activity at the first scales.
  tonemap::Plane l(64, 8, 1, 0.01);
  for (int y = 0; y < 8; ++y) {
    for (int x = 32; x < 64; ++x) l.at(x, y) = 100.0;
  }
  const tonemap::LocalOperatorResult r = tonemap::local_operator(l, 0.18, 8.0, 0.05, 8);
  size_t total = 0;
  for (size_t c : r.zone_counts) total += c;
  EXPECT_EQ(total, l.pixels());
  EXPECT_LE(r.zone.at(31, 4), 1);
  EXPECT_LE(r.zone.at(32, 4), 1);
  EXPECT_EQ(r.zone.at(0, 4), 7);  // far from the edge nothing changes
}

}  // namespace
