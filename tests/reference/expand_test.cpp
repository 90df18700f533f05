// The expand stage (reference/expand.cpp): Banterle et al. 2006's inverse of Reinhard's curve.
// Its golden values are derived: the forward curve (global_display, Eq. 4) undone, the paper's
// closed form, and the ends of the curve.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tonemap/encode.hpp"
#include "tonemap/expand.hpp"
#include "tonemap/reference.hpp"

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// L -> Ld = L (1 + L / W^2) / (1 + L) -> L again, for L up to W (Ld up to 1). The forward
// curve rounds Ld by a few eps; its slope near L = W is about 2 / W^2, so L comes back within
// a few eps times (1 + W / 2) relative.
TEST(Expand, InverseUndoesTheForwardCurve) {
  for (double white : {1.0, 1.5, 8.0, 100.0, 1e4}) {
    for (double l = 1e-6; l <= white; l *= 1.37) {
      const double ld = tonemap::global_display(l, white);
      EXPECT_NEAR(tonemap::inverse_reinhard(ld, white), l, 8 * kEps * (1 + white / 2) * l)
          << "white " << white << ", L " << l;
    }
    EXPECT_NEAR(tonemap::inverse_reinhard(1.0, white), white, 4 * kEps * white);
  }
}

// Banterle et al.'s Eq.: Lw = L_max L_white / 2 (Ld - 1 + sqrt((1 - Ld)^2 + 4 Ld / L_white^2)).
// Its bracket is a difference of terms of size 1 - Ld: it carries a few eps of those, that is
// a few eps times (1 - Ld) / bracket relative (the cancellation our form avoids).
TEST(Expand, EqualsThePapersClosedForm) {
  const tonemap::Expansion e{.white = 4.0, .peak = 300.0};
  for (double ld = 0.01; ld <= 1.0; ld += 0.01) {
    const double bracket = ld - 1 + std::sqrt((1 - ld) * (1 - ld) + 4 * ld / (e.white * e.white));
    const double paper = e.peak * e.white / 2 * bracket;
    EXPECT_NEAR(ld * tonemap::expansion_ratio(ld, e), paper,
                8 * kEps * (1 + (1 - ld) / bracket) * paper)
        << ld;
  }
}

// 0, 1 and NaN: black stays black with the slope peak / W, white becomes the peak, NaN is
// black; a white of 1 is no expansion at all.
TEST(Expand, IsStableAtItsEnds) {
  const tonemap::Expansion e{.white = 1e4, .peak = 500.0};
  EXPECT_EQ(tonemap::inverse_reinhard(0.0, e.white), 0.0);
  EXPECT_EQ(tonemap::inverse_reinhard(std::nan(""), e.white), 0.0);
  EXPECT_EQ(tonemap::expansion_ratio(0.0, e), e.peak / e.white);
  EXPECT_EQ(tonemap::expansion_ratio(std::nan(""), e), e.peak / e.white);
  EXPECT_NEAR(tonemap::expansion_ratio(1.0, e), e.peak, 4 * kEps * e.peak);
  EXPECT_TRUE(std::isfinite(tonemap::expansion_ratio(1.0 - 1e-16, e)));
  for (double ld : {0.0, 1e-9, 0.3, 0.999, 1.0}) EXPECT_EQ(tonemap::inverse_reinhard(ld, 1.0), ld);
}

TEST(Expand, FrameIsDecodedExtendedPastWhiteAndScaledByTheRatioOfItsLuminance) {
  const float kNan = std::numeric_limits<float>::quiet_NaN();
  const float kInf = std::numeric_limits<float>::infinity();
  tonemap::Image display(5, 1, 4);
  const float px[5][4] = {{1, 1, 1, 0.5f},
                          {0, 0, 0, 1},
                          {kNan, -1, 0.5f, 1},
                          {kInf, 2.0f, 0.25f, 1},
                          {0.8f, 0.1f, 0, 1}};
  for (int x = 0; x < 5; ++x)
    for (int c = 0; c < 4; ++c) display.at(x, 0, c) = px[x][c];
  const tonemap::Expansion e{.white = 16.0, .peak = 100.0};
  const tonemap::Image out = tonemap::expand(display, e, true);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.at(0, 0, c), 100.0, 1e-4) << "white: the peak";
  EXPECT_EQ(out.at(0, 0, 3), 0.5f) << "alpha passes";
  for (int c = 0; c < 3; ++c) EXPECT_EQ(out.at(1, 0, c), 0.0f) << "black stays black";
  EXPECT_EQ(out.at(2, 0, 0), 0.0f) << "NaN: 0";
  EXPECT_EQ(out.at(2, 0, 1), 0.0f) << "negative: 0";
  // +Inf is display white; 2 is white and one more white past it, added linearly: the pixel
  // (1, 2, decode(0.25)) is at least white in luminance, so its ratio is the peak's.
  EXPECT_NEAR(out.at(3, 0, 0), 100.0, 1e-4) << "+Inf: white, times the peak";
  EXPECT_NEAR(out.at(3, 0, 1), 200.0, 2e-4) << "2: twice white, times the peak";
  EXPECT_NEAR(out.at(3, 0, 2), tonemap::srgb_decode(0.25) * 100.0, 1e-4);
  // A red: decoded, its luminance Ld, each channel times expansion_ratio(Ld).
  const double r = tonemap::srgb_decode(0.8), g = tonemap::srgb_decode(0.1);
  const double ratio = tonemap::expansion_ratio(tonemap::rec709_luminance(r, g, 0), e);
  EXPECT_NEAR(out.at(4, 0, 0), r * ratio, 1e-6 * r * ratio);
  EXPECT_NEAR(out.at(4, 0, 1), g * ratio, 1e-6 * g * ratio);
  EXPECT_EQ(out.at(4, 0, 2), 0.0f);
  // Taken as linear display values, nothing is decoded.
  EXPECT_NEAR(tonemap::expand(display, e, false).at(4, 0, 0),
              0.8 * tonemap::expansion_ratio(tonemap::rec709_luminance(0.8, 0.1, 0), e), 1e-4);
}

}  // namespace
