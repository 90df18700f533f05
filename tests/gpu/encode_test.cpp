// The encode stage on the GPU (shaders/encode.glsl in the display pass) against
// reference/encode.cpp: the 8-bit sRGB codes of the GPU's own linear output equal the
// reference's, except where the reference's value lies within the float sRGB curve's
// rounding of a rounding tie; dither is the reference's noise.
#include <gtest/gtest.h>

#include <cmath>

#include "gpu_test_support.hpp"
#include "tonemap/encode.hpp"

namespace {

using gpu_test::kFloatRounding;

// How far the GPU's 255 * sRGB(v) (plus noise) may be from the reference's: pow(v, 1/2.4)
// as exp2(log2(v) / 2.4) with log2's error (2^-21 absolute on [0.5, 1], 3 ULP below), exp2's
// few ULP, the affine 1.055 x - 0.055, the scale to 255 and the two noise additions.
double code_error(double v) {
  if (v <= 0.0031308) return 255 * 12.92 * v * 2 * kFloatRounding + 255 * 2 * kFloatRounding;
  const double log2_v = std::log2(v);
  const double log_error =
      v >= 0.5 ? gpu_test::kLogAbsolute : 6 * kFloatRounding * std::abs(log2_v);
  const double y = log2_v / 2.4;
  const double pow_relative = std::log(2.0) * (log_error / 2.4 + 2 * kFloatRounding * std::abs(y)) +
                              (6 + 4 * std::abs(y)) * kFloatRounding;
  return 255 * (1.055 * std::pow(v, 1 / 2.4) * pow_relative + 4 * kFloatRounding) +
         2 * 255 * kFloatRounding;
}

class GpuEncode : public gpu_test::PipelineTest {
 protected:
  void expect_codes(const tonemap::Image& image, bool dither, unsigned seed,
                    const std::string& what) {
    pipeline_->set_parameters({});
    const tonemap::ImageD linear = pipeline_->process_linear(image, 0.0, true);
    const tonemap::Image8 gpu = pipeline_->process_srgb8(image, 0.0, true, dither, seed);
    const tonemap::Image8 reference = tonemap::encode_srgb8(linear, dither, seed);
    size_t ties = 0, wrong = 0;
    for (size_t i = 0; i < linear.pixels(); ++i) {
      const int x = static_cast<int>(i % linear.width), y = static_cast<int>(i / linear.width);
      for (int c = 0; c < 3; ++c) {
        const int got = gpu.pixel(i)[c], want = reference.pixel(i)[c];
        if (got == want) continue;
        // The reference's value before rounding, and its distance from the tie between the
        // two codes.
        const double v = std::clamp(linear.pixel(i)[c], 0.0, 1.0);
        const double e =
            255 * tonemap::srgb_encode(v) + (dither ? tonemap::dither_noise(x, y, c, seed) : 0);
        const double to_tie = std::abs(e - std::floor(e) - 0.5);
        if (std::abs(got - want) == 1 && to_tie <= code_error(v)) {
          ++ties;
        } else if (++wrong <= 3) {
          ADD_FAILURE() << what << ": pixel " << i << " channel " << c << ": " << got << " for "
                        << want << " (v = " << v << ", " << to_tie << " from a tie, bound "
                        << code_error(v) << ")";
        }
      }
    }
    EXPECT_EQ(wrong, 0u) << what;
    // A value within e of a tie is a chance of 2 e per sample: a handful in a million.
    EXPECT_LE(ties, 1 + linear.pixels() * 3 / 10000) << what;
  }
};

TEST_P(GpuEncode, CodesAreTheReferencesOnTheRealImages) {
  for (const char* name : gpu_test::kRealImages) {
    expect_codes(gpu_test::real_image(name), false, 0, name);
    expect_codes(gpu_test::real_image(name), true, 5, std::string(name) + " dithered");
  }
}

// Every code: a ramp through [0, 1] and past it (clamped), at 4096 steps a code.
TEST_P(GpuEncode, EveryCodeOfARamp) {
  tonemap::Image image(4096, 64, 3);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 4096; ++x) {
      const float v = static_cast<float>((y * 4096 + x) / (4096.0 * 60));  // 0 .. 1.07
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = v;
    }
  }
  expect_codes(image, false, 0, "ramp");
}

// The same seed gives the same noise, another seed other noise.
TEST_P(GpuEncode, DitherIsReproducible) {
  const tonemap::Image image = gpu_test::real_image("studio");
  pipeline_->set_parameters({});
  const tonemap::Image8 a = pipeline_->process_srgb8(image, 0.0, true, true, 5);
  EXPECT_EQ(a.data, pipeline_->process_srgb8(image, 0.0, true, true, 5).data);
  EXPECT_NE(a.data, pipeline_->process_srgb8(image, 0.0, true, true, 6).data);
  EXPECT_NE(a.data, pipeline_->process_srgb8(image, 0.0, true, false).data);
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuEncode, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
