// One frame through the whole reference (reference/pipeline.cpp, tone_map): closed forms,
// the key luminance of a sequence, either operator, and finite output for any input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace {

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

// max_lift: a constant frame of 0.01 has a / L̄w = 0.18 / (0.01 + delta), about 18; capped at
// 1 it keeps L = Lw, Ld = 0.01 / 1.01, in the reference and its row form;
// a cap above the frame's own scale changes nothing.
TEST(ToneMap, MaxLiftCapsTheScaleOfADarkFrame) {
  const double c = 0.01;
  const tonemap::Image image(16, 16, 3, static_cast<float>(c));
  tonemap::ToneMapParams params;
  params.saturation = 1.0;
  params.max_lift = 1.0;
  const double stored = static_cast<float>(c);  // the image's value
  const double expected = stored / (1 + stored);
  for (double v : tonemap::tone_map(image, params).image.data) EXPECT_NEAR(v, expected, 1e-15);
  tonemap::tone_map_global_rows(image, params, {}, [&](int, const double* row) {
    for (int i = 0; i < 16 * 3; ++i) EXPECT_NEAR(row[i], expected, 1e-15);
  });
  const tonemap::ImageD free = tonemap::tone_map(image, {}).image;
  params.max_lift = 100.0;
  params.saturation = tonemap::ToneMapParams{}.saturation;
  EXPECT_EQ(tonemap::tone_map(image, params).image.data, free.data);
  EXPECT_GT(free.data[0], 0.9 * 18 * c / (1 + 18 * c)) << "uncapped, the frame is lifted";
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

TEST(ToneMap, ZoneZeroIsTheGlobalOperatorAndZonesChangeTheResult) {
  tonemap::Image image(32, 16, 3);
  for (size_t i = 0; i < image.pixels(); ++i) {
    for (int c = 0; c < 3; ++c)
      image.pixel(i)[c] = static_cast<float>(std::pow(10.0, (i % 32) / 8.0 - 2.0));
  }
  tonemap::ToneMapParams global;
  tonemap::ToneMapParams local;
  local.zones = 8;
  const auto g = tonemap::tone_map(image, global);
  const auto l = tonemap::tone_map(image, local);
  EXPECT_TRUE(g.zone_counts.empty());
  EXPECT_EQ(l.zone_counts.size(), 8u);
  double max_diff = 0.0;
  for (size_t i = 0; i < g.image.data.size(); ++i)
    max_diff = std::max(max_diff, std::abs(g.image.data[i] - l.image.data[i]));
  EXPECT_GT(max_diff, 1e-3);
}

}  // namespace
