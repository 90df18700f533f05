// The sampled operators on the GPU (gpu/sampled_operator.cpp, display.frag CURVE) against
// their CPU twin (tonemap::OperatorFrames, the same boxes, operator and fit in double
// precision) and against the exact operator on every pixel: on the real images, for every
// operator and strategy; a frame late through process_texture; on the extreme inputs of
// docs/stability.md; with any time step; with an input scale.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <EGL/egl.h>
#include <GLES3/gl3.h>

#include "gpu_test_support.hpp"
#include "tonemap/operator_frame.hpp"
#include "tonemap/operators.hpp"

namespace {

namespace ops = tonemap::operators;
using tonemap::sampling::Strategy;

tonemap::gpu::SampledOperator sampled(const std::string& name, Strategy strategy) {
  tonemap::gpu::SampledOperator op;
  op.name = name;
  op.sampling.strategy = strategy;
  return op;
}

// The CPU twin's display luminance for one frame (exact: the operator on every pixel).
tonemap::Plane cpu_display(const tonemap::gpu::SampledOperator& op, const tonemap::Image& image,
                           Strategy strategy) {
  tonemap::OperatorFrameOptions options;
  options.sampling = op.sampling;
  options.sampling.strategy = strategy;
  options.segments = op.segments;
  options.color = false;
  tonemap::OperatorFrames frames(ops::make_operator(op.name, op.values, {}), options);
  return frames.process(image, 0.0, true).display;
}

class GpuSampledOperator : public gpu_test::PipelineTest {
 protected:
  tonemap::Plane gpu_display(const tonemap::gpu::SampledOperator& op, const tonemap::Image& image,
                             double delta = tonemap::ToneMapParams{}.delta) {
    tonemap::ToneMapParams params;
    params.delta = delta;
    pipeline_->set_parameters(params, {}, tonemap::gpu::Precision::Fp32);
    pipeline_->set_operator(op);
    pipeline_->process_linear(image, 0.0, true);
    return pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance);
  }
};

std::string describe(const std::string& op, Strategy s, const std::string& image,
                     const tonemap::DisplayError& e) {
  return op + " " + std::string(tonemap::sampling::strategy_name(s)) + " on " + image + ": mean " +
         std::to_string(e.mean_percent) + " %, RMS " + std::to_string(e.rms_percent) +
         " %, within one code " + std::to_string(100 * e.within_one_code) + " %, worst " +
         std::to_string(e.max_codes) + " codes";
}

// The GPU gathers the twin's boxes and fits the same curve; it differs by float: the box means
// and the frame's statistics (the log-average within log_average_bound, the mean and the
// extremes to float rounding), and by the curve's 4096-point table, interpolated linearly in
// Ld where the curve is linear in ln(Ld + 1e-4): off by (h^2 / 8) s^2 (Ld + 1e-4) / Ld for a
// log-log slope s and a step h of 1/4095 of the range in ln Lw (up to 35: h < 0.009), below
// 1e-5 relative for s <= 1 where Ld >> 1e-4. A knot the greedy fit places differently (two
// candidates within float of each other) moves the curve by less than its own fitting error.
// Measured worst over all 90 (EGL GL and ES, OSMesa alike): 4.3e-4 % mean (6e-4 % in a
// sequence), 1.6e-3 % RMS, every pixel within one code; the bounds: the table's 1e-5 for the
// mean, about three times the measured RMS.
constexpr double kMean = 1e-3, kRms = 5e-3, kWithin = 0.9999;
TEST_P(GpuSampledOperator, IsItsCpuTwinOnTheRealImages) {
  tonemap::DisplayError worst;
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    for (const ops::OperatorInfo& info : ops::operator_list()) {
      for (Strategy s : {Strategy::Halton, Strategy::Downsample, Strategy::Random}) {
        const tonemap::gpu::SampledOperator op = sampled(std::string(info.name), s);
        const tonemap::Plane twin = cpu_display(op, image, s);
        const tonemap::Plane gpu = gpu_display(op, image);
        const tonemap::DisplayError e = tonemap::display_error(twin, gpu);
        const std::string what = describe(op.name, s, name, e);
        EXPECT_LT(e.mean_percent, kMean) << what;
        EXPECT_LT(e.rms_percent, kRms) << what;
        EXPECT_GT(e.within_one_code, kWithin) << what;
        worst.mean_percent = std::max(worst.mean_percent, e.mean_percent);
        worst.rms_percent = std::max(worst.rms_percent, e.rms_percent);
        worst.within_one_code = std::min(worst.within_one_code, e.within_one_code);
        worst.max_codes = std::max(worst.max_codes, e.max_codes);
      }
    }
  }
  std::printf(
      "worst against the twin, every operator, strategy and image: mean %g %%, RMS %g %%, "
      "within one code %g %%\n",
      worst.mean_percent, worst.rms_percent, 100 * worst.within_one_code);
}

// The targets at the defaults (16384 Halton samples, 32 segments), on the GPU: against
// the exact operator, <= 0.5 % mean and <= 1 % RMS of display values, >= 99 % of pixels within
// one 8-bit code.
TEST_P(GpuSampledOperator, MeetsTheAccuracyTargetsAtTheDefaults) {
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    for (const ops::OperatorInfo& info : ops::operator_list()) {
      const tonemap::gpu::SampledOperator op = sampled(std::string(info.name), Strategy::Halton);
      const tonemap::DisplayError e =
          tonemap::display_error(cpu_display(op, image, Strategy::Exact), gpu_display(op, image));
      const std::string what = describe(op.name, Strategy::Halton, name, e);
      std::printf("%s\n", what.c_str());
      EXPECT_LE(e.mean_percent, 0.5) << what;
      EXPECT_LE(e.rms_percent, 1.0) << what;
      EXPECT_GE(e.within_one_code, 0.99) << what;
    }
  }
}

// Temporal reuse: over a sequence the GPU keeps and replaces the twin's slots, 1/8 a frame.
TEST_P(GpuSampledOperator, ReusesSamplesAsItsTwinOverASequence) {
  const tonemap::Image first = gpu_test::real_image("city");
  tonemap::Image brighter = first;
  for (float& v : brighter.data) v *= 4.0f;
  tonemap::gpu::SampledOperator op = sampled("ward97", Strategy::Random);
  tonemap::OperatorFrameOptions options;
  options.sampling = op.sampling;
  options.color = false;
  tonemap::OperatorFrames twin(ops::make_operator(op.name, {}, {}), options);
  pipeline_->set_parameters({}, {}, tonemap::gpu::Precision::Fp32);
  pipeline_->set_operator(op);
  // Adaptation in an instant: the operator reads the frame's log-average, as the twin does.
  tonemap::AdaptationParams instant;
  instant.tau_up = instant.tau_down = 0;
  pipeline_->set_parameters({}, instant, tonemap::gpu::Precision::Fp32);
  for (int frame = 0; frame < 6; ++frame) {
    const tonemap::Image& image = frame < 2 ? first : brighter;
    const tonemap::Plane expected = twin.process(image, 1.0 / 60, frame == 0).display;
    pipeline_->process_linear(image, 1.0 / 60, frame == 0);
    const tonemap::DisplayError e = tonemap::display_error(
        expected, pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance));
    EXPECT_LT(e.mean_percent, kMean) << "frame " << frame;
    EXPECT_GT(e.within_one_code, kWithin) << "frame " << frame;
  }
}

// docs/stability.md's extreme frames through every operator: finite, non-negative display
// values no brighter than the operator's own largest, for any strategy.
TEST_P(GpuSampledOperator, ExtremeInputsStayFiniteAndBounded) {
  std::vector<std::pair<std::string, tonemap::Image>> frames;
  frames.emplace_back("ten orders with NaN, Inf, -Inf, negative",
                      gpu_test::ten_orders_ramp(256, 16, true));
  tonemap::Image black(64, 32, 3);
  frames.emplace_back("black", black);
  tonemap::Image range(256, 16, 3);
  for (int x = 0; x < range.width; ++x)
    for (int y = 0; y < range.height; ++y)
      for (int c = 0; c < 3; ++c)
        range.pixel(static_cast<size_t>(y) * range.width + x)[c] =
            static_cast<float>(std::pow(10.0, -8 + 17.0 * x / (range.width - 1)));
  frames.emplace_back("1e-8 .. 1e9", range);
  tonemap::Image flat(64, 32, 3);
  for (float& v : flat.data) v = 1e9f;
  frames.emplace_back("flat 1e9", flat);
  for (const auto& [what, image] : frames) {
    for (const ops::OperatorInfo& info : ops::operator_list()) {
      for (Strategy s : {Strategy::Halton, Strategy::Downsample, Strategy::Random}) {
        tonemap::gpu::SampledOperator op = sampled(std::string(info.name), s);
        op.sampling.samples = tonemap::sampling::kMinSamples;
        pipeline_->set_parameters({}, {}, tonemap::gpu::Precision::Fp32);
        pipeline_->set_operator(op);
        const tonemap::ImageD out = pipeline_->process_linear(image, 0.0, true);
        const tonemap::ToneCurve curve = pipeline_->last_curve();
        double brightest = curve.display_at_zero;
        for (double d : curve.display) brightest = std::max(brightest, d);
        const tonemap::Plane ld = pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance);
        size_t bad = 0;
        for (double v : out.data) bad += !(std::isfinite(v) && v >= 0);
        for (double v : ld.data)
          bad += !(std::isfinite(v) && v >= 0 && v <= brightest * (1 + 1e-5));
        EXPECT_EQ(bad, 0u) << info.name << " " << tonemap::sampling::strategy_name(s) << " on "
                           << what;
      }
    }
  }
}

// The time-dependent operator's own adaptation (pattanaik00, on the CPU) for time steps from
// 1e-6 s to 1e6 s after a change of scene: finite; a step of 1e6 s is the adapted frame, one
// of 1e-6 s leaves the picture where it was.
TEST_P(GpuSampledOperator, TimeDependentOperatorIsStableForAnyStep) {
  const tonemap::Image dim = gpu_test::real_image("studio");
  tonemap::Image bright = dim;
  for (float& v : bright.data) v *= 1000.0f;
  const tonemap::gpu::SampledOperator op = sampled("pattanaik00", Strategy::Halton);
  pipeline_->set_parameters({}, {}, tonemap::gpu::Precision::Fp32);
  pipeline_->set_operator(op);
  pipeline_->process_linear(bright, 0.0, true);
  const tonemap::Plane adapted = pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance);
  for (double dt : {1e-6, 1e-3, 1.0, 1e3, 1e6}) {
    pipeline_->set_operator(op);
    pipeline_->process_linear(dim, 0.0, true);
    pipeline_->process_linear(bright, dt, false);
    const tonemap::Plane after = pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance);
    size_t bad = 0;
    for (double v : after.data) bad += !(std::isfinite(v) && v >= 0);
    EXPECT_EQ(bad, 0u) << "dt " << dt;
    if (dt == 1e6) {
      EXPECT_LT(tonemap::display_error(adapted, after).mean_percent, 0.5) << "dt " << dt;
    }
    if (dt == 1e-6) {
      // The still dim-adapted eye sees the bright frame burnt out: far from adapted.
      EXPECT_GT(tonemap::display_error(adapted, after).mean_percent, 5.0) << "not yet adapted";
    }
  }
}

// Operators that read absolute luminance take the frame's 1 as input_scale: a frame with
// scale s (and the log-average's guard delta / s, as the shim passes it: its statistics are of
// the frame as it is) is the frame times s with scale 1.
TEST_P(GpuSampledOperator, InputScaleIsWorldLuminance) {
  const tonemap::Image image = gpu_test::real_image("interior");
  tonemap::Image scaled = image;
  for (float& v : scaled.data) v *= 250.0f;
  for (const char* name : {"tumblin99", "pattanaik00", "ward97"}) {
    tonemap::gpu::SampledOperator op = sampled(name, Strategy::Halton);
    const tonemap::Plane expected = gpu_display(op, scaled);
    op.input_scale = 250.0;
    const tonemap::Plane test = gpu_display(op, image, tonemap::ToneMapParams{}.delta / 250.0);
    const tonemap::DisplayError e = tonemap::display_error(expected, test);
    EXPECT_LT(e.mean_percent, kMean) << name;
    EXPECT_GT(e.within_one_code, kWithin) << name;
  }
}

// The sampled path's passes: the global path's, and the gathering pass.
TEST_P(GpuSampledOperator, CostsOnePassMoreThanTheGlobalOperator) {
  const tonemap::Image image = gpu_test::real_image("city");
  pipeline_->set_parameters({}, {}, tonemap::gpu::Precision::Fp32);
  pipeline_->process_linear(image, 0.0, true);
  const int global = pipeline_->last_statistics().passes;
  for (const ops::OperatorInfo& info : ops::operator_list()) {
    pipeline_->set_operator(sampled(std::string(info.name), Strategy::Halton));
    pipeline_->process_linear(image, 0.0, true);
    pipeline_->process_linear(image, 0.0, false);
    EXPECT_EQ(pipeline_->last_statistics().passes, global + 1) << info.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuSampledOperator, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace

namespace {

// process_texture applies the newest curve that has arrived without waiting; the first frame
// after set_operator waits for its own samples, so it is process_linear's frame.
TEST(GpuSampledTexture, FirstFrameWaitsLaterFramesUseTheNewestCurve) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  const tonemap::Image image = gpu_test::real_image("forest");
  const gpu_test::TextureFrame frame = gpu_test::texture_frame(image);

  const tonemap::gpu::SampledOperator op = sampled("drago03", Strategy::Halton);
  pipeline->set_operator(op);
  const tonemap::ImageD reference = pipeline->process_linear(image, 0.0, true);
  pipeline->set_operator(op);  // starts again: its first frame waits
  for (int f = 0; f < 4; ++f) {
    pipeline->process_texture(frame.input, image.width, image.height, 1.0 / 60, f == 0,
                              frame.framebuffer);
    const tonemap::Plane test = frame.read(image.width, image.height, 1);
    tonemap::Plane expected(image.width, image.height, 1);
    for (size_t i = 0; i < image.pixels(); ++i) expected.data[i] = reference.pixel(i)[1];
    const tonemap::DisplayError e = tonemap::display_error(expected, test);
    if (f == 0) {
      EXPECT_EQ(e.max_codes, 0.0) << "the first frame is the frame's own curve";
      EXPECT_LT(e.mean_percent, 1e-4);
    } else {
      // Later frames draw 1/8 of the samples anew (other Halton points): another curve
      // through the same operator, within the sampled path's own error of it.
      EXPECT_LT(e.mean_percent, 0.5) << "frame " << f;
      EXPECT_GT(e.within_one_code, 0.99) << "frame " << f;
    }
  }
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

}  // namespace
