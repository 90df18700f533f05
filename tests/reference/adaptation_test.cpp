#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tonemap/adaptation.hpp"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Adaptation, FirstFrameStartsAdapted) {
  tonemap::Adaptation a;
  EXPECT_FALSE(a.initialised());
  EXPECT_DOUBLE_EQ(a.update(42.0, 1.0 / 60), 42.0);
  EXPECT_TRUE(a.initialised());
}

TEST(Adaptation, ExactStepResponseInTheLogDomain) {
  tonemap::AdaptationParams p{0.1, 0.4, kInf};
  tonemap::Adaptation a(p);
  a.update(1.0, 0.01);
  const double dt = 0.01;
  for (int k = 1; k <= 100; ++k) {
    // The first bright frame is shown adapted to the dark one before it; from then on
    // log L(t) = log L* + (log L0 - log L*) e^(-t / tau), brighter target: tau_up.
    const double expected = std::exp(std::log(100.0) * (1.0 - std::exp(-(k - 1) * dt / p.tau_up)));
    EXPECT_NEAR(a.update(100.0, dt), expected, 1e-12 * expected) << "step " << k;
  }
  tonemap::Adaptation down(p);
  down.update(100.0, dt);
  const double expected = std::exp(std::log(100.0) * std::exp(-0.3 / p.tau_down));
  double got = 0;
  for (int k = 0; k < 31; ++k) got = down.update(1.0, dt);  // 30 intervals on the dark frames
  EXPECT_NEAR(got, expected, 1e-12 * expected);             // darker target: tau_down
}

TEST(Adaptation, StableMonotoneAndNoOvershootForAnyStepRatio) {
  for (double ratio = 1e-6; ratio <= 1e6; ratio *= 10) {
    tonemap::Adaptation a({1.0, 1.0, kInf});
    a.update(1e-3, 1.0);
    double previous = 1e-3;
    for (int k = 0; k < 200; ++k) {
      const double v = a.update(1e3, ratio);
      ASSERT_TRUE(std::isfinite(v));
      ASSERT_GE(v, previous) << "ratio " << ratio;
      ASSERT_LE(v, 1e3 * (1 + 1e-15)) << "ratio " << ratio;
      previous = v;
    }
    if (ratio >= 1) {
      EXPECT_NEAR(previous, 1e3, 1e-9);
    }
  }
}

TEST(Adaptation, TimeStepIsCappedByDtMax) {
  tonemap::Adaptation capped({0.5, 0.5, 0.1});
  tonemap::Adaptation exact({0.5, 0.5, kInf});
  capped.update(1.0, 0.1);
  exact.update(1.0, 0.1);
  capped.update(10.0, 0.1);
  exact.update(10.0, 0.1);
  EXPECT_DOUBLE_EQ(capped.update(10.0, 10.0), exact.update(10.0, 0.1));
  EXPECT_LT(exact.luminance(), 10.0);
}

TEST(Adaptation, NonFiniteAndNonPositiveInputsLeaveTheStateUnchanged) {
  tonemap::Adaptation a;
  a.update(5.0, 0.1);
  for (double target : {kNaN, kInf, -kInf, 0.0, -1.0}) EXPECT_DOUBLE_EQ(a.update(target, 0.1), 5.0);
  for (double dt : {kNaN, kInf, -kInf, 0.0, -0.5}) EXPECT_DOUBLE_EQ(a.update(50.0, dt), 5.0);
  tonemap::Adaptation fresh;
  EXPECT_DOUBLE_EQ(fresh.update(kNaN, 0.1), 1.0);
  EXPECT_FALSE(fresh.initialised());
}

TEST(Adaptation, ZeroTauAdaptsAtOnceAndResetSnaps) {
  tonemap::Adaptation a({0.0, 0.0, 0.1});
  a.update(1.0, 0.1);
  EXPECT_DOUBLE_EQ(a.update(1e6, 1e-9), 1.0);  // shown adapted to the frame before
  EXPECT_DOUBLE_EQ(a.update(1e6, 1e-9), 1e6);  // after any time on screen: adapted at once
  tonemap::Adaptation b;
  b.update(1.0, 0.1);
  b.reset();
  EXPECT_NEAR(b.update(1e4, 0.01), 1e4, 1e-10);
}

// The same wall-clock history at 10, 30, 60 and 240 frames per second gives the same
// adapted luminance (the dt cap off): each frame's target is held while it is on screen.
// With the cap on, low frame rates adapt slower (Goodnight et al. section 6.2).
//
// The scene changes at 0.5, 2.0 and 2.7 s, on a frame at every rate (k / fps is the same
// double), so every rate follows the same exact solution and differs only by rounding. An
// update rounds the log state by at most 2.5 ulps of the largest |log| here (log 0.01: the
// difference, the product and the sum, each half an ulp of at most twice that), and forgets
// an earlier error by the factor e^(-dt/tau) per frame, so a run carries at most
// 2.5 ulp / (1 - e^(-dt/tau)) of error: 96 frames' worth at 240 fps with tau_down = 0.4 s.
// Two runs, and exp's half ulp each: the bound below, 4e-13 relative. (Measured: 2.7e-15.)
TEST(Adaptation, IndependentOfTheFrameRate) {
  auto scene = [](double t) { return t < 0.5 ? 0.01 : t < 2.0 ? 100.0 : t < 2.7 ? 3.0 : 0.01; };
  auto run = [&](int fps, double dt_max, double at) {
    tonemap::Adaptation a({0.1, 0.4, dt_max});
    double l = 0;
    for (int k = 0; k <= static_cast<int>(std::lround(at * fps)); ++k)
      l = a.update(scene(static_cast<double>(k) / fps), k == 0 ? 0.0 : 1.0 / fps);
    return l;
  };
  const double log_ulp = std::nextafter(-std::log(0.01), 10.0) + std::log(0.01);
  const double memory = 1.0 / -std::expm1(-(1.0 / 240) / 0.4);
  const double bound = 2 * 2.5 * log_ulp * memory + 0x1p-53;
  for (double at : {0.6, 1.0, 2.0, 2.2, 2.7, 3.0}) {
    const double reference = run(240, kInf, at);
    for (int fps : {10, 30, 60})
      EXPECT_NEAR(run(fps, kInf, at), reference, bound * reference) << fps << " fps, t = " << at;
  }
  // With the default cap of 0.1 s, 5 fps adapts visibly slower than 60 fps.
  const double slow = run(5, 0.1, 1.0), fast = run(60, 0.1, 1.0);
  EXPECT_LT(slow, 0.9 * fast);
}

// Hitches of 10 s, zero, negative and NaN steps, and tiny ones: monotone towards the target,
// never non-finite, never past it.
TEST(Adaptation, HitchesAndDegenerateSteps) {
  tonemap::Adaptation a({0.1, 0.4, kInf});
  a.update(1e-3, 0.0);
  a.update(1e3, 0.016);
  double previous = a.luminance();
  for (double dt : {10.0, 0.0, -1.0, kNaN, 1e-9, 1e-6, 0.016, 10.0}) {
    const double v = a.update(1e3, dt);
    ASSERT_TRUE(std::isfinite(v));
    EXPECT_GE(v, previous);
    EXPECT_LE(v, 1e3 * (1 + 1e-12));
    previous = v;
  }
  EXPECT_NEAR(previous, 1e3, 1e-9);
}

TEST(Adaptation, InvalidParametersAreRejected) {
  EXPECT_THROW(tonemap::Adaptation({-1.0, 0.4, 0.1}), std::invalid_argument);
  EXPECT_THROW(tonemap::Adaptation({0.1, kNaN, 0.1}), std::invalid_argument);
  EXPECT_THROW(tonemap::Adaptation({0.1, 0.4, 0.0}), std::invalid_argument);
}

}  // namespace
