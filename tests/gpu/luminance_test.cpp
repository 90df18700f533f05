// The luminance stage on the GPU (shaders/luminance.glsl) against reference/luminance.cpp:
// every sample sanitised as the reference sanitises it, the replacements counted exactly, Lw
// within float rounding, and sRGB-encoded input decoded along the curve.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

#include "gpu_test_support.hpp"
#include "tonemap/reference.hpp"

namespace {

using gpu_test::kFloatRounding;

// Lw = 0.2126 R + 0.7152 G + 0.0722 B in float: three products and two sums of positive
// terms (at most 5 roundings), and weights that float holds to within one rounding each.
constexpr double kLuminanceBound = 6 * kFloatRounding;

class GpuLuminance : public gpu_test::PipelineTest {
 protected:
  tonemap::Plane world_luminance(const tonemap::Image& image) {
    pipeline_->set_parameters({});
    pipeline_->process_linear(image, 0.0, true);
    return pipeline_->read_stage(tonemap::gpu::Stage::WorldLuminance);
  }
};

TEST_P(GpuLuminance, WithinFloatRoundingOfTheReferenceOnTheRealImages) {
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    const auto worst =
        gpu_test::max_relative_error(tonemap::luminance(image), world_luminance(image));
    EXPECT_LE(worst.relative, kLuminanceBound) << name << " pixel " << worst.pixel;
  }
}

// NaN, -Inf and negatives become 0, +Inf the largest float, as in the reference.
TEST_P(GpuLuminance, NonFiniteAndNegativeSamplesAreSanitisedAsInTheReference) {
  tonemap::Image image(64, 4, 3, 0.25f);
  const float bad[] = {NAN, INFINITY, -INFINITY, -2.0f, -0.0f, FLT_MAX, 1e-30f, 0.0f};
  for (int x = 0; x < 64; ++x) {
    image.at(x, 1, x % 3) = bad[x % 8];
    image.at(x, 2, 0) = bad[x % 8];
    image.at(x, 2, 1) = bad[(x / 8) % 8];
  }
  const tonemap::Plane reference = tonemap::luminance(image);
  const tonemap::Plane gpu = world_luminance(image);
  for (size_t i = 0; i < reference.pixels(); ++i) {
    if (reference.data[i] == 0) {
      EXPECT_EQ(gpu.data[i], 0.0) << i;
    } else if (reference.data[i] < FLT_MAX) {
      EXPECT_NEAR(gpu.data[i], reference.data[i], kLuminanceBound * reference.data[i]) << i;
    } else {
      // Two channels at the largest float sum past it in float: +Inf, which the display
      // pass handles (color_recovery.glsl scales such pixels down first).
      EXPECT_GE(gpu.data[i], 0.9 * reference.data[i]) << i;
    }
  }
}

// Integers on the GPU: exact for any frame size, every kind.
TEST_P(GpuLuminance, SanitisingCountsEqualTheReferences) {
  tonemap::Image image(333, 77, 3);
  for (size_t i = 0; i < image.data.size(); ++i) {
    const float values[] = {1.0f, NAN, INFINITY, -INFINITY, -2.0f, 0.5f, -0.0f, 3.0f};
    image.data[i] = i % 5 == 0 ? values[(i / 5) % 8] : 0.25f;
  }
  tonemap::SanitizeCounts expected;
  tonemap::luminance(image, &expected);
  ASSERT_GT(expected.nan, 0u);
  ASSERT_GT(expected.negative, 0u);
  for (auto path : {tonemap::gpu::Pipeline::ComputePath::Fragment,
                    tonemap::gpu::Pipeline::ComputePath::Compute}) {
    if (!pipeline_->set_log_average_path(path)) continue;
    pipeline_->process_linear(image, 0.0, true);
    const tonemap::SanitizeCounts got = pipeline_->last_statistics().sanitized;
    EXPECT_EQ(got.nan, expected.nan);
    EXPECT_EQ(got.positive_infinity, expected.positive_infinity);
    EXPECT_EQ(got.negative_infinity, expected.negative_infinity);
    EXPECT_EQ(got.negative, expected.negative);
  }
}

// The sRGB curve, extended past 1 as the GPU extends it (IEC 61966-2-1's formula).
double srgb_decode_extended(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Display values from a program that wrote sRGB-encoded values (the shim's HDRSHIM_INPUT=srgb)
// are decoded before the luminance.
TEST_P(GpuLuminance, SrgbEncodedInputIsDecodedAlongTheCurve) {
  tonemap::Image image(256, 3, 3);
  tonemap::Plane reference(256, 3, 1);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 256; ++x) {
      const float v = static_cast<float>(x * 1.5 / 255.0);  // 0 .. 1.5: past 1 too
      const float rgb[3] = {v, 0.5f * v * y, 1.0f - v / 2};
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = rgb[c];
      reference.at(x, y) = tonemap::rec709_luminance(
          srgb_decode_extended(rgb[0]), srgb_decode_extended(rgb[1]), srgb_decode_extended(rgb[2]));
    }
  }
  pipeline_->set_input_encoding(true);
  // pow((c + 0.055) / 1.055, 2.4) as exp2(2.4 log2 x): log2's absolute 2^-21 times 2.4
  // times ln 2 in relative terms, a few roundings of x and of exp2, then the luminance.
  const double bound = 2.4 * std::log(2.0) * gpu_test::kLogAbsolute + 16 * kFloatRounding;
  const auto worst = gpu_test::max_relative_error(reference, world_luminance(image));
  EXPECT_LE(worst.relative, bound) << "pixel " << worst.pixel;
  pipeline_->set_input_encoding(false);
  const auto linear = gpu_test::max_relative_error(reference, world_luminance(image), 1e-3);
  EXPECT_GT(linear.relative, 0.1) << "the encoding must matter";
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuLuminance, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
