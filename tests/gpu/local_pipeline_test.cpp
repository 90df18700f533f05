// The GPU local operator against the reference, stage by stage (Goodnight et al.'s Table 2),
// on the five real images and a synthetic image spanning ten orders of magnitude.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "test_support.hpp"
#include "tonemap/accuracy.hpp"
#include "tonemap/io.hpp"

namespace {

using tonemap::gpu::Precision;

// Goodnight et al. 2003, Table 2: RMS % and mean % of their GPU against their CPU.
struct Bound {
  double rms, mean;
};
const std::map<std::string, Bound> kPaper = {
    {"scaled luminance", {0.022, 0.022}},
    {"convolution s=1 (zone 0)", {0.026, 0.026}},
    {"convolution s=26.8 (zone 7)", {0.032, 0.032}},
    {"local area luminance V_m", {4.552, 0.764}},
    {"final image", {1.051, 0.177}},
};

// fp16 storage rounds each stored value to 11 significant bits: relative error at most 2^-11,
// uniform, so at most 2^-11 / sqrt(3) RMS per store; a blur stores three times (L, the
// horizontal pass, V).
constexpr double kHalfStoreRms = 100.0 * 0.00048828125 / 1.7320508075688772;

tonemap::Image ten_orders_ramp() {
  tonemap::Image image(512, 64, 3);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 512; ++x) {
      const float v = static_cast<float>(std::pow(10.0, 10.0 * x / 511.0 - 5.0) *
                                         (1.0 + 0.5 * std::sin(y * 0.4)));
      image.at(x, y, 0) = v;
      image.at(x, y, 1) = 0.6f * v;
      image.at(x, y, 2) = 0.3f * v;
    }
  }
  return image;
}

class GpuLocal : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = tonemap::gpu::HeadlessContext::create();
    pipeline_ = tonemap::gpu::Pipeline::create(context_->loader());
  }

  void check(const tonemap::Image& image, const std::string& name) {
    tonemap::ToneMapParams params;
    params.zones = 8;
    for (const auto& e : tonemap::gpu::stage_errors(*pipeline_, image, params, Precision::Fp32)) {
      const Bound b = kPaper.at(e.stage);
      EXPECT_LE(e.error.rms_percent, b.rms / 10) << name << " fp32 " << e.stage;
      EXPECT_LE(e.error.mean_percent, b.mean / 10) << name << " fp32 " << e.stage;
      EXPECT_EQ(e.error.skipped, 0u);
    }
    for (const auto& e : tonemap::gpu::stage_errors(*pipeline_, image, params, Precision::Fp16)) {
      if (e.stage == "scaled luminance") {
        EXPECT_LE(e.error.rms_percent, kHalfStoreRms) << name << " fp16 " << e.stage;
      } else if (e.stage.rfind("convolution", 0) == 0) {
        EXPECT_LE(e.error.rms_percent, std::sqrt(3.0) * kHalfStoreRms)
            << name << " fp16 " << e.stage;
      } else if (e.stage == "local area luminance V_m") {
        EXPECT_LE(e.error.rms_percent, kPaper.at(e.stage).rms) << name << " fp16 " << e.stage;
      } else {
        EXPECT_LE(e.error.rms_percent, kPaper.at(e.stage).rms) << name << " fp16 " << e.stage;
        EXPECT_LE(e.error.mean_percent, kPaper.at(e.stage).mean) << name << " fp16 " << e.stage;
      }
      EXPECT_EQ(e.error.skipped, 0u);
    }
  }

  std::unique_ptr<tonemap::gpu::HeadlessContext> context_;
  std::unique_ptr<tonemap::gpu::Pipeline> pipeline_;
};

TEST_F(GpuLocal, EveryStageWithinBoundsOnTheRealImages) {
  for (const char* name : {"city", "forest", "interior", "studio", "sunrise"}) {
    check(tonemap::read_image(test::data_path(std::string("hdr/") + name + ".exr")), name);
  }
}

TEST_F(GpuLocal, EveryStageWithinBoundsOnTenOrdersOfMagnitude) {
  check(ten_orders_ramp(), "ramp");
}

TEST_F(GpuLocal, EveryZoneCountMatchesTheReference) {
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/studio.exr"));
  for (int zones = 1; zones <= 8; ++zones) {
    tonemap::ToneMapParams params;
    params.zones = zones;
    const auto errors = tonemap::gpu::stage_errors(*pipeline_, image, params, Precision::Fp32);
    EXPECT_LE(errors.back().error.rms_percent, 0.1051 / 10) << zones;
  }
}

// The blurs' compute twin gives what the fragment passes give, for both storage precisions and
// both blur methods (the same weights, order of summation and rounding), in GL and ES; in ES
// with fp16 storage there is no r16f image format and the fragment passes run.
void expect_compute_blurs_equal_fragment_blurs(tonemap::gpu::Pipeline& pipeline, bool gles) {
  using Path = tonemap::gpu::Pipeline::ComputePath;
  using tonemap::gpu::BlurMethod;
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/interior.exr"));
  tonemap::ToneMapParams params;
  params.zones = 8;
  for (const Precision precision : {Precision::Fp16, Precision::Fp32}) {
    for (const BlurMethod method : {BlurMethod::Exact, BlurMethod::Pyramid}) {
      const std::string what = std::string(precision == Precision::Fp16 ? "fp16 " : "fp32 ") +
                               (method == BlurMethod::Exact ? "exact" : "pyramid");
      pipeline.set_parameters(params, {}, precision, method);
      ASSERT_TRUE(pipeline.set_gaussian_path(Path::Fragment));
      const tonemap::ImageD by_fragments = pipeline.process_linear(image, 0.0, true);
      EXPECT_FALSE(pipeline.compute_gaussian()) << what;
      ASSERT_TRUE(pipeline.set_gaussian_path(Path::Compute)) << "every context here has compute";
      const tonemap::ImageD by_compute = pipeline.process_linear(image, 0.0, true);
      const bool twin = !gles || precision == Precision::Fp32;
      EXPECT_EQ(pipeline.compute_gaussian(), twin) << what;
      EXPECT_EQ(tonemap::compare(by_fragments, by_compute, {}).max_abs, 0.0) << what;
      pipeline.set_gaussian_path(Path::Auto);  // timed: either may win, the result is the same
      const tonemap::ImageD by_auto = pipeline.process_linear(image, 0.0, true);
      EXPECT_EQ(tonemap::compare(by_fragments, by_auto, {}).max_abs, 0.0) << what;
    }
  }
}

TEST_F(GpuLocal, ComputeBlursEqualTheFragmentPasses) {
  expect_compute_blurs_equal_fragment_blurs(*pipeline_, false);
}

TEST(GpuLocalGles, ComputeBlursEqualTheFragmentPasses) {
  auto context = tonemap::gpu::HeadlessContext::create(tonemap::gpu::GlApi::OpenGLES);
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  expect_compute_blurs_equal_fragment_blurs(*pipeline, true);
}

TEST(GpuLocalGles, FinalImageInAnEsContext) {
  auto context = tonemap::gpu::HeadlessContext::create(tonemap::gpu::GlApi::OpenGLES);
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  tonemap::ToneMapParams params;
  params.zones = 8;
  const auto errors = tonemap::gpu::stage_errors(
      *pipeline, tonemap::read_image(test::data_path("hdr/city.exr")), params, Precision::Fp16);
  EXPECT_LE(errors.back().error.rms_percent, 1.051);
  EXPECT_LE(errors.back().error.mean_percent, 0.177);
}

}  // namespace

namespace {

TEST(GpuPyramid, FinalImageWithinOnePercentOfTheExactReference) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  tonemap::ToneMapParams params;
  params.zones = 8;
  for (const char* name : {"city", "forest", "interior", "studio", "sunrise"}) {
    const tonemap::Image image =
        tonemap::read_image(test::data_path(std::string("hdr/") + name + ".exr"));
    for (Precision precision : {Precision::Fp32, Precision::Fp16}) {
      const auto errors = tonemap::gpu::stage_errors(*pipeline, image, params, precision,
                                                     tonemap::gpu::BlurMethod::Pyramid);
      EXPECT_LE(errors.back().error.rms_percent, 1.0) << name;
      EXPECT_EQ(errors.back().error.skipped, 0u);
    }
  }
}

}  // namespace
