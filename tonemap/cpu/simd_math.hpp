// log2, exp2 and pow in float as polynomials the compiler vectorises (no branches, no calls,
// no tables), for the loops of the fast path. Accuracy (tests/cpu/simd_math_test.cpp checks
// it against double-precision libm): log2's mantissa part within 2^-22 absolute, exp2 and pow
// within 2^-21 relative over the ranges the stages use.
#pragma once

#include <bit>
#include <cstdint>

namespace tonemap::cpu {

// log2(x) = exponent + log2(mantissa) for x > 0, denormals included. The two parts are kept
// apart so that a caller summing many logs in double loses nothing to the float addition.
struct Log2Parts {
  float exponent;  // an integer
  float mantissa;  // log2 of the mantissa, in [-1/2, 1/2]
};

inline Log2Parts log2_parts(float x) {
  // Denormals have no implicit bit: scaled into the normal range first.
  const bool tiny = x < 0x1p-126f;
  const float normal = tiny ? x * 0x1p24f : x;
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(normal);
  int exponent = static_cast<int>(bits >> 23) - 127;
  float m = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u);  // [1, 2)
  // Centred on 1, m in [sqrt(1/2), sqrt(2)): |s| <= 0.1716 below, so five terms suffice.
  const bool upper = m > 1.41421356f;
  m = upper ? m * 0.5f : m;
  exponent += (upper ? 1 : 0) - (tiny ? 24 : 0);
  // ln m = 2 atanh(s) = 2 s (1 + s^2/3 + s^4/5 + s^6/7 + s^8/9 + ...), s = (m - 1) / (m + 1);
  // the first term left out, 2 s^11 / 11, is below 2e-10.
  const float s = (m - 1.0f) / (m + 1.0f);
  const float s2 = s * s;
  const float series = 1.0f + s2 * (1.0f / 3 + s2 * (1.0f / 5 + s2 * (1.0f / 7 + s2 * (1.0f / 9))));
  constexpr float kTwoOverLn2 = 2.88539008f;  // 2 / ln 2
  return {static_cast<float>(exponent), kTwoOverLn2 * s * series};
}

inline float log2_poly(float x) {
  const Log2Parts p = log2_parts(x);
  return p.exponent + p.mantissa;
}

// 2^y, flushed to 0 below 2^-126 (no denormal results) and saturated at 2^127.
inline float exp2_poly(float y) {
  const float clamped = y < -127.0f ? -127.0f : y > 127.0f ? 127.0f : y;
  // Round to nearest by the 1.5 * 2^23 trick (the default rounding mode; no call).
  constexpr float kRound = 12582912.0f;
  const float n = (clamped + kRound) - kRound;
  const float t = (clamped - n) * 0.693147181f;  // f ln 2, |f| <= 1/2
  // e^t, Taylor to t^7: the first term left out, t^8 / 8!, is below 5.2e-9 for |t| <= 0.347.
  const float e =
      1.0f +
      t * (1.0f + t * (0.5f + t * (1.0f / 6 +
                                   t * (1.0f / 24 +
                                        t * (1.0f / 120 + t * (1.0f / 720 + t * (1.0f / 5040)))))));
  const int exponent = static_cast<int>(n) + 127;  // 0..254
  const float scale = std::bit_cast<float>(static_cast<std::uint32_t>(exponent) << 23);
  return clamped < -126.0f ? 0.0f : e * scale;
}

// x^a for x >= 0 and a >= 0, with pow's values at 0: 0^a = 0 for a > 0, 0^0 = 1.
inline float pow_poly(float x, float a) {
  const float p = exp2_poly(a * log2_poly(x));
  return x > 0.0f ? p : (a == 0.0f ? 1.0f : 0.0f);
}

}  // namespace tonemap::cpu
