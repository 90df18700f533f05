// The gaussian stage on the GPU (gpu/gaussian.cpp, shaders/gaussian*) against
// reference/gaussian.cpp: the blurs of the GPU's own L within the rounding of their sums, in
// fp32 and fp16 storage; the compute twin equal to the fragment passes; the pyramid and the
// multiscale blurs within their approximations.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gpu_test_support.hpp"
#include "tonemap/metrics.hpp"
#include "tonemap/reference.hpp"

namespace {

using gpu_test::kFloatRounding;
using tonemap::gpu::BlurMethod;
using tonemap::gpu::Precision;
using tonemap::gpu::Stage;

class GpuGaussian : public gpu_test::PipelineTest {
 protected:
  // The largest blur of a frame with `zones` scales against the reference's blur of the L the
  // GPU stored (so that only the blur's own error is measured).
  void expect_blur(const tonemap::Image& image, int zones, Precision precision,
                   const std::string& what, BlurMethod method = BlurMethod::Exact) {
    tonemap::ToneMapParams params;
    params.zones = zones;
    pipeline_->set_parameters(params, {}, precision, method);
    pipeline_->process_linear(image, 0.0, true);
    const tonemap::Plane scaled = pipeline_->read_stage(Stage::ScaledLuminance);
    const tonemap::Plane gpu = pipeline_->read_stage(Stage::LargestConvolution);
    const tonemap::Plane reference = tonemap::gaussian_blur(scaled, tonemap::zone_scale(zones - 1));
    const auto worst = gpu_test::max_error_over_bound(
        reference, gpu, gpu_test::blur_relative_bound(zones - 1, precision),
        gpu_test::blur_absolute_bound(precision));
    EXPECT_LE(worst.relative, 1.0) << what << " zone " << zones - 1 << " pixel " << worst.pixel;
  }

  // An impulse's response to the largest of `zones` scales of `method`, at every phase of the
  // impulse against the coarsest grid it passes: the mass kept, and the exact kernel's
  // variance (sigma^2 plus the pixel integration's 1/12) on average over the phases.
  void expect_mass_and_variance(int zones, int level, BlurMethod method) {
    tonemap::ToneMapParams params;
    params.zones = zones;
    const double sigma = tonemap::zone_scale(zones - 1) / 4;
    const double exact_variance = sigma * sigma + 1.0 / 12;
    pipeline_->set_parameters(params, {}, Precision::Fp32, method);
    double variance_sum = 0;
    const int phases = 1 << level;
    for (int phase = 0; phase < phases; ++phase) {
      tonemap::Image image(256, 64, 3, 0.0f);
      const int cx = 128 + phase, cy = 32;
      for (int c = 0; c < 3; ++c) image.at(cx, cy, c) = 1000.0f;
      pipeline_->process_linear(image, 0.0, true);
      const tonemap::Plane scaled = pipeline_->read_stage(Stage::ScaledLuminance);
      const tonemap::Plane blurred = pipeline_->read_stage(Stage::LargestConvolution);
      double mass = 0, moment = 0;
      for (int y = 0; y < blurred.height; ++y) {
        for (int x = 0; x < blurred.width; ++x) {
          mass += blurred.at(x, y);
          moment += blurred.at(x, y) * (x - cx) * (x - cx);
        }
      }
      EXPECT_NEAR(mass, scaled.at(cx, cy), 1e-5 * scaled.at(cx, cy))
          << zones << " zones, phase " << phase;
      variance_sum += moment / mass;
    }
    // Along x (y alike); the boxes' and the tent's variances hold on average over the phases.
    EXPECT_NEAR(variance_sum / phases, exact_variance, 0.01 * exact_variance) << zones << " zones";
  }
};

TEST_P(GpuGaussian, EveryScaleWithinTheRoundingOfItsSumsOnARealImage) {
  const tonemap::Image image = gpu_test::real_image("interior");
  for (int zones = 1; zones <= 8; ++zones) {
    for (Precision precision : {Precision::Fp32, Precision::Fp16})
      expect_blur(image, zones, precision, precision == Precision::Fp32 ? "fp32" : "fp16");
  }
}

TEST_P(GpuGaussian, SmallestAndLargestScalesOnTheRealImages) {
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    for (int zones : {1, 8}) expect_blur(image, zones, Precision::Fp32, name);
  }
}

// Frames smaller than the kernel: borders clamp to the edge as the reference's do.
TEST_P(GpuGaussian, FramesSmallerThanTheKernel) {
  for (const auto& [w, h] : {std::pair{1, 1}, {3, 40}, {40, 3}, {17, 17}}) {
    const tonemap::Image image = gpu_test::ten_orders_ramp(w, h, false);
    expect_blur(image, 8, Precision::Fp32, std::to_string(w) + "x" + std::to_string(h));
  }
}

// The compute twin gives what the fragment passes give, bit for bit (the same weights, order
// of summation and rounding), for both storage precisions and both blur methods; in ES with
// fp16 storage there is no r16f image format and the fragment passes run.
TEST_P(GpuGaussian, ComputeTwinEqualsTheFragmentPasses) {
  using Path = tonemap::gpu::Pipeline::ComputePath;
  const tonemap::Image image = gpu_test::real_image("interior");
  tonemap::ToneMapParams params;
  params.zones = 8;
  for (const Precision precision : {Precision::Fp16, Precision::Fp32}) {
    for (const BlurMethod method : {BlurMethod::Exact, BlurMethod::Pyramid}) {
      const std::string what = std::string(precision == Precision::Fp16 ? "fp16 " : "fp32 ") +
                               (method == BlurMethod::Exact ? "exact" : "pyramid");
      pipeline_->set_parameters(params, {}, precision, method);
      ASSERT_TRUE(pipeline_->set_gaussian_path(Path::Fragment));
      const tonemap::ImageD by_fragments = pipeline_->process_linear(image, 0.0, true);
      EXPECT_FALSE(pipeline_->compute_gaussian()) << what;
      ASSERT_TRUE(pipeline_->set_gaussian_path(Path::Compute)) << "every context here has it";
      const tonemap::ImageD by_compute = pipeline_->process_linear(image, 0.0, true);
      EXPECT_EQ(pipeline_->compute_gaussian(), !es() || precision == Precision::Fp32) << what;
      EXPECT_EQ(tonemap::compare(by_fragments, by_compute, {}).max_abs, 0.0) << what;
      pipeline_->set_gaussian_path(Path::Auto);  // timed: either may win, the result is the same
      const tonemap::ImageD by_auto = pipeline_->process_linear(image, 0.0, true);
      EXPECT_EQ(tonemap::compare(by_fragments, by_auto, {}).max_abs, 0.0) << what;
    }
  }
}

// The pyramid approximates the large scales by a box down, the remaining variance, and a
// bilinear tap up (gaussian.cpp's pyramid_scale): an impulse's response keeps its mass and,
// over the phases of the impulse against the 2^k grid, the exact kernel's variance.
TEST_P(GpuGaussian, PyramidKeepsTheMassAndVarianceOfTheExactKernel) {
  const double sigma = tonemap::zone_scale(7) / 4;
  const int k = static_cast<int>(std::floor(std::log2(sigma / 1.5)));  // docs/gpu.md, Pyramid
  ASSERT_GE(k, 1);
  expect_mass_and_variance(8, k, BlurMethod::Pyramid);
}

// The multiscale blurs (gpu/gaussian_packed.cpp) build each level on the largest scale of the
// level below; the variances of that chain (kernel, box, kernel, ..., tent) add up to the exact
// kernel's for the middle scales (zone 4, at half resolution, the largest of five) and the
// large ones (zone 7, at a quarter).
TEST_P(GpuGaussian, MultiscaleKeepsTheMassAndVarianceOfTheExactKernel) {
  expect_mass_and_variance(5, 1, BlurMethod::Multiscale);
  expect_mass_and_variance(8, 2, BlurMethod::Multiscale);
}

// Its small scales (zones 0..3, full resolution) are the reference's kernels, four to a pass,
// summed in the reference's order: the largest of four within the exact blurs' rounding bound.
TEST_P(GpuGaussian, MultiscaleSmallScalesAreTheReferenceKernels) {
  const tonemap::Image image = gpu_test::real_image("interior");
  for (const Precision precision : {Precision::Fp32, Precision::Fp16})
    expect_blur(image, 4, precision, precision == Precision::Fp16 ? "fp16" : "fp32",
                BlurMethod::Multiscale);
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuGaussian, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
