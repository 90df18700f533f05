// The fast path's colour recovery and global operator (cpu/color_recovery.cpp,
// cpu/global_operator.cpp) against the reference's per pixel, within the rounding of the
// polynomial pow and of the few float operations around it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cpu_test_support.hpp"
#include "tonemap/reference.hpp"

namespace {

using cpu_test::kU;

// (C / Lw)^a Ld: the ratio's rounding to float (u, and u more for the double reciprocal),
// which pow scales by a; pow's own bound (simd_math_test.cpp: ln 2 a (2^-22 + 2 u |log2 r|) +
// 2^-20), Ld's rounding to float and the product's (2 u).
double recovery_bound(double ratio, double a) {
  if (ratio <= 0) return 0.0;  // 0 exactly (or 0^0 = 1, and Ld)
  return 2 * kU * a + std::log(2.0) * a * (0x1p-22 + 2 * kU * std::abs(std::log2(ratio))) +
         0x1p-20 + 2 * kU;
}

tonemap::Image coloured_pixels(int channels) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> log_v(-6.0, 4.0);
  tonemap::Image image(97, 61, channels);
  for (float& v : image.data) v = static_cast<float>(std::pow(10.0, log_v(rng)));
  // Black, one-channel and grey pixels, a NaN and an infinite channel.
  for (int c = 0; c < channels; ++c) image.at(0, 0, c) = 0.0f;
  image.at(1, 0, 0) = 3.0f, image.at(1, 0, 1) = image.at(1, 0, 2) = 0.0f;
  image.at(2, 0, 0) = image.at(2, 0, 1) = image.at(2, 0, 2) = 0.4f;
  image.at(3, 0, 1) = std::numeric_limits<float>::quiet_NaN();
  image.at(4, 0, 2) = std::numeric_limits<float>::infinity();
  return image;
}

TEST(CpuColorRecovery, IsTheReferencesWithinThePowBound) {
  for (int channels : {3, 4}) {
    const tonemap::Image image = coloured_pixels(channels);
    for (double a : {0.0, 0.3, 0.6, 1.0, 2.0, 4.0}) {
      SCOPED_TRACE("saturation " + std::to_string(a) + ", channels " + std::to_string(channels));
      // Any Ld: the pixel's own luminance squashed, as the operators would give.
      tonemap::cpu::FloatPlane display(image.width, image.height);
      for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
          const double lw = tonemap::pixel_luminance(&image.at(x, y));
          display.at(x, y) = static_cast<float>(lw / (1 + lw));
        }
      }
      tonemap::Image got = image;
      tonemap::cpu::color_recovery(got, display, a, {});
      for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
          const float* in = &image.at(x, y);
          const double lw = tonemap::pixel_luminance(in);
          double want[4];
          tonemap::recover_color(in, channels, lw, display.at(x, y), a, want);
          for (int c = 0; c < channels; ++c) {
            const double ratio = lw > 0 ? tonemap::sanitize_sample(in[c]) / lw : 1.0;
            const double bound = c == 3 ? 0.0 : recovery_bound(ratio, a) * want[c] + 1e-37;
            ASSERT_NEAR(got.at(x, y, c), want[c], bound) << x << "," << y << " channel " << c;
          }
        }
      }
    }
  }
}

TEST(CpuColorRecovery, BurntOutChannelsStopAtTheLargestFloat) {
  tonemap::Image image(2, 1, 3);
  image.at(0, 0, 0) = 1.0f, image.at(0, 0, 1) = 0.1f, image.at(0, 0, 2) = 0.01f;
  image.at(1, 0, 0) = image.at(1, 0, 1) = image.at(1, 0, 2) = 0.0f;
  tonemap::cpu::FloatPlane display(2, 1);
  display.at(0, 0) = display.at(1, 0) = std::numeric_limits<float>::max();
  tonemap::cpu::color_recovery(image, display, 0.6, {});
  EXPECT_EQ(image.at(0, 0, 0), std::numeric_limits<float>::max());  // (C / Lw)^a > 1: capped
  for (int c = 0; c < 3; ++c) EXPECT_EQ(image.at(1, 0, c), 0.0f);   // black stays black
}

// The global operator's Ld is the reference's own arithmetic in double; what is left is colour
// recovery's bound.
TEST(CpuGlobalOperator, IsTheReferencesForEveryWhite) {
  const tonemap::Image image = cpu_test::real_image("interior");
  const double scale = 0.18 / 0.3;
  for (double white : {HUGE_VAL, 1e-20, 0.5, 3.0, 1e30}) {
    tonemap::Image got = image;
    tonemap::cpu::global_operator(got, scale, white, 0.6, {});
    for (size_t i = 0; i < image.pixels(); ++i) {
      const float* in = image.pixel(i);
      const double lw = tonemap::pixel_luminance(in);
      double want[3];
      tonemap::recover_color(in, 3, lw, tonemap::global_display(lw * scale, white), 0.6, want);
      for (int c = 0; c < 3; ++c) {
        const double ratio = lw > 0 ? tonemap::sanitize_sample(in[c]) / lw : 1.0;
        ASSERT_NEAR(got.pixel(i)[c], want[c], recovery_bound(ratio, 0.6) * want[c] + 1e-37)
            << "pixel " << i << ", white " << white;
      }
    }
  }
}

}  // namespace
