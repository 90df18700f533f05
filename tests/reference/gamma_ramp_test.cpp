// Reading a frame through a program's gamma ramp (reference/gamma_ramp.cpp): the X server's
// ramp of a gamma, the interpolation between entries, the continuation past 1, the values
// that pass untouched, and the linear frames' round trip through the sRGB curve.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tonemap/gamma_ramp.hpp"

namespace {

using tonemap::GammaRamp;

// (i / 255)^(1 / gamma) at every entry, to the 16-bit rounding.
TEST(GammaRamp, FromGammaIsTheServersRamp) {
  const GammaRamp ramp = GammaRamp::from_gamma(2.0, 1.0, 0.5);
  ASSERT_EQ(ramp.size(), 256);
  for (int i = 0; i < 256; ++i) {
    const double v = i / 255.0;
    EXPECT_NEAR(ramp.red[i] / 65535.0, std::sqrt(v), 0.5 / 65535) << i;
    EXPECT_NEAR(ramp.green[i] / 65535.0, v, 0.5 / 65535) << i;
    EXPECT_NEAR(ramp.blue[i] / 65535.0, v * v, 0.5 / 65535) << i;
  }
  EXPECT_FALSE(ramp.identity());
  EXPECT_TRUE(GammaRamp::from_gamma(1.0, 1.0, 1.0, 1024).identity());
  EXPECT_THROW(GammaRamp::from_gamma(0.0, 1.0, 1.0), std::invalid_argument);
}

TEST(GammaRamp, InterpolatesBetweenEntriesAndScalesPastOne) {
  GammaRamp ramp;
  ramp.red = ramp.green = ramp.blue = {0, 40000, 60000};  // entries at 0, 0.5, 1
  EXPECT_DOUBLE_EQ(ramp.at(0, 0.25), 20000 / 65535.0);
  EXPECT_DOUBLE_EQ(ramp.at(1, 0.75), 50000 / 65535.0);
  EXPECT_DOUBLE_EQ(ramp.at(2, 1.0), 60000 / 65535.0);
  EXPECT_DOUBLE_EQ(ramp.at(0, 3.0), 3 * 60000 / 65535.0);  // over-bright stays over-bright
  EXPECT_DOUBLE_EQ(ramp.at(0, -0.5), -0.5);
  EXPECT_TRUE(std::isnan(ramp.at(0, std::numeric_limits<double>::quiet_NaN())));
}

// Display values go through the ramp as they are; linear radiance goes through it in sRGB
// encoding: with the ramp of gamma g, v becomes decode(encode(v)^(1/g)), to the ramp's
// 16-bit entries and its interpolation (the curve's second derivative over 256 entries).
TEST(GammaRamp, FramesAreReadThroughItInTheirEncoding) {
  const GammaRamp ramp = GammaRamp::from_gamma(1.5, 1.5, 1.5);
  tonemap::Image display(4, 1, 3), linear(4, 1, 3);
  const float values[4] = {0.0f, 0.2f, 0.7f, 4.0f};
  for (int x = 0; x < 4; ++x)
    for (int c = 0; c < 3; ++c) display.at(x, 0, c) = linear.at(x, 0, c) = values[x];
  tonemap::apply_gamma_ramp(display, ramp, true);
  tonemap::apply_gamma_ramp(linear, ramp, false);
  const auto encode = [](double v) {
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
  };
  const auto decode = [](double e) {
    return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
  };
  for (int x = 0; x < 4; ++x) {
    const double v = values[x];
    const double through = v >= 1 ? v : std::pow(v, 1 / 1.5);
    EXPECT_NEAR(display.at(x, 0, 1), through, 2e-3) << v;
    const double e = encode(v);
    EXPECT_NEAR(linear.at(x, 0, 1), decode(e >= 1 ? e : std::pow(e, 1 / 1.5)),
                2e-3 * std::max(1.0, v))
        << v;
  }
  EXPECT_EQ(display.at(0, 0, 0), 0.0f);
}

}  // namespace
