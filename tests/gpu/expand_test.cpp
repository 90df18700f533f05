// The expand pass (shaders/expand.frag) against reference/expand.cpp on the GPU's own input (the
// uploaded frame): the display pass's Lw of the expanded frame equals the luminance of the
// reference's expansion, within float's rounding (fp32) or half's (fp16); it costs one pass,
// and none once unset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "gpu_test_support.hpp"
#include "tonemap/expand.hpp"
#include "tonemap/reference.hpp"

namespace {

using tonemap::gpu::Precision;

class GpuExpand : public gpu_test::PipelineTest {
 protected:
  tonemap::Plane expanded_luminance(const tonemap::Image& image, const tonemap::Expansion& e,
                                    bool srgb, Precision precision) {
    pipeline_->set_parameters({}, {}, precision);
    pipeline_->set_input_encoding(srgb);
    pipeline_->set_expansion(e);
    pipeline_->process_linear(image, 0.0, true);
    return pipeline_->read_stage(tonemap::gpu::Stage::WorldLuminance);
  }
};

// Display values over [0, 1] along x in every channel mix, plus what an 8-bit frame never
// holds: values past 1, negative, NaN and +Inf.
tonemap::Image display_frame() {
  tonemap::Image image(256, 8, 3, 0.0f);
  const float mix[8][3] = {{1, 1, 1},    {1, 0, 0},    {0, 1, 0},       {0, 0, 1},
                           {1, 0.5f, 0}, {0.2f, 1, 1}, {0.9f, 0.1f, 0}, {1, 1, 0.3f}};
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 256; ++x)
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = mix[y][c] * x / 255.0f;
  const float kNan = std::numeric_limits<float>::quiet_NaN();
  const float kInf = std::numeric_limits<float>::infinity();
  const float odd[4][3] = {{1.5f, 0.5f, 0.2f}, {-1, 0.5f, 0.5f}, {kNan, 0.3f, 1}, {kInf, 0, 0}};
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c) image.at(10 + i, 3, c) = odd[i][c];
  return image;
}

// fp32: the sRGB decode's pow (a few ulp of log2 times 2.4 |log2 v|, v >= 2^-12 in this
// frame: below 1e-5), the ratio's sqrt and division and the luminance (a few ulp): 2e-5.
// fp16: the expanded channels stored to half, which llvmpipe rounds towards zero (2^-10
// relative; its subnormals, 2^-24 apart below 2^-14, as much absolute).
TEST_P(GpuExpand, LuminanceOfTheExpandedFrameEqualsTheReference) {
  const tonemap::Image image = display_frame();
  for (const tonemap::Expansion e : {tonemap::Expansion{8, 8}, tonemap::Expansion{1e4, 5e4},
                                     tonemap::Expansion{1, 1}, tonemap::Expansion{32, 0.5}}) {
    for (bool srgb : {true, false}) {
      const tonemap::Plane reference = tonemap::luminance(tonemap::expand(image, e, srgb));
      const std::string what = "white " + std::to_string(e.white) + " peak " +
                               std::to_string(e.peak) + (srgb ? " srgb" : " linear");
      const auto fp32 = gpu_test::max_error_over_bound(
          reference, expanded_luminance(image, e, srgb, Precision::Fp32), 2e-5, 0);
      EXPECT_LE(fp32.relative, 1.0) << what << " fp32, pixel " << fp32.pixel;
      const auto fp16 = gpu_test::max_error_over_bound(
          reference, expanded_luminance(image, e, srgb, Precision::Fp16), 0x1p-10 + 2e-5,
          2 * gpu_test::kHalfSubnormalRounding);
      EXPECT_LE(fp16.relative, 1.0)
          << what << " fp16, pixel " << fp16.pixel << ": " << fp16.relative;
    }
  }
}

TEST_P(GpuExpand, WhiteBecomesThePeakAndBlackAndNanStayBlack) {
  tonemap::Image image(4, 1, 3, 0.0f);
  for (int c = 0; c < 3; ++c) image.at(0, 0, c) = 1.0f;
  image.at(2, 0, 0) = std::numeric_limits<float>::quiet_NaN();
  const tonemap::Expansion e{.white = 1e4, .peak = 3e4};
  const tonemap::Plane lw = expanded_luminance(image, e, true, Precision::Fp32);
  EXPECT_NEAR(lw.data[0], 3e4, 3e4 * 1e-5);
  EXPECT_EQ(lw.data[1], 0.0);
  EXPECT_EQ(lw.data[2], 0.0);
}

// The passes that read the frame expand it as they read: no pass of its own, and the picture
// as before once it is unset.
TEST_P(GpuExpand, NoPassOfItsOwnAndNoneAfter) {
  const tonemap::Image image = display_frame();
  pipeline_->set_parameters({});
  pipeline_->set_input_encoding(true);
  pipeline_->process_linear(image, 0.0, true);
  const tonemap::ImageD plain = pipeline_->process_linear(image, 0.0, true);
  const int passes = pipeline_->last_statistics().passes;
  pipeline_->set_expansion(tonemap::Expansion{});
  EXPECT_NE(pipeline_->process_linear(image, 0.0, true).data, plain.data);
  EXPECT_EQ(pipeline_->last_statistics().passes, passes);
  pipeline_->set_expansion(std::nullopt);
  EXPECT_EQ(pipeline_->process_linear(image, 0.0, true).data, plain.data);
  EXPECT_EQ(pipeline_->last_statistics().passes, passes);
}

// max_lift (Eq. 2's a / L̄w capped) in the display pass: a dark frame's Ld is the global
// operator of Lw times the cap, not of Lw times a / L̄w (18 times larger here), as in the
// reference; float's rounding of the scale and the curve (1e-6).
TEST_P(GpuExpand, MaxLiftCapsTheScaleOfADarkFrame) {
  tonemap::Image image(64, 4, 3, 0.0f);
  for (int x = 0; x < 64; ++x)
    for (int y = 0; y < 4; ++y)
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = 0.01f * (1 + x % 4);
  for (double lift : {1.0, 4.0, std::numeric_limits<double>::infinity()}) {
    tonemap::ToneMapParams params;
    params.max_lift = lift;
    pipeline_->set_parameters(params, {}, Precision::Fp32);
    pipeline_->process_linear(image, 0.0, true);
    const tonemap::Plane ld = pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance);
    const tonemap::Plane lw = tonemap::luminance(image);
    const double log_average = tonemap::log_average(lw, params.delta);
    const double scale = std::min(params.key / log_average, lift);
    ASSERT_GT(params.key / log_average, 4.0) << "the frame is dark";
    tonemap::Plane expected = lw;
    for (double& v : expected.data)
      v = tonemap::global_display(scale * v, std::numeric_limits<double>::infinity());
    const auto worst = gpu_test::max_relative_error(expected, ld);
    EXPECT_LT(worst.relative, 1e-5) << "max_lift " << lift << ", pixel " << worst.pixel;
  }
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuExpand, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
