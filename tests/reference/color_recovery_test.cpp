#include <gtest/gtest.h>

#include <cmath>

#include "tonemap/reference.hpp"

namespace {

struct Fixture {
  tonemap::Image image{3, 1, 3};
  tonemap::Plane lw, ld;
  Fixture() {
    const float px[3][3] = {{4.0f, 1.0f, 0.25f}, {0.0f, 0.0f, 0.0f}, {0.0f, 2.0f, 0.0f}};
    for (int x = 0; x < 3; ++x) {
      for (int c = 0; c < 3; ++c) image.at(x, 0, c) = px[x][c];
    }
    lw = tonemap::luminance(image);
    ld = lw;
    for (double& v : ld.data) v = v / (1 + v);
  }
};

TEST(ColorRecovery, SaturationOneKeepsChromaticityAndDisplayLuminance) {
  Fixture f;
  const tonemap::ImageD out = tonemap::color_recovery(f.image, f.lw, f.ld, 1.0);
  const double* p = out.pixel(0);
  EXPECT_NEAR(0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2], f.ld.data[0], 1e-15);
  EXPECT_NEAR(p[0] / p[1], 4.0, 1e-14);
  EXPECT_NEAR(p[2] / p[1], 0.25, 1e-14);
}

TEST(ColorRecovery, Equation6) {
  Fixture f;
  const double alpha = 0.6;
  const tonemap::ImageD out = tonemap::color_recovery(f.image, f.lw, f.ld, alpha);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(out.at(0, 0, c), std::pow(f.image.at(0, 0, c) / f.lw.data[0], alpha) * f.ld.data[0],
                1e-15);
  }
}

TEST(ColorRecovery, SaturationZeroIsGreyAndBlackStaysBlack) {
  Fixture f;
  const tonemap::ImageD out = tonemap::color_recovery(f.image, f.lw, f.ld, 0.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_DOUBLE_EQ(out.at(0, 0, c), f.ld.data[0]);
    EXPECT_EQ(out.at(1, 0, c), 0.0);
    EXPECT_DOUBLE_EQ(out.at(2, 0, c), f.ld.data[2]);  // 0^0 = 1: fully desaturated
  }
}

TEST(ColorRecovery, AlphaIsCopied) {
  tonemap::Image rgba(1, 1, 4, 1.0f);
  rgba.data[3] = 0.25f;
  const tonemap::Plane lw = tonemap::luminance(rgba);
  const tonemap::ImageD out = tonemap::color_recovery(rgba, lw, lw, 0.6);
  EXPECT_EQ(out.channels, 4);
  EXPECT_EQ(out.data[3], 0.25);
}

}  // namespace
