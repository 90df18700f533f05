// Colour recovery on the GPU (shaders/color_recovery.glsl in the display pass) against
// reference/color_recovery.cpp, Eq. 6: C_d = (C_w / L_w)^s L_d from the GPU's own Ld, every
// sample within the rounding of the ratio, the power and the product.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

#include "gpu_test_support.hpp"
#include "tonemap/reference.hpp"

namespace {

using gpu_test::kFloatRounding;

class GpuColorRecovery : public gpu_test::PipelineTest {
 protected:
  void expect_recovery(const tonemap::Image& image, tonemap::ToneMapParams params,
                       const std::string& what) {
    const tonemap::Plane lw = tonemap::luminance(image);
    for (double saturation : {0.0, 0.3, 0.6, 1.0, 2.0, 4.0}) {
      params.saturation = saturation;
      pipeline_->set_parameters(params);
      const tonemap::ImageD gpu = pipeline_->process_linear(image, 0.0, true);
      const tonemap::Plane ld = pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance);
      const tonemap::ImageD reference = tonemap::color_recovery(image, lw, ld, saturation);
      const auto bound = [&](size_t i, int c) {
        return gpu_test::color_recovery_bound(tonemap::sanitize_sample(image.pixel(i)[c]),
                                              lw.data[i], saturation);
      };
      EXPECT_EQ(gpu_test::samples_beyond(reference, gpu, bound,
                                         what + " saturation " + std::to_string(saturation)),
                0u);
    }
  }
};

TEST_P(GpuColorRecovery, EverySampleWithinItsRoundingOnTheRealImages) {
  for (const char* name : gpu_test::kRealImages) {
    tonemap::ToneMapParams params;
    expect_recovery(gpu_test::real_image(name), params, name);
    params.zones = 4;
    expect_recovery(gpu_test::real_image(name), params, std::string(name) + " local");
  }
}

// Saturated colours (one channel alone, ratios of 1/0.0722 and 0), grey, black, and
// channels that sanitising replaced.
TEST_P(GpuColorRecovery, PureHuesGreyBlackAndSanitisedChannels) {
  tonemap::Image image(48, 2, 3, 0.0f);
  const float hues[][3] = {{1, 0, 0},  {0, 1, 0},        {0, 0, 1},          {1, 1, 1},
                           {0, 0, 0},  {4, 0.5, 0.1},    {1e-6f, 1, 0},      {NAN, 1, 1},
                           {-1, 2, 3}, {INFINITY, 1, 1}, {1e30f, 1e-30f, 1}, {0.2f, 0.2f, 0.21f}};
  for (int x = 0; x < 48; ++x) {
    for (int c = 0; c < 3; ++c) {
      image.at(x, 0, c) = hues[x % 12][c];
      image.at(x, 1, c) = hues[x % 12][c] * static_cast<float>(std::pow(10.0, x / 8 - 3));
    }
  }
  expect_recovery(image, {}, "hues");
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuColorRecovery, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
