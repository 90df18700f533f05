#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "tonemap/reference.hpp"

namespace {

constexpr double kAlpha1 = 0.35355339059327376220;

// The continuous 1-D factor of Reinhard's Gaussian.
double profile(double x, double s) {
  const double w = kAlpha1 * s;
  return std::exp(-x * x / (w * w)) / (std::sqrt(M_PI) * w);
}

// Composite Simpson integral of the profile over one pixel.
double simpson_pixel(int k, double s) {
  const int n = 2000;
  const double a = k - 0.5, h = 1.0 / n;
  double sum = profile(a, s) + profile(a + 1.0, s);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * profile(a + i * h, s);
  return sum * h / 3.0;
}

class GaussianKernel : public ::testing::TestWithParam<int> {};

TEST_P(GaussianKernel, SumsToOneAndIsThePixelIntegralOfTheContinuousGaussian) {
  const double s = tonemap::zone_scale(GetParam());
  const std::vector<double> k = tonemap::gaussian_kernel(s);
  const int r = tonemap::gaussian_radius(s);
  ASSERT_EQ(k.size(), static_cast<size_t>(2 * r + 1));
  EXPECT_GE(r, s / 4.0 * 4.0 - 1e-9);  // support at least 4 sigma
  EXPECT_NEAR(std::accumulate(k.begin(), k.end(), 0.0), 1.0, 1e-15);

  double mass = 0.0;
  for (int i = -r; i <= r; ++i) mass += simpson_pixel(i, s);
  // Truncation at >= 4 sigma keeps at least 1 - erfc(4 / sqrt 2) of the mass.
  EXPECT_GT(mass, 1.0 - std::erfc(4.0 / std::sqrt(2.0)) - 1e-12);
  for (int i = -r; i <= r; ++i) {
    EXPECT_NEAR(k[i + r], simpson_pixel(i, s) / mass, 1e-12) << "tap " << i;
    EXPECT_DOUBLE_EQ(k[i + r], k[r - i]);
  }
  // A box-integrated Gaussian has variance sigma^2 + 1/12 (before truncation).
  if (s > 4) {
    double var = 0.0;
    for (int i = -r; i <= r; ++i) var += k[i + r] * i * i;
    EXPECT_NEAR(var, s * s / 16.0 + 1.0 / 12.0, 2e-3 * var);
  }
}

INSTANTIATE_TEST_SUITE_P(Zones, GaussianKernel, ::testing::Range(0, 9));

TEST(GaussianBlur, ImpulseResponseIsTheOuterProductOfTheKernel) {
  const double s = tonemap::zone_scale(4);
  const std::vector<double> k = tonemap::gaussian_kernel(s);
  const int r = tonemap::gaussian_radius(s);
  tonemap::Plane p(41, 37, 1, 0.0);
  p.at(20, 18) = 1.0;
  const tonemap::Plane b = tonemap::gaussian_blur(p, s);
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      const int dx = x - 20, dy = y - 18;
      const double expected = std::abs(dx) <= r && std::abs(dy) <= r ? k[dx + r] * k[dy + r] : 0.0;
      EXPECT_NEAR(b.at(x, y), expected, 1e-17);
    }
  }
}

TEST(GaussianBlur, ConstantStaysConstantUpToTheClampedBorders) {
  tonemap::Plane p(13, 5, 1, 2.5);
  for (int i = 0; i < 9; ++i) {
    for (double v : tonemap::gaussian_blur(p, tonemap::zone_scale(i)).data)
      EXPECT_NEAR(v, 2.5, 1e-14);
  }
}

TEST(GaussianBlur, BordersAreClampedToTheEdge) {
  // A 1-pixel-wide image: every horizontal tap reads the same pixel.
  tonemap::Plane column(1, 9, 1);
  for (int y = 0; y < 9; ++y) column.at(0, y) = y;
  const double s = 2.56;
  const std::vector<double> k = tonemap::gaussian_kernel(s);
  const int r = tonemap::gaussian_radius(s);
  const tonemap::Plane b = tonemap::gaussian_blur(column, s);
  double expected = 0.0;
  for (int i = -r; i <= r; ++i) expected += k[i + r] * std::max(0, i);
  EXPECT_NEAR(b.at(0, 0), expected, 1e-15);
}

}  // namespace
