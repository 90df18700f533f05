// The GPU pipeline against the double-precision reference (llvmpipe here; any GL 3.3 /
// GLES 3.0 driver elsewhere).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "test_support.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"
#include "tonemap/metrics.hpp"
#include "tonemap/pipeline.hpp"

namespace {

using tonemap::gpu::GlApi;

// The final image is compared as linear floats, every channel (Eq. 7, 8), floor 1e-3.
tonemap::ErrorMetrics final_error(const tonemap::Image& image, const tonemap::ToneMapParams& params,
                                  tonemap::gpu::Pipeline& pipeline) {
  pipeline.set_parameters(params);
  const tonemap::ImageD gpu = pipeline.process_linear(image, 0.0, true);
  return tonemap::compare(tonemap::tone_map(image, params).image, gpu, {});
}

struct Backend {
  GlApi api;
  tonemap::gpu::HeadlessBackend headless;
  const char* name;
};

class GpuGlobal : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    context_ = tonemap::gpu::HeadlessContext::create(GetParam().api, GetParam().headless);
    pipeline_ = tonemap::gpu::Pipeline::create(context_->loader());
  }
  std::unique_ptr<tonemap::gpu::HeadlessContext> context_;
  std::unique_ptr<tonemap::gpu::Pipeline> pipeline_;
};

TEST_P(GpuGlobal, FinalImageWithinATenthOfGoodnightsErrorOnTheRealImages) {
  for (const char* name : {"city", "forest", "interior", "studio", "sunrise"}) {
    const tonemap::Image image =
        tonemap::read_image(test::data_path(std::string("hdr/") + name + ".exr"));
    for (const char* white : {"inf", "max", "4"}) {
      tonemap::ToneMapParams params;
      params.white = tonemap::White::parse(white);
      const tonemap::ErrorMetrics m = final_error(image, params, *pipeline_);
      EXPECT_LE(m.rms_percent, 0.1051) << name << " white " << white;
      EXPECT_LE(m.mean_percent, 0.0177) << name << " white " << white;
      EXPECT_EQ(m.skipped, 0u);
    }
    const double reference_log_average = tonemap::tone_map(image, {}).log_average;
    EXPECT_NEAR(pipeline_->last_statistics().log_average, reference_log_average,
                1e-5 * reference_log_average)
        << name;
  }
}

TEST_P(GpuGlobal, TenOrdersOfMagnitudeAndNonFiniteInputs) {
  tonemap::Image ramp(1000, 7, 3);  // 1e-5 .. 1e5, coloured, with NaN / Inf / negative pixels
  for (int x = 0; x < 1000; ++x) {
    for (int y = 0; y < 7; ++y) {
      const float v = static_cast<float>(std::pow(10.0, x / 100.0 - 5.0));
      ramp.at(x, y, 0) = v;
      ramp.at(x, y, 1) = 0.5f * v;
      ramp.at(x, y, 2) = 0.25f * v * (1 + y);
    }
  }
  ramp.at(3, 3, 0) = NAN;
  ramp.at(4, 3, 1) = INFINITY;
  ramp.at(5, 3, 2) = -INFINITY;
  ramp.at(6, 3, 0) = -7.0f;
  for (double saturation : {0.0, 0.6, 1.0}) {
    tonemap::ToneMapParams params;
    params.saturation = saturation;
    const tonemap::ErrorMetrics m = final_error(ramp, params, *pipeline_);
    EXPECT_LE(m.rms_percent, 0.1051) << saturation;
    EXPECT_LE(m.mean_percent, 0.0177) << saturation;
    EXPECT_EQ(m.skipped, 0u);
  }
}

// Where the context has compute shaders (every context here), the first reduction pass can run
// as one; it gives what the fragment path gives.
TEST_P(GpuGlobal, ComputeReductionEqualsTheFragmentPath) {
  for (const char* name : {"interior", "sunrise"}) {
    tonemap::Image image =
        tonemap::read_image(test::data_path(std::string("hdr/") + name + ".exr"));
    image.at(5, 5, 0) = NAN;  // the counts too
    image.at(6, 5, 1) = -1.0f;
    pipeline_->set_parameters({});
    using Path = tonemap::gpu::Pipeline::ComputePath;
    ASSERT_TRUE(pipeline_->set_log_average_path(Path::Compute));  // every context here has it
    const tonemap::ImageD by_compute = pipeline_->process_linear(image, 0.0, true);
    ASSERT_TRUE(pipeline_->compute_log_average());
    const tonemap::gpu::FrameStatistics c = pipeline_->last_statistics();
    pipeline_->set_log_average_path(Path::Fragment);
    const tonemap::ImageD by_fragments = pipeline_->process_linear(image, 0.0, true);
    ASSERT_FALSE(pipeline_->compute_log_average());
    const tonemap::gpu::FrameStatistics f = pipeline_->last_statistics();
    pipeline_->set_log_average_path(Path::Auto);  // timed: either may win, the result is the same
    const tonemap::ImageD by_auto = pipeline_->process_linear(image, 0.0, true);
    EXPECT_LE(tonemap::compare(by_fragments, by_auto, {}).rms_percent, 1e-3) << name;
    EXPECT_NEAR(c.log_average, f.log_average, 1e-6 * f.log_average) << name;
    EXPECT_EQ(c.min_luminance, f.min_luminance) << name;
    EXPECT_EQ(c.max_luminance, f.max_luminance) << name;
    EXPECT_EQ(c.sanitized.nan, 1u);
    EXPECT_EQ(c.sanitized.negative, f.sanitized.negative);
    EXPECT_LE(tonemap::compare(by_fragments, by_compute, {}).rms_percent, 1e-3) << name;
  }
}

// The GPU counts what sanitising replaced exactly as the reference does (integers, any size).
TEST_P(GpuGlobal, SanitisingCountsEqualTheReferences) {
  tonemap::Image image(333, 77, 3);
  for (size_t i = 0; i < image.data.size(); ++i) {
    const float values[] = {1.0f, NAN, INFINITY, -INFINITY, -2.0f, 0.5f, -0.0f, 3.0f};
    image.data[i] = i % 5 == 0 ? values[(i / 5) % 8] : 0.25f;
  }
  tonemap::SanitizeCounts expected;
  tonemap::luminance(image, &expected);
  ASSERT_GT(expected.nan, 0u);
  ASSERT_GT(expected.negative, 0u);
  pipeline_->process_linear(image, 0.0, true);
  const tonemap::SanitizeCounts got = pipeline_->last_statistics().sanitized;
  EXPECT_EQ(got.nan, expected.nan);
  EXPECT_EQ(got.positive_infinity, expected.positive_infinity);
  EXPECT_EQ(got.negative_infinity, expected.negative_infinity);
  EXPECT_EQ(got.negative, expected.negative);
}

TEST_P(GpuGlobal, EightBitOutputMatchesTheReferenceEncoding) {
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/studio.exr"));
  tonemap::ToneMapParams params;
  pipeline_->set_parameters(params);
  const tonemap::Image8 gpu = pipeline_->process_srgb8(image, 0.0, true);
  const tonemap::Image8 cpu = tonemap::encode_srgb8(tonemap::tone_map(image, params).image);
  size_t off = 0;
  for (size_t i = 0; i < gpu.data.size(); ++i) {
    ASSERT_LE(std::abs(gpu.data[i] - cpu.data[i]), 1) << i;
    off += gpu.data[i] != cpu.data[i];
  }
  EXPECT_LT(off, gpu.data.size() / 1000);  // rounding ties only
  const tonemap::Image8 dithered = pipeline_->process_srgb8(image, 0.0, true, true, 5);
  EXPECT_EQ(dithered.data, pipeline_->process_srgb8(image, 0.0, true, true, 5).data);
  EXPECT_NE(dithered.data, gpu.data);
}

// 10,000 frames of a random walk over 12 orders of magnitude, with stiff and degenerate time
// steps (zero, negative, NaN, 1e-6 s, 10 s hitches): the GPU state equals the reference's.
TEST_P(GpuGlobal, AdaptationStateFollowsTheReferenceOver10000Frames) {
  std::mt19937 rng(3);
  std::normal_distribution<double> walk(0.0, 0.4);
  std::uniform_real_distribution<double> dt_range(0.0, 0.2);
  tonemap::AdaptationParams adaptation{0.1, 0.4, std::numeric_limits<double>::infinity()};
  tonemap::Adaptation reference(adaptation);
  pipeline_->set_parameters({}, adaptation);
  double worst = 0.0, log_level = 0.0;
  const double degenerate[] = {0.0, -1.0, std::nan(""), 1e-6, 10.0};
  for (int frame = 0; frame < 10000; ++frame) {
    log_level = std::clamp(log_level + walk(rng), -6.0, 6.0);
    const float level = static_cast<float>(std::pow(10.0, log_level));
    const double dt = frame % 37 == 0 ? degenerate[(frame / 37) % 5] : dt_range(rng);
    const tonemap::Image image(4, 2, 3, level);
    pipeline_->process_linear(image, dt, frame == 0);
    const double expected = reference.update(static_cast<double>(level) + 1e-5, dt);
    const double got = pipeline_->last_statistics().key_luminance;
    ASSERT_TRUE(std::isfinite(got)) << frame;
    worst = std::max(worst, std::abs(got / expected - 1.0));
  }
  EXPECT_LE(worst, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(
    Contexts, GpuGlobal,
    ::testing::Values(Backend{GlApi::OpenGL, tonemap::gpu::HeadlessBackend::Egl, "EglGL"},
                      Backend{GlApi::OpenGLES, tonemap::gpu::HeadlessBackend::Egl, "EglGLES"},
                      Backend{GlApi::OpenGL, tonemap::gpu::HeadlessBackend::OSMesa, "OSMesaGL"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(HeadlessContext, OSMesaHasNoEsContextsAndSaysSo) {
  try {
    tonemap::gpu::HeadlessContext::create(GlApi::OpenGLES, tonemap::gpu::HeadlessBackend::OSMesa);
    FAIL();
  } catch (const tonemap::gpu::GpuError& e) {
    EXPECT_STREQ(e.what(), "OSMesa has no OpenGL ES contexts; use EGL");
  }
}

}  // namespace
