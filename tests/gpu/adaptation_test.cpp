// The adaptation stage on the GPU (gpu/adaptation.cpp, shaders/adaptation.frag) against
// reference/adaptation.cpp: the adapted luminance kept on the GPU in float follows the
// double-precision state frame by frame, through stiff and degenerate time steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "gpu_test_support.hpp"
#include "tonemap/adaptation.hpp"

namespace {

using gpu_test::kFloatRounding;
constexpr double u = kFloatRounding;

// How far the GPU's float state may be from the reference's after a step, to first order,
// when both adapt towards the same target: the previous frame's error decays by (1 - f); the
// step (target - state) f rounds three times; f itself is off by the rounding of dt, tau and
// dt / tau, and by exp's (3 + 2x) ULP (or the series x - x^2 / 2's truncation, x^3 / 6,
// below 1e-4).
double next_bound(double bound, double state, double target, double dt, double tau) {
  if (!(std::isfinite(dt) && dt > 0)) return bound;
  const double x = tau > 0 ? dt / tau : 1e30;
  const double f = x < 1e-4 ? x - 0.5 * x * x : -std::expm1(-x);
  const double f_error = x < 1e-4
                             ? x * x * x / 6 + 6 * u * f
                             : 2 * (3 + 2 * x) * u * std::exp(-x) + u + 3 * u * x * std::exp(-x);
  const double step = std::abs(target - state);
  return (1 - f) * bound + step * f_error + u * (2 * step * f + std::abs(state) + step);
}

class GpuAdaptation : public gpu_test::PipelineTest {};

// 10,000 frames of a random walk over 12 orders of magnitude, with degenerate time steps
// (zero, negative, NaN), stiff ones (1e-6 s) and 10 s hitches: at every frame the GPU's
// adapted luminance is within the bound derived above (plus exp's rounding of the state, as
// the statistics read it) of the reference fed with the GPU's own targets.
TEST_P(GpuAdaptation, FollowsTheReferenceOver10000Frames) {
  std::mt19937 rng(3);
  std::normal_distribution<double> walk(0.0, 0.4);
  std::uniform_real_distribution<double> dt_range(0.0, 0.2);
  const tonemap::AdaptationParams params{0.1, 0.4, std::numeric_limits<double>::infinity()};
  tonemap::Adaptation reference(params);
  pipeline_->set_parameters({}, params);
  const double degenerate[] = {0.0, -1.0, std::nan(""), 1e-6, 10.0};
  double log_level = 0.0, bound = 0.0, worst_ratio = 0.0;
  double held = 0.0;  // log of the target the state moves towards: the previous frame's
  for (int frame = 0; frame < 10000; ++frame) {
    log_level = std::clamp(log_level + walk(rng), -6.0, 6.0);
    const float level = static_cast<float>(std::pow(10.0, log_level));
    const double dt = frame % 37 == 0 ? degenerate[(frame / 37) % 5] : dt_range(rng);
    pipeline_->process_linear(tonemap::Image(4, 2, 3, level), dt, frame == 0);
    const tonemap::gpu::FrameStatistics s = pipeline_->last_statistics();
    const double state = reference.log_luminance();
    const double tau = held > state ? params.tau_up : params.tau_down;
    bound = frame == 0 ? 0.0 : next_bound(bound, state, held, dt, tau);
    const double expected = reference.update(s.log_average, dt);  // the GPU's own target
    held = std::log(s.log_average);
    ASSERT_TRUE(std::isfinite(s.key_luminance)) << frame;
    const double allowed = bound + (6 + 4 * std::abs(std::log(expected))) * u;
    const double error = std::abs(std::log(s.key_luminance / expected));
    ASSERT_LE(error, allowed) << "frame " << frame << " dt " << dt;
    worst_ratio = std::max(worst_ratio, error / allowed);
  }
  RecordProperty("worst_error_over_bound", std::to_string(worst_ratio));
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuAdaptation, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
