// The luminance stage of the reference (reference/luminance.cpp, docs/operator.md §1, §2):
// sanitising of each sample and Rec. 709 luminance, with the replacements counted.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>

#include "tonemap/reference.hpp"

namespace {

TEST(Luminance, SanitisingReplacesWhatIsNotAFiniteNonNegativeValue) {
  EXPECT_EQ(tonemap::sanitize_sample(NAN), 0.0);
  EXPECT_EQ(tonemap::sanitize_sample(-INFINITY), 0.0);
  EXPECT_EQ(tonemap::sanitize_sample(INFINITY), static_cast<double>(FLT_MAX));
  EXPECT_EQ(tonemap::sanitize_sample(-2.5f), 0.0);
  EXPECT_EQ(tonemap::sanitize_sample(-0.0f), 0.0);  // -0 == 0: kept, it adds nothing
  EXPECT_EQ(tonemap::sanitize_sample(1e-45f), static_cast<double>(1e-45f)) << "denormals stay";
  EXPECT_EQ(tonemap::sanitize_sample(FLT_MAX), static_cast<double>(FLT_MAX));
}

// Rec. 709 weights (ITU-R BT.709-6 §3.3): a pure primary's luminance is its weight, white's 1.
TEST(Luminance, Rec709WeightsOfThePrimaries) {
  tonemap::Image image(4, 1, 3, 0.0f);
  image.at(0, 0, 0) = 1;
  image.at(1, 0, 1) = 1;
  image.at(2, 0, 2) = 1;
  for (int c = 0; c < 3; ++c) image.at(3, 0, c) = 2;
  const tonemap::Plane lw = tonemap::luminance(image);
  EXPECT_DOUBLE_EQ(lw.at(0, 0), 0.2126);
  EXPECT_DOUBLE_EQ(lw.at(1, 0), 0.7152);
  EXPECT_DOUBLE_EQ(lw.at(2, 0), 0.0722);
  EXPECT_NEAR(lw.at(3, 0), 2.0, 1e-15);
}

// Each replaced sample counted once, by kind; alpha is not a colour sample.
TEST(Luminance, CountsEveryReplacementByKind) {
  tonemap::Image image(3, 2, 4, 1.0f);
  image.at(0, 0, 0) = NAN;
  image.at(1, 0, 1) = NAN;
  image.at(2, 0, 2) = INFINITY;
  image.at(0, 1, 1) = -INFINITY;
  image.at(1, 1, 0) = -1;
  image.at(2, 1, 2) = -0.0f;  // not negative: IEEE -0 compares equal to 0
  image.at(2, 1, 3) = NAN;    // alpha
  tonemap::SanitizeCounts counts;
  const tonemap::Plane lw = tonemap::luminance(image, &counts);
  EXPECT_EQ(counts.nan, 2u);
  EXPECT_EQ(counts.positive_infinity, 1u);
  EXPECT_EQ(counts.negative_infinity, 1u);
  EXPECT_EQ(counts.negative, 1u);
  EXPECT_EQ(counts.total(), 5u);
  EXPECT_DOUBLE_EQ(lw.at(0, 0), 0.7152 + 0.0722);
  EXPECT_DOUBLE_EQ(lw.at(2, 0), 0.2126 + 0.7152 + 0.0722 * FLT_MAX);
  EXPECT_DOUBLE_EQ(lw.at(0, 1), 0.2126 + 0.0722);
}

}  // namespace
