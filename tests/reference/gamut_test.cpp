// The gamut stage (reference/gamut.cpp): out-of-range display colours brought into range with
// their hue kept, where clipping each channel shifts it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.hpp"
#include "tonemap/io.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace {

// A saturated red of the world, (1, 0.05, 0.02) times 4, recovered at Ld = 0.6 with the
// default saturation: its red passes 1 (about 1.5).
void saturated_red(double* rgb) {
  const float in[3] = {4.0f, 0.2f, 0.08f};
  tonemap::recover_color(in, 3, tonemap::pixel_luminance(in), 0.6, 0.6, rgb);
}

TEST(Gamut, SaturatedRedKeepsItsHueUnderScale) {
  double rgb[3];
  saturated_red(rgb);
  ASSERT_GT(rgb[0], 1.2);
  const double green_over_red = rgb[1] / rgb[0], blue_over_red = rgb[2] / rgb[0];
  double scaled[3] = {rgb[0], rgb[1], rgb[2]};
  tonemap::fit_gamut(scaled, tonemap::Gamut::Scale);
  EXPECT_DOUBLE_EQ(scaled[0], 1.0);
  EXPECT_NEAR(scaled[1] / scaled[0], green_over_red, 1e-15) << "the chromaticity is kept";
  EXPECT_NEAR(scaled[2] / scaled[0], blue_over_red, 1e-15);
  // What clipping each channel does instead: the green's share grows by the clipped red's
  // factor, towards orange.
  double clipped[3] = {rgb[0], rgb[1], rgb[2]};
  tonemap::fit_gamut(clipped, tonemap::Gamut::Clip);
  for (double& v : clipped) v = std::min(v, 1.0);  // the encoding's clamp
  EXPECT_NEAR(clipped[1] / clipped[0], green_over_red * rgb[0], 1e-15);
}

TEST(Gamut, DesaturateKeepsLuminanceAndTheDirectionFromGrey) {
  double rgb[3];
  saturated_red(rgb);
  const double y = tonemap::rec709_luminance(rgb[0], rgb[1], rgb[2]);
  ASSERT_LT(y, 1.0);
  double out[3] = {rgb[0], rgb[1], rgb[2]};
  tonemap::fit_gamut(out, tonemap::Gamut::Desaturate);
  EXPECT_NEAR(tonemap::rec709_luminance(out[0], out[1], out[2]), y, 1e-15);
  EXPECT_NEAR(std::max({out[0], out[1], out[2]}), 1.0, 1e-15);
  // C' - Y = t (C - Y), the same t for every channel: the hue (the direction from the white
  // point in chromaticity) is kept.
  const double t = (out[0] - y) / (rgb[0] - y);
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 1.0);
  for (int c = 1; c < 3; ++c) EXPECT_NEAR(out[c] - y, t * (rgb[c] - y), 1e-15);
}

TEST(Gamut, LeavesColoursInRangeAndTurnsBrighterThanWhiteToWhite) {
  for (tonemap::Gamut g :
       {tonemap::Gamut::Clip, tonemap::Gamut::Scale, tonemap::Gamut::Desaturate}) {
    double in_range[3] = {1.0, 0.5, 0.0};
    tonemap::fit_gamut(in_range, g);
    EXPECT_EQ(in_range[0], 1.0);
    EXPECT_EQ(in_range[1], 0.5);
    EXPECT_EQ(in_range[2], 0.0);
  }
  double bright[3] = {3.0, 1.2, 0.9};
  tonemap::fit_gamut(bright, tonemap::Gamut::Desaturate);
  for (double v : bright) EXPECT_EQ(v, 1.0);
  double clip[3] = {3.0, 1.2, 0.9};
  tonemap::fit_gamut(clip, tonemap::Gamut::Clip);
  EXPECT_EQ(clip[0], 3.0) << "clip is the encoding's";
}

// Through tone_map on a real image: every pixel in range, and those clip leaves in range are
// untouched.
TEST(Gamut, ToneMapAppliesItAfterColourRecovery) {
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/studio.exr"));
  tonemap::ToneMapParams params;
  params.saturation = 1.0;  // the chromaticity kept: brighter colours pass 1
  const tonemap::ImageD clip = tonemap::tone_map(image, params).image;
  for (tonemap::Gamut g : {tonemap::Gamut::Scale, tonemap::Gamut::Desaturate}) {
    params.gamut = g;
    const tonemap::ImageD fitted = tonemap::tone_map(image, params).image;
    size_t out_of_range = 0;
    for (size_t i = 0; i < clip.pixels(); ++i) {
      const double* a = clip.pixel(i);
      const double* b = fitted.pixel(i);
      const double largest = std::max({a[0], a[1], a[2]});
      if (largest > 1.0) {
        ++out_of_range;
        EXPECT_LE(std::max({b[0], b[1], b[2]}), 1.0 + 1e-15);
      } else {
        for (int c = 0; c < 3; ++c) ASSERT_EQ(a[c], b[c]) << i;
      }
    }
    EXPECT_GT(out_of_range, 0u) << "the image tests the stage";
  }
}

}  // namespace
