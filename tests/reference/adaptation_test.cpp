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
    // log L(t) = log L* + (log L0 - log L*) e^(-t / tau), brighter target: tau_up.
    const double expected = std::exp(std::log(100.0) * (1.0 - std::exp(-k * dt / p.tau_up)));
    EXPECT_NEAR(a.update(100.0, dt), expected, 1e-12 * expected) << "step " << k;
  }
  tonemap::Adaptation down(p);
  down.update(100.0, dt);
  const double expected = std::exp(std::log(100.0) * std::exp(-0.3 / p.tau_down));
  double got = 0;
  for (int k = 0; k < 30; ++k) got = down.update(1.0, dt);
  EXPECT_NEAR(got, expected, 1e-12 * expected);  // darker target: tau_down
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
  EXPECT_DOUBLE_EQ(capped.update(10.0, 10.0), exact.update(10.0, 0.1));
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
  EXPECT_DOUBLE_EQ(a.update(1e6, 1e-9), 1e6);
  tonemap::Adaptation b;
  b.update(1.0, 0.1);
  b.reset();
  EXPECT_NEAR(b.update(1e4, 0.01), 1e4, 1e-10);
}

TEST(Adaptation, InvalidParametersAreRejected) {
  EXPECT_THROW(tonemap::Adaptation({-1.0, 0.4, 0.1}), std::invalid_argument);
  EXPECT_THROW(tonemap::Adaptation({0.1, kNaN, 0.1}), std::invalid_argument);
  EXPECT_THROW(tonemap::Adaptation({0.1, 0.4, 0.0}), std::invalid_argument);
}

}  // namespace
