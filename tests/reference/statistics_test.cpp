#include <gtest/gtest.h>

#include <cmath>

#include "tonemap/statistics.hpp"

namespace {

TEST(Statistics, CountsBadPixelsAndMeasuresTheRange) {
  tonemap::Image image(100, 1, 3);
  for (int x = 0; x < 100; ++x) {
    for (int c = 0; c < 3; ++c)
      image.at(x, 0, c) = static_cast<float>(std::pow(10.0, x / 10.0 - 5.0));
  }
  image.at(0, 0, 0) = NAN;
  image.at(1, 0, 1) = INFINITY;
  image.at(2, 0, 2) = -1.0f;
  for (int c = 0; c < 3; ++c) image.at(3, 0, c) = 0.0f;
  const tonemap::ImageStatistics s = tonemap::image_statistics(image);
  EXPECT_EQ(s.nan_pixels, 1u);
  EXPECT_EQ(s.infinite_pixels, 1u);
  EXPECT_EQ(s.negative_pixels, 1u);
  EXPECT_EQ(s.zero_luminance_pixels, 1u);
  EXPECT_EQ(s.min_luminance, 0.0);
  EXPECT_NEAR(s.max_luminance, 3.4028234663852886e38 * 0.7152 + 0.2126 * 1e-4 + 0.0722 * 1e-4,
              1e25);
  EXPECT_NEAR(s.robust_dynamic_range_log10, std::log10(s.percentile_99 / s.percentile_1), 1e-12);
  EXPECT_GT(s.dynamic_range_log10, 40.0);  // the +Inf sample counts as FLT_MAX
}

}  // namespace
