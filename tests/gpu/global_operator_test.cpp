// The global operator on the GPU (shaders/global_operator.glsl in the display pass) against
// reference/global_operator.cpp: Ld of Eq. 3 and, with burn-out, Eq. 4, within float
// rounding; and the whole global frame against the reference, within the rounding of each
// stage it passes.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

#include "gpu_test_support.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace {

using gpu_test::kFloatRounding;
constexpr double u = kFloatRounding;

// Relative bounds on Ld, from the GPU's own key luminance. L = key / L̄w * Lw: Lw (6 u), key
// as a float, the division and the product (3 u). L / (1 + L) adds two roundings and passes
// L's error on times 1 / (1 + L) <= 1: 11 u. Burn-out, 1 + L / white^2, passes on the error
// of L / white^2 at most once: white as a float value and its square and inverse (3 u) with
// L's (9 u) and the product: 28 u in all; white = max is the largest float Lw times the
// scale (9 u), squared (18 u + 1 u) and inverted: 44 u.
double ld_bound(tonemap::White::Mode mode) {
  switch (mode) {
    case tonemap::White::Mode::Infinite:
      return 11 * u;
    case tonemap::White::Mode::Value:
      return 28 * u;
    case tonemap::White::Mode::Max:
      break;
  }
  return 44 * u;
}

class GpuGlobalOperator : public gpu_test::PipelineTest {
 protected:
  // The GPU's Ld against the reference's global operator on L from the GPU's own key
  // luminance (the adaptation stage's output), every pixel.
  void expect_display_luminance(const tonemap::Image& image, const tonemap::ToneMapParams& params,
                                const std::string& what) {
    pipeline_->set_parameters(params);
    pipeline_->process_linear(image, 0.0, true);
    const double key_luminance = pipeline_->last_statistics().key_luminance;
    const tonemap::Plane gpu = pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance);
    const tonemap::Plane scaled =
        tonemap::scale_luminance(tonemap::luminance(image), params.key, key_luminance);
    const tonemap::Plane reference =
        tonemap::global_operator(scaled, tonemap::resolve_white(params.white, scaled));
    const auto worst = gpu_test::max_relative_error(reference, gpu);
    EXPECT_LE(worst.relative, ld_bound(params.white.mode)) << what << " pixel " << worst.pixel;
  }
};

TEST_P(GpuGlobalOperator, DisplayLuminanceWithinFloatRoundingOnTheRealImages) {
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    for (const char* white : {"inf", "max", "4", "0.5"}) {
      tonemap::ToneMapParams params;
      params.white = tonemap::White::parse(white);
      expect_display_luminance(image, params, std::string(name) + " white " + white);
    }
  }
}

TEST_P(GpuGlobalOperator, DisplayLuminanceOverTenOrdersOfMagnitude) {
  const tonemap::Image ramp = gpu_test::ten_orders_ramp(1000, 7, true);
  for (double key : {0.01, 0.18, 0.9}) {
    tonemap::ToneMapParams params;
    params.key = key;
    expect_display_luminance(ramp, params, "key " + std::to_string(key));
    params.white = tonemap::White::parse("max");
    expect_display_luminance(ramp, params, "key " + std::to_string(key) + " white max");
  }
}

// A +Inf pixel in a dim frame scales past float: the operator's limit, 1, as in the
// reference (not inf / inf).
TEST_P(GpuGlobalOperator, InfinitePixelInADimFrameMapsToOne) {
  tonemap::Image image(16, 16, 3, 1e-4f);
  for (int c = 0; c < 3; ++c) image.at(8, 8, c) = INFINITY;
  pipeline_->set_parameters({});
  pipeline_->process_linear(image, 0.0, true);
  const tonemap::Plane ld = pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance);
  EXPECT_EQ(ld.at(8, 8), 1.0);
  // The other pixels as the reference maps them (the sanitised pixel lifts the log-average).
  const double lavg = tonemap::log_average(tonemap::luminance(image), 1e-5);
  const double l = 0.18 / lavg * tonemap::luminance(image).at(0, 0);
  EXPECT_NEAR(ld.at(0, 0), l / (1 + l),
              (gpu_test::log_average_bound(image) + ld_bound(tonemap::White::Mode::Infinite)) * l);
}

// The whole global frame against the reference: the log-average's bound (Ld passes it on at
// most once), Ld's own and the colour recovery's, at every sample.
TEST_P(GpuGlobalOperator, FinalImageWithinTheStagesRoundingOnTheRealImages) {
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    const tonemap::Plane lw = tonemap::luminance(image);
    const double lavg = gpu_test::log_average_bound(image);
    for (const char* white : {"inf", "max", "4"}) {
      for (double saturation : {0.0, 0.6, 1.0}) {
        tonemap::ToneMapParams params;
        params.white = tonemap::White::parse(white);
        params.saturation = saturation;
        pipeline_->set_parameters(params);
        const tonemap::ImageD gpu = pipeline_->process_linear(image, 0.0, true);
        const tonemap::ImageD reference = tonemap::tone_map(image, params).image;
        // d ln Ld / d ln L is at most 1 (2 with a fixed white: L / white^2 grows with L too).
        const double from_lavg = (params.white.mode == tonemap::White::Mode::Value ? 2 : 1) * lavg;
        const auto bound = [&](size_t i, int c) {
          return from_lavg + ld_bound(params.white.mode) +
                 gpu_test::color_recovery_bound(image.pixel(i)[c], lw.data[i], saturation);
        };
        EXPECT_EQ(
            gpu_test::samples_beyond(reference, gpu, bound, std::string(name) + " white " + white),
            0u);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuGlobalOperator, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
