// The fast path's luminance and log-average (cpu/luminance.cpp, cpu/log_average.cpp) against
// the reference's on the real images and on every kind of sample the sanitiser replaces.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cpu_test_support.hpp"
#include "tonemap/reference.hpp"

namespace {

using cpu_test::kU;

tonemap::Image special_samples() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float values[] = {0.0f,  -0.0f,  1.0f,  nan,   inf,    -inf,
                          -3.0f, 1e-42f, 3e38f, 0.18f, 1e-30f, 65504.0f};
  tonemap::Image image(37, 23, 4);
  for (size_t i = 0; i < image.data.size(); ++i) image.data[i] = values[(i * 7 + i / 5) % 12];
  return image;
}

// Lw is the reference's sum in double rounded to float: equal, or one float ulp off where
// the x86-64-v3 clone's fused multiply-adds moved the double across a rounding boundary.
void expect_luminance_of(const tonemap::Image& image) {
  tonemap::SanitizeCounts want;
  const tonemap::Plane ref = tonemap::luminance(image, &want);
  tonemap::cpu::FloatPlane lw(image.width, image.height);
  const tonemap::SanitizeCounts got = tonemap::cpu::luminance(image, lw, {});
  EXPECT_EQ(got.nan, want.nan);
  EXPECT_EQ(got.positive_infinity, want.positive_infinity);
  EXPECT_EQ(got.negative_infinity, want.negative_infinity);
  EXPECT_EQ(got.negative, want.negative);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const float r = static_cast<float>(ref.at(x, y));
      const float g = lw.at(x, y);
      ASSERT_TRUE(g == r || g == std::nextafter(r, 0.0f) ||
                  g == std::nextafter(r, std::numeric_limits<float>::infinity()))
          << x << "," << y << ": " << g << " against " << r;
    }
  }
}

TEST(CpuLuminance, IsTheReferencesRoundedToFloatWithTheSameCounts) {
  expect_luminance_of(special_samples());
  for (const std::string& name : cpu_test::real_images()) {
    SCOPED_TRACE(name);
    expect_luminance_of(cpu_test::real_image(name));
  }
}

// Each term: delta + Lw rounded to float (u relative, u / ln 2 in log2), log2's mantissa part
// within 2^-22 (simd_math_test.cpp), Lw's own rounding to float (u); in the worst case all of
// one sign, so the mean of the logs moves by 2^-22 + 2 u / ln 2 and the log-average by ln 2
// times that, relative.
constexpr double kPolynomialBound = 0.6931471805599453 * 0x1p-22 + 2 * kU;
// libm's log2 in double leaves Lw's rounding alone.
constexpr double kLibmBound = kU + 1e-15;

TEST(CpuLogAverage, WithinTheRoundingOfItsTermsOnEveryImage) {
  std::vector<tonemap::Image> images = {special_samples(), tonemap::Image(8, 8, 3, 0.0f)};
  for (const std::string& name : cpu_test::real_images())
    images.push_back(cpu_test::real_image(name));
  for (const tonemap::Image& image : images) {
    const double want = tonemap::log_average(tonemap::luminance(image), 1e-5);
    tonemap::cpu::FloatPlane lw(image.width, image.height);
    tonemap::cpu::luminance(image, lw, {});
    tonemap::cpu::Options libm;
    libm.math = tonemap::cpu::Math::Libm;
    EXPECT_NEAR(tonemap::cpu::log_average(lw, 1e-5, {}), want, kPolynomialBound * want);
    EXPECT_NEAR(tonemap::cpu::log_average(lw, 1e-5, libm), want, kLibmBound * want);
  }
  // An all-black frame: exp(log(delta)).
  tonemap::cpu::FloatPlane black(5, 3);
  for (int y = 0; y < 3; ++y) std::fill(black.row(y), black.row(y) + 5, 0.0f);
  EXPECT_NEAR(tonemap::cpu::log_average(black, 1e-5, {}), 1e-5, kPolynomialBound * 1e-5);
}

TEST(CpuLogAverage, DoesNotDependOnTheNumberOfThreads) {
  const tonemap::Image image = cpu_test::real_image("forest");
  tonemap::cpu::FloatPlane lw(image.width, image.height);
  tonemap::cpu::luminance(image, lw, {});
  const double one = tonemap::cpu::log_average(lw, 1e-5, cpu_test::with_threads(1));
  for (int threads : {2, 3, 8}) {
    EXPECT_EQ(tonemap::cpu::log_average(lw, 1e-5, cpu_test::with_threads(threads)), one) << threads;
  }
}

}  // namespace
