// Stiff and extreme inputs (docs/stability.md): every case through the double-precision
// reference and the GPU pipeline (fp16 and fp32, global and 8 zones, exact and pyramid blur).
// Whatever comes in, what comes out is defined: finite, non-negative linear values, display
// values in [0, 1], and a global operator whose output luminance stays below 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace {

struct Case {
  std::string name;
  std::function<tonemap::Image()> make;
};

tonemap::Image filled(int w, int h, const std::function<float(int, int, int)>& f) {
  tonemap::Image image(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = f(x, y, c);
    }
  }
  return image;
}

std::vector<Case> cases() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float denormal = std::numeric_limits<float>::denorm_min() * 1000.0f;
  return {
      {"all_black", [] { return filled(64, 48, [](int, int, int) { return 0.0f; }); }},
      {"one_pixel_1e30_in_a_dim_image",
       [] {
         return filled(64, 48,
                       [](int x, int y, int) { return x == 20 && y == 30 ? 1e30f : 0.01f; });
       }},
      {"nan_and_infinities",
       [=] {
         return filled(64, 48, [=](int x, int y, int c) {
           const int k = (x * 7 + y * 3 + c) % 11;
           return k == 0 ? nan : k == 1 ? inf : k == 2 ? -inf : 0.5f;
         });
       }},
      {"negative_values",
       [] {
         return filled(64, 48, [](int x, int y, int c) {
           return (x + y + c) % 3 == 0 ? -std::pow(10.0f, static_cast<float>(x % 7)) : 0.2f;
         });
       }},
      {"denormals",
       [=] { return filled(64, 48, [=](int x, int, int) { return x % 2 ? denormal : 0.1f; }); }},
      {"above_the_fp16_range",
       [] {
         return filled(64, 48, [](int x, int, int) {
           return x < 32 ? 1.0f : std::pow(10.0f, 5.0f + static_cast<float>(x % 5));
         });
       }},
      {"one_by_one", [] { return filled(1, 1, [](int, int, int) { return 3.0f; }); }},
      {"one_by_n", [] { return filled(1, 257, [](int, int y, int) { return 0.01f * (1 + y); }); }},
      {"n_by_one", [] { return filled(257, 1, [](int x, int, int) { return 0.01f * (1 + x); }); }},
      {"constant", [] { return filled(64, 48, [](int, int, int) { return 5.0f; }); }},
      {"ramp_over_12_orders",
       [] {
         return filled(1200, 4, [](int x, int, int c) {
           return std::pow(10.0f, x / 100.0f - 6.0f) * (1.0f - 0.2f * static_cast<float>(c));
         });
       }},
      {"checkerboard_1e-6_1e6",
       [] { return filled(64, 64, [](int x, int y, int) { return (x + y) % 2 ? 1e6f : 1e-6f; }); }},
  };
}

// What every output must be: finite, non-negative, and (displayed) clamped into [0, 1]. The
// linear values may pass 1 (saturated colours, the local operator's bright details) but only
// by the operator's own bounded factors, never by orders of magnitude.
void expect_defined(const tonemap::ImageD& out, const std::string& what, bool global) {
  size_t bad = 0, bright = 0;
  for (size_t i = 0; i < out.pixels(); ++i) {
    const double* p = out.pixel(i);
    for (int c = 0; c < 3; ++c) bad += !(std::isfinite(p[c]) && p[c] >= 0.0 && p[c] <= 100.0);
    bright += global && tonemap::rec709_luminance(p[0], p[1], p[2]) > 1.0 + 1e-6;
  }
  EXPECT_EQ(bad, 0u) << what << ": non-finite, negative or runaway samples";
  EXPECT_EQ(bright, 0u) << what << ": global operator luminance above 1";
}

struct Config {
  const char* name;
  int zones;
  tonemap::gpu::Precision precision;
  tonemap::gpu::BlurMethod blur;
};

constexpr Config kConfigs[] = {
    {"fp16 global", 0, tonemap::gpu::Precision::Fp16, tonemap::gpu::BlurMethod::Exact},
    {"fp32 global", 0, tonemap::gpu::Precision::Fp32, tonemap::gpu::BlurMethod::Exact},
    {"fp16 8 zones", 8, tonemap::gpu::Precision::Fp16, tonemap::gpu::BlurMethod::Exact},
    {"fp32 8 zones", 8, tonemap::gpu::Precision::Fp32, tonemap::gpu::BlurMethod::Exact},
    {"fp16 8 zones pyramid", 8, tonemap::gpu::Precision::Fp16, tonemap::gpu::BlurMethod::Pyramid},
};

class ExtremeInputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    context_ = tonemap::gpu::HeadlessContext::create();
    pipeline_ = tonemap::gpu::Pipeline::create(context_->loader());
  }
  static void TearDownTestSuite() {
    pipeline_.reset();
    context_.reset();
  }
  static std::unique_ptr<tonemap::gpu::HeadlessContext> context_;
  static std::unique_ptr<tonemap::gpu::Pipeline> pipeline_;
};
std::unique_ptr<tonemap::gpu::HeadlessContext> ExtremeInputs::context_;
std::unique_ptr<tonemap::gpu::Pipeline> ExtremeInputs::pipeline_;

TEST_F(ExtremeInputs, ReferenceAndGpuOutputsAreDefinedForEveryCase) {
  for (const Case& k : cases()) {
    const tonemap::Image image = k.make();
    for (int zones : {0, 8}) {
      tonemap::ToneMapParams params;
      params.zones = zones;
      const tonemap::FrameResult ref = tonemap::tone_map(image, params);
      expect_defined(ref.image, k.name + " reference zones " + std::to_string(zones), zones == 0);
      EXPECT_TRUE(std::isfinite(ref.log_average) && ref.log_average > 0) << k.name;
    }
    for (const Config& config : kConfigs) {
      tonemap::ToneMapParams params;
      params.zones = config.zones;
      pipeline_->set_parameters(params, {}, config.precision, config.blur);
      const tonemap::ImageD gpu = pipeline_->process_linear(image, 0.0, true);
      expect_defined(gpu, k.name + " GPU " + config.name, config.zones == 0);
      const tonemap::gpu::FrameStatistics s = pipeline_->last_statistics();
      EXPECT_TRUE(std::isfinite(s.key_luminance) && s.key_luminance > 0) << k.name;
    }
  }
}

// The all-black frame maps to black; a NaN pixel becomes 0 (black), +Inf the largest float.
TEST_F(ExtremeInputs, DocumentedMappings) {
  const tonemap::Image black = filled(8, 8, [](int, int, int) { return 0.0f; });
  pipeline_->set_parameters({});
  const tonemap::ImageD out = pipeline_->process_linear(black, 0.0, true);
  for (double v : out.data) EXPECT_EQ(v, 0.0);
  EXPECT_NEAR(pipeline_->last_statistics().log_average, 1e-5, 1e-9);  // exp(log(delta + 0))
  tonemap::Image one_nan = filled(8, 8, [](int, int, int) { return 1.0f; });
  one_nan.at(3, 3, 0) = one_nan.at(3, 3, 1) = one_nan.at(3, 3, 2) =
      std::numeric_limits<float>::quiet_NaN();
  const tonemap::ImageD nan_out = pipeline_->process_linear(one_nan, 0.0, true);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(nan_out.at(3, 3, c), 0.0);
  EXPECT_EQ(pipeline_->last_statistics().sanitized.nan, 3u);
}

// White points from 1e-300 to 1e300 on a real image, through the reference and the GPU: every
// output sample is a finite float (a burnt-out Ld of the largest float times a colour factor
// above 1 was +Inf, and a white below float's range reached the GPU as 0, no burn-out at
// all). Smaller whites burn out more (Eq. 4 is decreasing in the white point), whites far
// below every L burn out every lit pixel, whites far above every L change nothing.
TEST_F(ExtremeInputs, EveryWhitePointFrom1e300To1e300) {
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/studio.exr"));
  tonemap::ToneMapParams params;
  const tonemap::FrameResult open = tonemap::tone_map(image, params);  // white = inf
  pipeline_->set_parameters(params);
  const tonemap::ImageD gpu_open = pipeline_->process_linear(image, 0.0, true);
  // The largest and smallest lit L of the frame, for the two limits below.
  const tonemap::Plane lw = tonemap::luminance(image);
  double l_min = HUGE_VAL, l_max = 0;
  for (double v : lw.data) {
    if (v > 0) l_min = std::min(l_min, v), l_max = std::max(l_max, v);
  }
  l_min *= params.key / open.key_luminance;
  l_max *= params.key / open.key_luminance;
  std::optional<tonemap::ImageD> previous;  // the result of the last, larger white
  for (int exponent = 300; exponent >= -300; exponent -= 20) {
    const double white = std::pow(10.0, exponent);
    params.white = tonemap::White{tonemap::White::Mode::Value, white};
    const tonemap::FrameResult ref = tonemap::tone_map(image, params);
    pipeline_->set_parameters(params);
    const tonemap::ImageD gpu = pipeline_->process_linear(image, 0.0, true);
    // Ld = L (1 + L / W^2) / (1 + L) >= L^2 / (W^2 (1 + L)), above 1 for every lit pixel when
    // W^2 < L_min^2 / (1 + L_min) (the float limit: W < 1e-19 arrives as W^2 = 0); the largest
    // channel is at least Ld (its C / Lw is at least 1).
    const bool all_burnt = white * white < l_min * l_min / (1 + l_min) && white < 1e-19;
    // (L / W) / W below 2^-53 leaves 1 + it = 1: Eq. 3 exactly, in double and in float.
    const bool none_burnt = l_max / white / white < 0x1p-60 && white > 1e30;
    for (const auto* out : {&ref.image, &gpu}) {
      const char* what = out == &gpu ? "GPU" : "reference";
      size_t bad = 0, dark = 0;
      for (size_t i = 0; i < out->pixels(); ++i) {
        const double* p = out->pixel(i);
        for (int c = 0; c < 3; ++c) bad += !(std::isfinite(static_cast<float>(p[c])) && p[c] >= 0);
        dark += all_burnt && lw.data[i] > 0 && std::max({p[0], p[1], p[2]}) < 1.0;
      }
      EXPECT_EQ(bad, 0u) << what << ", white 1e" << exponent << ": samples beyond float";
      EXPECT_EQ(dark, 0u) << what << ", white 1e" << exponent << ": lit pixels not burnt out";
    }
    if (none_burnt) {
      EXPECT_EQ(ref.image.data, open.image.data) << "white 1e" << exponent;
      EXPECT_EQ(gpu.data, gpu_open.data) << "GPU, white 1e" << exponent;
    }
    if (previous) {
      size_t darker = 0;
      for (size_t i = 0; i < ref.image.data.size(); ++i)
        darker += ref.image.data[i] < previous->data[i];
      EXPECT_EQ(darker, 0u) << "white 1e" << exponent << " is darker than 1e" << exponent + 20;
    }
    previous = ref.image;
  }
}

// A frame as large as 8K (8192 x 4320): the sums stay exact enough and nothing overflows.
TEST_F(ExtremeInputs, An8kFrame) {
  const tonemap::Image image = filled(8192, 4320, [](int x, int y, int) {
    return 0.001f * static_cast<float>(1 + (x ^ y) % 1000);
  });
  const tonemap::FrameResult ref = tonemap::tone_map(image, {});
  pipeline_->set_parameters({});
  const tonemap::ImageD gpu = pipeline_->process_linear(image, 0.0, true);
  expect_defined(gpu, "8K GPU", true);
  EXPECT_NEAR(pipeline_->last_statistics().log_average, ref.log_average, 1e-4 * ref.log_average);
}

// Alternating black and 1e6 frames, every frame: the adaptation state and the output stay
// defined, and the state never leaves the range of the targets.
TEST_F(ExtremeInputs, AlternatingBlackAndBrightFrames) {
  const tonemap::Image black = filled(32, 16, [](int, int, int) { return 0.0f; });
  const tonemap::Image bright = filled(32, 16, [](int, int, int) { return 1e6f; });
  pipeline_->set_parameters({});
  for (int f = 0; f < 200; ++f) {
    const tonemap::ImageD out = pipeline_->process_linear(f % 2 ? bright : black, 1.0 / 60, f == 0);
    expect_defined(out, "alternating frame " + std::to_string(f), true);
    const double key = pipeline_->last_statistics().key_luminance;
    ASSERT_TRUE(std::isfinite(key)) << f;
    EXPECT_GE(key, 1e-5 * 0.999) << f;
    EXPECT_LE(key, 1e6 * 1.001) << f;
  }
}

}  // namespace
