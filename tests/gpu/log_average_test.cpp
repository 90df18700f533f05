// The log-average stage on the GPU (gpu/log_average.cpp, shaders/log_average*) against
// reference/log_average.cpp: Eq. 1 and the frame's range, by fragments and by compute, on
// real images and on sizes that are no power of two.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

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

// Sampled statistics (Pipeline::set_statistics_sampling: 1 or 2 pixels a side of each 8x8
// block, placed by a hash of the block and the frame) estimate the mean of t = log(delta + Lw)
// from a stratified sample: one pixel of each block weighed by the block's pixels n_b, whose
// variance is sum n_b^2 var_b / N^2 with var_b the block's own variance of t (four pixels a
// block, one in each quarter, vary less). Each frame stays within five standard deviations
// of that, the mean of 16 frames within five of the mean's (the hash moves the samples from
// frame to frame, and no position is favoured), both besides the float bound.
double stratified_sigma(const tonemap::Image& image, double delta = 1e-5) {
  const tonemap::Plane lw = tonemap::luminance(image);
  double sum = 0, pixels = 0;
  for (int by = 0; by < lw.height; by += 8) {
    for (int bx = 0; bx < lw.width; bx += 8) {
      double s1 = 0, s2 = 0, n = 0;
      for (int y = by; y < std::min(by + 8, lw.height); ++y) {
        for (int x = bx; x < std::min(bx + 8, lw.width); ++x) {
          const double t = std::log(delta + lw.at(x, y));
          s1 += t;
          s2 += t * t;
          ++n;
        }
      }
      sum += n * n * std::max(0.0, s2 / n - (s1 / n) * (s1 / n));
      pixels += n;
    }
  }
  return std::sqrt(sum) / pixels;
}

TEST_P(GpuLogAverage, SampledStatisticsWithinTheirStratifiedSamplingError) {
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    const double reference = tonemap::log_average(tonemap::luminance(image), 1e-5);
    const double sigma = stratified_sigma(image), bound = gpu_test::log_average_bound(image);
    ASSERT_GT(sigma, 0.0) << name;
    for (int samples : {1, 2}) {
      const std::string what = std::string(name) + " " + std::to_string(samples);
      pipeline_->set_parameters({});
      pipeline_->set_statistics_sampling(samples);
      double mean_log = 0, distinct = 0, previous = 0;
      constexpr int kFrames = 16;
      for (int f = 0; f < kFrames; ++f) {
        pipeline_->process_linear(image, 0.0, true);
        EXPECT_TRUE(pipeline_->statistics_sampled()) << what;
        const double l = pipeline_->last_statistics().log_average;
        EXPECT_LE(std::abs(std::log(l / reference)), 5 * sigma + bound) << what << " frame " << f;
        mean_log += std::log(l / reference) / kFrames;
        distinct += f > 0 && l != previous;
        previous = l;
      }
      EXPECT_LE(std::abs(mean_log), 5 * sigma / std::sqrt(kFrames) + bound) << what;
      EXPECT_GE(distinct, kFrames / 2) << what << ": the samples do not move";
    }
    pipeline_->set_statistics_sampling(0);
  }
}

// White = max and zones = auto need every pixel (the frame's maximum, the blocks' steps): the
// sampling request is set aside there, and the statistics are exact.
TEST_P(GpuLogAverage, SampledStatisticsStepAsideWhereEveryPixelIsNeeded) {
  const tonemap::Image image = gpu_test::real_image("interior");
  const tonemap::Plane lw = tonemap::luminance(image);
  const double reference = tonemap::log_average(lw, 1e-5);
  const double hi = *std::max_element(lw.data.begin(), lw.data.end());
  tonemap::ToneMapParams white_max;
  white_max.white.mode = tonemap::White::Mode::Max;
  tonemap::ToneMapParams automatic;
  automatic.set_zones("auto");
  for (const tonemap::ToneMapParams& params : {white_max, automatic}) {
    pipeline_->set_parameters(params);
    pipeline_->set_statistics_sampling(1);
    pipeline_->process_linear(image, 0.0, true);
    EXPECT_FALSE(pipeline_->statistics_sampled());
    const tonemap::gpu::FrameStatistics s = pipeline_->last_statistics();
    EXPECT_LE(std::abs(std::log(s.log_average / reference)), gpu_test::log_average_bound(image));
    EXPECT_NEAR(s.max_luminance, hi, 6 * kFloatRounding * hi);
  }
  pipeline_->set_statistics_sampling(0);
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuLogAverage, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
