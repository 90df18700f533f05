// The fast path's polynomial log2, exp2 and pow (cpu/simd_math.hpp) against libm in double,
// within the rounding their float arithmetic allows (derived beside each bound).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cpu/simd_math.hpp"
#include "cpu_test_support.hpp"

namespace {

using cpu_test::kU;
using tonemap::cpu::exp2_poly;
using tonemap::cpu::log2_parts;
using tonemap::cpu::pow_poly;

// log2 of the mantissa m in [sqrt(1/2), sqrt(2)): s = (m - 1) / (m + 1) takes two roundings
// (m - 1 is exact), the series one, and 2 s series / ln 2 three more (the constant's own
// included): 6 roundings of a value below 1/2 in magnitude, 3 u absolute; the series' first
// term left out is 2e-10. Bound: 2^-22 (4 u).
constexpr double kLog2Bound = 0x1p-22;
// 2^f e^(f ln 2) for |f| <= 1/2: t = f ln 2 two roundings, Horner's seven steps (a product and
// an addition each, fused or not) at most 14 on a result in [0.7, 1.42], the scaling exact:
// 2^-20 relative (16 u) covers them and the 5e-9 of the truncated series.
constexpr double kExp2Bound = 0x1p-20;

std::vector<float> samples_over(float lo, float hi, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(std::log2(lo), std::log2(hi));
  std::vector<float> v;
  for (int i = 0; i < n; ++i) v.push_back(static_cast<float>(std::exp2(u(rng))));
  for (float x = lo; x < hi && v.size() < static_cast<size_t>(2 * n); x *= 1.37f) v.push_back(x);
  return v;
}

TEST(SimdMath, Log2IsExponentPlusAnAccurateMantissaLog) {
  const float denormal = std::numeric_limits<float>::denorm_min();
  std::vector<float> xs = samples_over(denormal, std::numeric_limits<float>::max(), 200000, 1);
  for (float x :
       {denormal, 1.0f, 2.0f, 0.5f, 1.41421354f, 1.41421366f, 0x1p-126f, 0x1.fffffep-127f})
    xs.push_back(x);
  for (float x : xs) {
    const tonemap::cpu::Log2Parts p = log2_parts(x);
    ASSERT_EQ(p.exponent, std::round(p.exponent)) << x;
    ASSERT_LE(std::abs(p.mantissa), 0.5 + kLog2Bound) << x;
    const double got = static_cast<double>(p.exponent) + p.mantissa;
    ASSERT_NEAR(got, std::log2(static_cast<double>(x)), kLog2Bound) << x;
  }
}

TEST(SimdMath, Exp2IsRelativelyAccurateAndFlushesBelowTheNormalRange) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> y(-126.0f, 127.0f);
  for (int i = 0; i < 200000; ++i) {
    const float v = i < 1000 ? -126.0f + 0.253f * i : y(rng);
    const double want = std::exp2(static_cast<double>(v));
    ASSERT_NEAR(exp2_poly(v), want, kExp2Bound * want) << v;
  }
  EXPECT_EQ(exp2_poly(-126.5f), 0.0f);
  EXPECT_EQ(exp2_poly(-1000.0f), 0.0f);
  EXPECT_EQ(exp2_poly(0.0f), 1.0f);
  EXPECT_TRUE(std::isfinite(exp2_poly(1000.0f)));
}

// pow = exp2(a log2 x): y = a log2 x is off by a (2^-22 + 2 u |log2 x|) (log2's bound, the
// rounding of exponent + mantissa and of the product), which exp2 turns into ln 2 times that
// relative, plus its own bound.
double pow_bound(float x, float a) {
  return std::log(2.0) * a * (kLog2Bound + 2 * kU * std::abs(std::log2(static_cast<double>(x)))) +
         kExp2Bound;
}

TEST(SimdMath, PowOverTheColourRatiosAndExponentsTheStagesUse) {
  // Colour ratios C / Lw lie in [0, 1 / 0.0722]; saturation in [0, 4]; sRGB's 1 / 2.4.
  const std::vector<float> xs = samples_over(0x1p-40f, 13.86f, 50000, 3);
  for (float a : {0.0f, 0.2f, 1.0f / 2.4f, 0.6f, 1.0f, 2.5f, 4.0f}) {
    for (float x : xs) {
      const double want = std::pow(static_cast<double>(x), static_cast<double>(a));
      if (want < 0x1p-126) continue;  // flushed, below every display value
      ASSERT_NEAR(pow_poly(x, a), want, pow_bound(x, a) * want) << x << "^" << a;
    }
  }
  EXPECT_EQ(pow_poly(0.0f, 0.6f), 0.0f);
  EXPECT_EQ(pow_poly(0.0f, 0.0f), 1.0f);  // pow's 0^0
  EXPECT_EQ(pow_poly(5.0f, 0.0f), 1.0f);
  EXPECT_EQ(pow_poly(1.0f, 0.6f), 1.0f);
}

}  // namespace
