// The log-average stage on the GPU (gpu/log_average.cpp, shaders/log_average*) against
// reference/log_average.cpp: Eq. 1 and the frame's range, by fragments and by compute, on
// real images and on sizes that are no power of two.
#include <gtest/gtest.h>

#include <cmath>

#include "gpu_test_support.hpp"
#include "tonemap/reference.hpp"

namespace {

using gpu_test::kFloatRounding;
using Path = tonemap::gpu::Pipeline::ComputePath;

// Why the bound (gpu_test::log_average_bound) is what it is: the GPU sums log(delta + Lw) in
// float, 8x8 blocks at a time, level by level, then takes the mean. Each term is off by
// log's own error (2^-21 absolute on [0.5, 2], 3 ULP elsewhere: at most 6 u |t|), by the
// rounding of Lw and delta + Lw (7 u relative: 7 u absolute in the log); the sum's rounding is
// taken from a float emulation of the GPU's order of additions (similar terms round alike, so
// it need not be small: a black frame), with three standard deviations of independent
// roundings besides; the mean costs two more roundings.
class GpuLogAverage : public gpu_test::PipelineTest {
 protected:
  void expect_matches_reference(const tonemap::Image& image, const std::string& what) {
    const tonemap::Plane lw = tonemap::luminance(image);
    const double reference = tonemap::log_average(lw, 1e-5);
    double lo = lw.data[0], hi = lw.data[0];
    for (double v : lw.data) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const double bound = gpu_test::log_average_bound(image);
    for (Path path : {Path::Fragment, Path::Compute}) {
      if (!pipeline_->set_log_average_path(path)) continue;
      pipeline_->set_parameters({});
      pipeline_->process_linear(image, 0.0, true);
      const tonemap::gpu::FrameStatistics s = pipeline_->last_statistics();
      const std::string where = what + (path == Path::Compute ? " compute" : " fragments");
      EXPECT_LE(std::abs(std::log(s.log_average / reference)), bound) << where;
      // The range is one float Lw each: the luminance stage's rounding alone.
      EXPECT_NEAR(s.max_luminance, hi, 6 * kFloatRounding * hi) << where;
      EXPECT_NEAR(s.min_luminance, lo, 6 * kFloatRounding * lo) << where;
    }
  }
};

TEST_P(GpuLogAverage, WithinFloatRoundingOnTheRealImages) {
  for (const char* name : gpu_test::kRealImages)
    expect_matches_reference(gpu_test::real_image(name), name);
}

TEST_P(GpuLogAverage, TenOrdersOfMagnitudeWithNonFiniteSamples) {
  expect_matches_reference(gpu_test::ten_orders_ramp(1000, 7, true), "ramp");
}

// Blocks cut by the edge weigh what they hold: no power-of-two assumption (the mipmap
// failure of peers), down to a single pixel.
TEST_P(GpuLogAverage, SizesThatAreNoPowerOfTwo) {
  for (const auto& [w, h] : {std::pair{1, 1}, {1, 1000}, {1000, 1}, {9, 9}, {333, 77}, {65, 513}}) {
    tonemap::Image image(w, h, 3);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float v = static_cast<float>(std::exp(0.013 * x - 0.007 * y) + (x * 7 + y) % 5);
        for (int c = 0; c < 3; ++c) image.at(x, y, c) = v * (1.0f + 0.1f * c);
      }
    }
    expect_matches_reference(image, std::to_string(w) + "x" + std::to_string(h));
  }
}

// A black frame is delta: log(1e-5) everywhere (3 ULP of 11.5 from log alone).
TEST_P(GpuLogAverage, BlackFrameIsDelta) {
  const tonemap::Image black(97, 31, 3, 0.0f);
  pipeline_->set_parameters({});
  pipeline_->process_linear(black, 0.0, true);
  EXPECT_LE(std::abs(std::log(pipeline_->last_statistics().log_average / 1e-5)),
            gpu_test::log_average_bound(black));
  EXPECT_EQ(pipeline_->last_statistics().max_luminance, 0.0);
}

// The compute twin gives what the fragment pass gives (Auto times both: either may win).
TEST_P(GpuLogAverage, ComputeAndAutoEqualTheFragmentPath) {
  tonemap::Image image = gpu_test::real_image("interior");
  image.at(5, 5, 0) = NAN;
  image.at(6, 5, 1) = -1.0f;
  pipeline_->set_parameters({});
  ASSERT_TRUE(pipeline_->set_log_average_path(Path::Fragment));
  const tonemap::ImageD by_fragments = pipeline_->process_linear(image, 0.0, true);
  EXPECT_FALSE(pipeline_->compute_log_average());
  const tonemap::gpu::FrameStatistics f = pipeline_->last_statistics();
  ASSERT_TRUE(pipeline_->set_log_average_path(Path::Compute)) << "every context here has it";
  const tonemap::ImageD by_compute = pipeline_->process_linear(image, 0.0, true);
  EXPECT_TRUE(pipeline_->compute_log_average());
  const tonemap::gpu::FrameStatistics c = pipeline_->last_statistics();
  pipeline_->set_log_average_path(Path::Auto);
  const tonemap::ImageD by_auto = pipeline_->process_linear(image, 0.0, true);
  // Sums in another order: within the summation part of the bound, both ways.
  const double bound = gpu_test::log_average_bound(image);
  EXPECT_LE(std::abs(std::log(c.log_average / f.log_average)), 2 * bound);
  EXPECT_EQ(c.min_luminance, f.min_luminance);
  EXPECT_EQ(c.max_luminance, f.max_luminance);
  EXPECT_EQ(c.sanitized.nan, 1u);
  EXPECT_EQ(c.sanitized.negative, f.sanitized.negative);
  for (const tonemap::ImageD* other : {&by_compute, &by_auto}) {
    for (size_t i = 0; i < by_fragments.data.size(); ++i) {
      ASSERT_NEAR(other->data[i], by_fragments.data[i], 4 * bound * by_fragments.data[i] + 1e-30)
          << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuLogAverage, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
