#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(GlobalOperator, Equation3) {
  tonemap::Plane l(4, 1, 1);
  l.data = {0.0, 0.5, 1.0, 1e300};
  const tonemap::Plane ld = tonemap::global_operator(l, kInf);
  EXPECT_EQ(ld.data[0], 0.0);
  EXPECT_DOUBLE_EQ(ld.data[1], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(ld.data[2], 0.5);
  EXPECT_DOUBLE_EQ(ld.data[3], 1.0);
}

TEST(GlobalOperator, BurnOutMapsWhiteToOne) {
  tonemap::Plane l(3, 1, 1);
  l.data = {0.25, 2.0, 7.0};
  const double white = tonemap::resolve_white(tonemap::White{tonemap::White::Mode::Max}, l);
  EXPECT_EQ(white, 7.0);
  const tonemap::Plane ld = tonemap::global_operator(l, white);
  EXPECT_DOUBLE_EQ(ld.data[2], 1.0);
  EXPECT_DOUBLE_EQ(ld.data[0], 0.25 * (1 + 0.25 / 49.0) / 1.25);
  EXPECT_EQ(tonemap::resolve_white(tonemap::White::parse("3.5"), l), 3.5);
  EXPECT_EQ(tonemap::resolve_white(tonemap::White::parse("inf"), l), kInf);
}

TEST(GlobalOperator, BlackImageWithMaxWhiteStaysBlack) {
  tonemap::Plane l(8, 8, 1, 0.0);
  EXPECT_EQ(tonemap::resolve_white(tonemap::White{tonemap::White::Mode::Max}, l), kInf);
}

TEST(ToneMap, ConstantImageHasTheClosedFormResult) {
  // Lw = c everywhere: log-average c + delta, L = a c / (c + delta), Ld = L / (1 + L).
  const double c = 3.0, a = 0.18, delta = 1e-5;
  const tonemap::Image image(16, 9, 3, static_cast<float>(c));
  tonemap::ToneMapParams params;
  params.saturation = 1.0;
  const tonemap::FrameResult r = tonemap::tone_map(image, params);
  const double l = a * c / (c + delta);
  EXPECT_NEAR(r.log_average, c + delta, 1e-14);
  for (double v : r.image.data) EXPECT_NEAR(v, l / (1 + l), 1e-15);

  params.white = tonemap::White{tonemap::White::Mode::Max};  // pfstmo's default: all white
  for (double v : tonemap::tone_map(image, params).image.data) EXPECT_NEAR(v, 1.0, 1e-15);
}

TEST(ToneMap, KeyLuminanceOverridesTheFrameAverage) {
  const tonemap::Image image(4, 4, 3, 2.0f);
  tonemap::ToneMapParams params;
  const tonemap::FrameResult r =
      tonemap::tone_map(image, params, [](double) { return 0.18 * 2.0; });
  EXPECT_DOUBLE_EQ(r.key_luminance, 0.36);
  EXPECT_NEAR(r.image.data[0], 1.0 / 2.0, 1e-15);  // L = 0.18 / 0.36 * 2 = 1
}

TEST(ToneMap, NonFiniteAndNegativeInputsGiveFiniteOutput) {
  tonemap::Image image(5, 1, 3, 1.0f);
  image.at(0, 0, 0) = std::numeric_limits<float>::quiet_NaN();
  image.at(1, 0, 1) = std::numeric_limits<float>::infinity();
  image.at(2, 0, 2) = -std::numeric_limits<float>::infinity();
  image.at(3, 0, 0) = -5.0f;
  for (int zones : {0, 8}) {
    tonemap::ToneMapParams params;
    params.zones = zones;
    const tonemap::FrameResult r = tonemap::tone_map(image, params);
    EXPECT_EQ(r.sanitized.nan, 1u);
    EXPECT_EQ(r.sanitized.positive_infinity, 1u);
    EXPECT_EQ(r.sanitized.negative_infinity, 1u);
    EXPECT_EQ(r.sanitized.negative, 1u);
    for (double v : r.image.data) {
      EXPECT_TRUE(std::isfinite(v));
      EXPECT_GE(v, 0.0);
    }
  }
  EXPECT_EQ(tonemap::sanitize_sample(std::numeric_limits<float>::infinity()),
            std::numeric_limits<float>::max());
}

}  // namespace

namespace {

TEST(ToneMap, AbsurdParametersStillGiveFiniteOutput) {
  tonemap::Image image(6, 2, 3, 0.5f);
  image.at(1, 0, 1) = INFINITY;
  for (int zones : {0, 8}) {
    tonemap::ToneMapParams params;
    params.zones = zones;
    params.key = 1e308;  // key / L̄w overflows to +inf
    for (double v : tonemap::tone_map(image, params).image.data)
      EXPECT_TRUE(std::isfinite(v)) << zones;
  }
  tonemap::ToneMapParams params;
  params.white = tonemap::White::parse("1e-300");  // 1 / white^2 overflows
  for (double v : tonemap::tone_map(image, params).image.data) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
