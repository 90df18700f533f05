// The fast path's 8-bit encoding (cpu/encode.cpp): the reference's code for every float
// without dither (around every code boundary, and at random), within one code with dither.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "cpu_test_support.hpp"
#include "tonemap/encode.hpp"

namespace {

// Every code boundary of the reference, found by bisection over the float bit patterns, with
// its 8 neighbouring floats each side; random floats over [-1, 2]; the special values.
std::vector<float> hard_samples() {
  std::vector<float> v = {0.0f,
                          -0.0f,
                          1.0f,
                          2.0f,
                          -1.0f,
                          0x1p-13f,
                          0x1p-14f,
                          0.0031308f,
                          std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity(),
                          std::numeric_limits<float>::denorm_min()};
  auto code = [](float x) { return std::lround(255.0 * tonemap::srgb_encode(x)); };
  for (int k = 1; k <= 255; ++k) {
    float lo = 0.0f, hi = 1.0f;
    while (std::nextafter(lo, 2.0f) < hi) {
      const float mid = std::bit_cast<float>(
          (std::bit_cast<std::uint32_t>(lo) + std::bit_cast<std::uint32_t>(hi)) / 2);
      (code(mid) >= k ? hi : lo) = mid;
    }
    float x = hi;
    for (int i = 0; i < 8; ++i) x = std::nextafter(x, 0.0f);
    for (int i = 0; i < 17; ++i, x = std::nextafter(x, 2.0f)) v.push_back(x);
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 2.0f);
  std::uniform_real_distribution<double> log_u(-40.0, 0.0);
  for (int i = 0; i < 100000; ++i)
    v.push_back(i % 2 ? u(rng) : static_cast<float>(std::exp2(log_u(rng))));
  return v;
}

tonemap::Image image_of(const std::vector<float>& samples, int channels) {
  const int width = 257;
  const int height = static_cast<int>((samples.size() + width * channels - 1) / (width * channels));
  tonemap::Image image(width, height, channels, 0.5f);
  std::copy(samples.begin(), samples.end(), image.data.begin());
  return image;
}

TEST(CpuEncode, WithoutDitherEveryCodeIsTheReferences) {
  const std::vector<float> samples = hard_samples();
  for (int channels : {3, 4}) {
    const tonemap::Image image = image_of(samples, channels);
    const tonemap::Image8 want = tonemap::encode_srgb8(tonemap::convert_raster<double>(image));
    const tonemap::Image8 got = tonemap::cpu::encode_srgb8(image, false, 0, {});
    ASSERT_EQ(got.data.size(), want.data.size());
    for (size_t i = 0; i < want.data.size(); ++i)
      ASSERT_EQ(got.data[i], want.data[i]) << "sample " << i << " = " << image.data[i];
  }
}

// With dither the noise moves the rounding point: the libm path encodes as the reference does
// (its sRGB curve in double), the polynomial one is within 2^-20 of it (simd_math_test.cpp),
// which can move a code by one where value + noise lies that near a half.
TEST(CpuEncode, WithDitherTheLibmPathIsTheReferencesAndThePolynomialWithinOneCode) {
  const tonemap::Image image = image_of(hard_samples(), 3);
  const tonemap::Image8 want =
      tonemap::encode_srgb8(tonemap::convert_raster<double>(image), true, 7);
  tonemap::cpu::Options libm;
  libm.math = tonemap::cpu::Math::Libm;
  EXPECT_EQ(tonemap::cpu::encode_srgb8(image, true, 7, libm).data, want.data);
  const tonemap::Image8 got = tonemap::cpu::encode_srgb8(image, true, 7, {});
  size_t differ = 0;
  for (size_t i = 0; i < want.data.size(); ++i) {
    ASSERT_LE(std::abs(got.data[i] - want.data[i]), 1) << i;
    differ += got.data[i] != want.data[i];
  }
  // 255 x 2^-20 of a code either side of a half: 5e-4 of the samples at most.
  EXPECT_LE(differ, want.data.size() / 2000);
}

}  // namespace
