#include <gtest/gtest.h>

#include <cmath>

#include "tonemap/metrics.hpp"

namespace {

TEST(Metrics, Equations7And8OnAHandComputedPair) {
  tonemap::ImageD ref(2, 1, 3), test(2, 1, 3);
  ref.data = {1.0, 0.5, 0.25, 0.1, 0.2, 0.4};
  test.data = {1.01, 0.5, 0.25, 0.1, 0.2, 0.38};  // +1 % and -5 %
  const tonemap::ErrorMetrics m = tonemap::compare(ref, test, {});
  EXPECT_NEAR(m.rms_percent, 100.0 * std::sqrt((0.01 * 0.01 + 0.05 * 0.05) / 6.0), 1e-10);
  EXPECT_NEAR(m.mean_percent, 100.0 * (0.01 + 0.05) / 6.0, 1e-10);
  EXPECT_NEAR(m.max_abs, 0.02, 1e-15);
  EXPECT_EQ(m.samples, 6u);
}

TEST(Metrics, FloorBoundsRelativeErrorsNearBlack) {
  tonemap::ImageD ref(1, 1, 3, 0.0), test(1, 1, 3, 1e-4);
  tonemap::CompareOptions options;
  options.floor = 1e-3;
  EXPECT_NEAR(tonemap::compare(ref, test, options).rms_percent, 10.0, 1e-10);
}

TEST(Metrics, PsnrOfIdenticalImagesIsInfiniteAndOneLsbIsKnown) {
  tonemap::ImageD a(4, 4, 3, 0.5);
  EXPECT_TRUE(std::isinf(tonemap::compare(a, a, {}).psnr_db));
  tonemap::ImageD b = a;
  b.data[0] = 0.51;  // 188 -> 189 after encoding: one sample of 48 off by one
  const double mse = 1.0 / 48.0;
  EXPECT_NEAR(tonemap::compare(a, b, {}).psnr_db, 10 * std::log10(255.0 * 255.0 / mse), 1e-9);
}

TEST(Metrics, NonFiniteSamplesAreSkippedAndCountedAndBordersLeftOut) {
  tonemap::ImageD ref(5, 5, 3, 0.5), test(5, 5, 3, 0.5);
  test.at(2, 2, 1) = NAN;
  test.at(0, 0, 0) = 0.9;
  tonemap::CompareOptions options;
  EXPECT_EQ(tonemap::compare(ref, test, options).skipped, 1u);
  options.border = 1;
  const tonemap::ErrorMetrics m = tonemap::compare(ref, test, options);
  EXPECT_EQ(m.samples, 9u * 3 - 1);
  EXPECT_EQ(m.max_abs, 0.0);
  options.luminance = true;
  EXPECT_EQ(tonemap::compare(ref, test, options).samples, 8u);
}

TEST(Metrics, SizeMismatchIsRejected) {
  EXPECT_THROW(tonemap::compare(tonemap::ImageD(2, 2, 3), tonemap::ImageD(2, 3, 3), {}),
               std::invalid_argument);
}

}  // namespace

namespace {

TEST(Metrics, InvalidFloorAndHugeBorderAreRejectedCleanly) {
  tonemap::ImageD a(4, 4, 3, 0.5);
  tonemap::CompareOptions options;
  options.floor = NAN;
  EXPECT_THROW(tonemap::compare(a, a, options), std::invalid_argument);
  options = {};
  options.border = 2000000000;
  try {
    tonemap::compare(a, a, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "the border leaves no pixel to compare");
  }
}

}  // namespace
