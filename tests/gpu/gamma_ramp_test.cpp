// The gamma-ramp pass (shaders/gamma_ramp.frag) against reference/gamma_ramp.cpp: a frame
// tone-mapped through a ramp equals the frame read through the ramp on the CPU and
// tone-mapped without one, in either input encoding; a ramp costs one pass, and an identity
// ramp (or none) costs nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gpu_test_support.hpp"
#include "tonemap/gamma_ramp.hpp"

namespace {

class GpuGammaRamp : public gpu_test::PipelineTest {
 protected:
  tonemap::ImageD run(const tonemap::Image& image, const tonemap::GammaRamp& ramp, bool srgb) {
    pipeline_->set_parameters({}, {}, tonemap::gpu::Precision::Fp32);
    pipeline_->set_input_encoding(srgb);
    pipeline_->set_gamma_ramp(ramp);
    pipeline_->process_linear(image, 0.0, true);  // the passes counted are the second frame's
    return pipeline_->process_linear(image, 0.0, true);
  }
};

// A frame of display values in [0, 1.5] (or radiance), with a NaN, an Inf and a negative.
tonemap::Image test_frame(bool srgb) {
  tonemap::Image image = gpu_test::ten_orders_ramp(256, 16, true);
  if (srgb) {
    for (float& v : image.data)
      v = std::isfinite(v) && v > 0 ? std::log10(v) / 5 * 0.75f + 0.75f : v;
  }
  return image;
}

TEST_P(GpuGammaRamp, EqualsTheFrameReadThroughItOnTheCpu) {
  tonemap::GammaRamp ramp = tonemap::GammaRamp::from_gamma(1.6, 1.2, 0.8);
  ramp.red[10] = 30000;  // not a power curve: an entry out of line
  for (bool srgb : {true, false}) {
    const tonemap::Image image = test_frame(srgb);
    tonemap::Image on_cpu = image;
    tonemap::apply_gamma_ramp(on_cpu, ramp, srgb);
    const tonemap::ImageD reference = run(on_cpu, {}, srgb);
    const int passes = pipeline_->last_statistics().passes;
    const tonemap::ImageD with_pass = run(image, ramp, srgb);
    EXPECT_EQ(pipeline_->last_statistics().passes, passes + 1) << "one pass more";
    // Float against double in the ramp's interpolation and, for radiance, in the sRGB
    // curve and its inverse (pow to a few 2^-21 of log2, times 2.4): 1e-5 relative, which the
    // operator's compression keeps (its derivative is at most 1 in log-log).
    double worst = 0;
    for (size_t i = 0; i < reference.data.size(); ++i) {
      const double r = reference.data[i], g = with_pass.data[i];
      worst = std::max(worst, std::abs(g - r) / std::max(r, 1e-4));
    }
    EXPECT_LT(worst, 1e-4) << (srgb ? "display values" : "radiance");
  }
}

TEST_P(GpuGammaRamp, IdentityOrNoRampIsNoPass) {
  const tonemap::Image image = test_frame(true);
  const tonemap::ImageD none = run(image, {}, true);
  const int passes = pipeline_->last_statistics().passes;
  const tonemap::ImageD identity = run(image, tonemap::GammaRamp::from_gamma(1, 1, 1), true);
  EXPECT_EQ(pipeline_->last_statistics().passes, passes);
  EXPECT_EQ(none.data, identity.data);
  run(image, tonemap::GammaRamp::from_gamma(2, 2, 2), true);
  EXPECT_EQ(pipeline_->last_statistics().passes, passes + 1);
  EXPECT_EQ(run(image, {}, true).data, none.data) << "an empty ramp clears the one set before";
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuGammaRamp, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
