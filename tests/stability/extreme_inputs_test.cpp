// Stiff and extreme inputs (docs/stability.md): every case through the double-precision
// reference, the fast CPU path (hdrtm map's default; global, 8 zones and auto) and the GPU
// pipeline (fp16 and fp32, global and 8 zones, exact and pyramid blur).
// Whatever comes in, what comes out is defined: finite, non-negative linear values, display
// values in [0, 1], and a global operator whose output luminance stays below 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "tonemap/adaptation.hpp"
#include "tonemap/cpu.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"
#include "tonemap/operator_frame.hpp"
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

// The fast CPU path on a copy of `image` (it maps in place), its output widened to double.
tonemap::ImageD fast_cpu(const tonemap::Image& image, const tonemap::ToneMapParams& params,
                         tonemap::FrameResult* result = nullptr,
                         const tonemap::KeyLuminance& key = {}) {
  tonemap::Image out = image;
  const tonemap::FrameResult r = tonemap::cpu::tone_map(out, params, key);
  if (result) *result = r;
  return tonemap::convert_raster<double>(out);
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
    {"fp16 8 zones multiscale", 8, tonemap::gpu::Precision::Fp16,
     tonemap::gpu::BlurMethod::Multiscale},
    {"fp32 8 zones multiscale", 8, tonemap::gpu::Precision::Fp32,
     tonemap::gpu::BlurMethod::Multiscale},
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

TEST_F(ExtremeInputs, ReferenceFastCpuAndGpuOutputsAreDefinedForEveryCase) {
  for (const Case& k : cases()) {
    const tonemap::Image image = k.make();
    for (const char* zones : {"0", "8", "auto"}) {
      tonemap::ToneMapParams params;
      params.set_zones(zones);
      const bool global = params.zones == 0;
      const tonemap::FrameResult ref = tonemap::tone_map(image, params);
      expect_defined(ref.image, k.name + " reference zones " + zones, global);
      EXPECT_TRUE(std::isfinite(ref.log_average) && ref.log_average > 0) << k.name;
      tonemap::FrameResult fast;
      expect_defined(fast_cpu(image, params, &fast), k.name + " fast CPU zones " + zones, global);
      EXPECT_TRUE(std::isfinite(fast.log_average) && fast.log_average > 0) << k.name;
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

// The first table of docs/stability.md, "input | what it becomes": its rows' first cells.
std::vector<std::string> documented_inputs() {
  std::ifstream doc(test::data_path("../../docs/stability.md"));
  std::vector<std::string> inputs;
  std::string line;
  bool in_table = false;
  while (std::getline(doc, line)) {
    if (line == "| input | what it becomes |") {
      in_table = true;
    } else if (in_table && line.rfind("| ---", 0) == 0) {
      continue;
    } else if (in_table && line.rfind("| ", 0) == 0) {
      inputs.push_back(line.substr(2, line.find(" |", 2) - 2));
    } else if (in_table) {
      break;
    }
  }
  return inputs;
}

// Every row of docs/stability.md's table, asserted as it says, on the reference, the fast CPU
// path (global and 8 zones) and the GPU (fp16 and fp32, global and 8 zones); a row without a
// check here, or a check without its row, fails: the table and the test cannot drift apart.
TEST_F(ExtremeInputs, DocumentedMappings) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float largest = std::numeric_limits<float>::max();
  const double delta = tonemap::ToneMapParams{}.delta;
  tonemap::ToneMapParams eight_zones;
  eight_zones.zones = 8;
  // The reference, the fast CPU path and the GPU configurations, on one frame.
  auto every_path = [&](const tonemap::Image& image,
                        const std::function<void(const tonemap::ImageD&, const char*)>& check) {
    check(tonemap::tone_map(image, {}).image, "reference");
    check(fast_cpu(image, {}), "fast CPU global");
    check(fast_cpu(image, eight_zones), "fast CPU 8 zones");
    for (const Config& config : kConfigs) {
      tonemap::ToneMapParams params;
      params.zones = config.zones;
      pipeline_->set_parameters(params, {}, config.precision, config.blur);
      check(pipeline_->process_linear(image, 0.0, true), config.name);
    }
  };
  auto encoded = [](const tonemap::ImageD& out, int x, int y) {
    return std::array<int, 3>{
        static_cast<int>(std::lround(255 * tonemap::srgb_encode(out.at(x, y, 0)))),
        static_cast<int>(std::lround(255 * tonemap::srgb_encode(out.at(x, y, 1)))),
        static_cast<int>(std::lround(255 * tonemap::srgb_encode(out.at(x, y, 2))))};
  };
  const std::map<std::string, std::function<void()>> checks = {
      {"all black",
       [&] {
         const tonemap::Image black = filled(8, 8, [](int, int, int) { return 0.0f; });
         EXPECT_NEAR(tonemap::tone_map(black, {}).log_average, delta, 1e-15 * delta);  // exp(log)
         pipeline_->set_parameters({});
         pipeline_->process_linear(black, 0.0, true);
         // fp32 log and exp (GLSL: 3 ulps for log, 3 + 2 |x| ulps for exp, here of
         // |log delta| = 11.5, 2^-20 an ulp) through the reduction and the adaptation state:
         // 8.3e-6 relative measured on llvmpipe.
         EXPECT_NEAR(pipeline_->last_statistics().log_average, delta, 2e-5 * delta);
         every_path(black, [](const tonemap::ImageD& out, const char* what) {
           for (double v : out.data) ASSERT_EQ(v, 0.0) << what;
         });
       }},
      {"NaN sample",
       [&] {
         EXPECT_EQ(tonemap::sanitize_sample(nan), 0.0);
         tonemap::Image image = filled(8, 8, [](int, int, int) { return 1.0f; });
         image.at(3, 3, 0) = image.at(3, 3, 1) = image.at(3, 3, 2) = nan;  // a NaN pixel
         image.at(5, 2, 0) = nan;                                          // a NaN red
         EXPECT_EQ(tonemap::tone_map(image, {}).sanitized.nan, 4u);
         tonemap::FrameResult fast;
         fast_cpu(image, eight_zones, &fast);
         EXPECT_EQ(fast.sanitized.nan, 4u);
         pipeline_->set_parameters({});
         pipeline_->process_linear(image, 0.0, true);
         EXPECT_EQ(pipeline_->last_statistics().sanitized.nan, 4u);
         every_path(image, [](const tonemap::ImageD& out, const char* what) {
           for (int c = 0; c < 3; ++c) EXPECT_EQ(out.at(3, 3, c), 0.0) << what;
           EXPECT_EQ(out.at(5, 2, 0), 0.0) << what;
           EXPECT_GT(out.at(5, 2, 1), 0.0) << what;
         });
       }},
      {"+Inf sample",
       [&] {
         EXPECT_EQ(tonemap::sanitize_sample(inf), largest);
         tonemap::Image image = filled(8, 8, [](int, int, int) { return 0.5f; });
         image.at(2, 6, 0) = image.at(2, 6, 1) = image.at(2, 6, 2) = inf;
         EXPECT_EQ(tonemap::tone_map(image, {}).sanitized.positive_infinity, 3u);
         tonemap::FrameResult fast;
         fast_cpu(image, eight_zones, &fast);
         EXPECT_EQ(fast.sanitized.positive_infinity, 3u);
         every_path(image, [&](const tonemap::ImageD& out, const char* what) {
           EXPECT_EQ(encoded(out, 2, 6), (std::array<int, 3>{255, 255, 255})) << what;
         });
       }},
      {"−Inf, negative sample",
       [&] {
         EXPECT_EQ(tonemap::sanitize_sample(-inf), 0.0);
         EXPECT_EQ(tonemap::sanitize_sample(-3.0f), 0.0);
         tonemap::Image image = filled(8, 8, [](int, int, int) { return 0.5f; });
         image.at(1, 1, 0) = -inf;
         image.at(4, 4, 2) = -3.0f;
         const tonemap::FrameResult ref = tonemap::tone_map(image, {});
         EXPECT_EQ(ref.sanitized.negative_infinity, 1u);
         EXPECT_EQ(ref.sanitized.negative, 1u);
         tonemap::FrameResult fast;
         fast_cpu(image, eight_zones, &fast);
         EXPECT_EQ(fast.sanitized.negative_infinity, 1u);
         EXPECT_EQ(fast.sanitized.negative, 1u);
         every_path(image, [](const tonemap::ImageD& out, const char* what) {
           EXPECT_EQ(out.at(1, 1, 0), 0.0) << what;
           EXPECT_EQ(out.at(4, 4, 2), 0.0) << what;
         });
       }},
      {"denormals",
       [&] {
         const float denormal = std::numeric_limits<float>::denorm_min() * 1000.0f;
         EXPECT_EQ(tonemap::sanitize_sample(denormal), static_cast<double>(denormal));
         const tonemap::Image image =
             filled(8, 8, [=](int x, int, int) { return x % 2 ? denormal : 0.1f; });
         for (const auto& [out, what] :
              {std::pair{tonemap::tone_map(image, {}).image, "reference"},
               std::pair{fast_cpu(image, {}), "fast CPU global"},
               std::pair{fast_cpu(image, eight_zones), "fast CPU 8 zones"}}) {
           EXPECT_GT(out.at(1, 0, 0), 0.0) << what;  // tiny, not flushed
           EXPECT_LT(out.at(1, 0, 0), 1e-30) << what;
         }
       }},
      {"one 1e30 pixel in a dim image",
       [&] {
         const tonemap::Image dim = filled(64, 48, [](int, int, int) { return 0.01f; });
         tonemap::Image spike = dim;
         for (int c = 0; c < 3; ++c) spike.at(20, 30, c) = 1e30f;
         // One pixel of 3072 moves the mean of the logs by log((Lspike + d) / (Ldim + d)) / 3072;
         // each compensated average is good to an ulp or two.
         const double l_spike = tonemap::rec709_luminance(1e30f, 1e30f, 1e30f);
         const double l_dim = tonemap::rec709_luminance(0.01f, 0.01f, 0.01f);
         const double moved =
             tonemap::tone_map(spike, {}).log_average / tonemap::tone_map(dim, {}).log_average;
         EXPECT_NEAR(moved, std::exp(std::log((l_spike + delta) / (l_dim + delta)) / 3072), 1e-14);
         every_path(spike, [&](const tonemap::ImageD& out, const char* what) {
           EXPECT_EQ(encoded(out, 20, 30), (std::array<int, 3>{255, 255, 255})) << what;
         });
       }},
      {"values above fp16's 65504",
       [&] {
         // A spike beyond fp16 in a frame of ones: fp16 storage clamps L to 65504 for the
         // blurs and the final ratio alike, so the fp16 local operator stays within its own
         // rounding of fp32's instead of running away (1e26 before the fix).
         tonemap::Image image = filled(64, 48, [](int, int, int) { return 1.0f; });
         for (int c = 0; c < 3; ++c) image.at(30, 20, c) = 1e9f;
         tonemap::ToneMapParams params;
         params.zones = 8;
         pipeline_->set_parameters(params, {}, tonemap::gpu::Precision::Fp32);
         const tonemap::ImageD fp32 = pipeline_->process_linear(image, 0.0, true);
         pipeline_->set_parameters(params, {}, tonemap::gpu::Precision::Fp16);
         const tonemap::ImageD fp16 = pipeline_->process_linear(image, 0.0, true);
         for (size_t i = 0; i < fp16.data.size(); ++i) {
           ASSERT_TRUE(std::isfinite(fp16.data[i])) << i;
           ASSERT_LE(fp16.data[i], 100.0) << i;
         }
         EXPECT_EQ(encoded(fp16, 30, 20), encoded(fp32, 30, 20));
       }},
      {"1×1, 1×N, N×1",
       [&] {
         for (const auto& [w, h] : {std::pair{1, 1}, std::pair{1, 257}, std::pair{257, 1}}) {
           const tonemap::Image image = filled(w, h, [](int, int, int) { return 3.0f; });
           // Constant c: L = a c / (c + delta), Ld = L / (1 + L) everywhere; the GPU's fp16
           // storage rounds L and V by 2^-11 each at most; the fast path is within its
           // pipeline bound, 2^-20 + 64 u (tests/cpu/pipeline_test.cpp).
           const double l = 0.18 * 3.0 / (3.0 + delta), ld = l / (1 + l);
           every_path(image, [&](const tonemap::ImageD& out, const char* what) {
             const std::string path = what;
             const double tolerance = (path == "reference"              ? 1e-15
                                       : path.rfind("fast CPU", 0) == 0 ? 0x1p-20 + 64 * 0x1p-24
                                                                        : 0x1p-10) *
                                      ld;
             for (double v : out.data)
               ASSERT_NEAR(v, ld, tolerance) << what << " " << w << "x" << h;
           });
         }
       }},
      {"8192×4320",
       [&] {
         const tonemap::Image image = filled(8192, 4320, [](int x, int y, int) {
           return 0.001f * static_cast<float>(1 + (x ^ y) % 1000);
         });
         const tonemap::FrameResult ref = tonemap::tone_map(image, {});
         // The fast path's log-average: within 3e-7 (tests/cpu/luminance_test.cpp).
         tonemap::FrameResult fast;
         expect_defined(fast_cpu(image, {}, &fast), "8K fast CPU", true);
         EXPECT_NEAR(fast.log_average, ref.log_average, 3e-7 * ref.log_average);
         pipeline_->set_parameters({});
         const tonemap::ImageD gpu = pipeline_->process_linear(image, 0.0, true);
         expect_defined(gpu, "8K GPU", true);
         EXPECT_NEAR(pipeline_->last_statistics().log_average, ref.log_average,
                     1e-4 * ref.log_average);
       }},
      {"constant image",
       [&] {
         const tonemap::Image image = filled(64, 48, [](int, int, int) { return 5.0f; });
         EXPECT_NEAR(tonemap::tone_map(image, {}).log_average, 5.0 + delta, 1e-14);
         every_path(image, [](const tonemap::ImageD& out, const char* what) {
           for (double v : out.data) ASSERT_EQ(v, out.data[0]) << what;
         });
       }},
      {"ramp over 12 orders of magnitude, 1e-6/1e6 checkerboard",
       [&] {
         tonemap::ToneMapParams params;
         params.zones = 8;
         for (const Case& k : cases()) {
           if (k.name != "ramp_over_12_orders" && k.name != "checkerboard_1e-6_1e6") continue;
           const tonemap::Image image = k.make();
           const tonemap::FrameResult ref = tonemap::tone_map(image, params);
           expect_defined(ref.image, k.name, false);
           // The ramp grows 2.3 % a pixel: a blur of it is L times 1 + (k sigma)^2 / 2 at
           // most 1.2 % for the largest scale, below epsilon = 5 % at every scale, so every
           // pixel takes the largest; the checkerboard's first two scales already differ.
           const int zone = k.name == "ramp_over_12_orders" ? 7 : 0;
           EXPECT_EQ(ref.zone_counts[zone], image.pixels()) << k.name;
           tonemap::FrameResult fast;
           expect_defined(fast_cpu(image, params, &fast), k.name + " fast CPU", false);
           EXPECT_EQ(fast.zone_counts[zone], image.pixels()) << k.name << " fast CPU";
         }
       }},
  };
  const std::vector<std::string> rows = documented_inputs();
  EXPECT_EQ(rows.size(), checks.size());
  for (const std::string& row : rows) {
    SCOPED_TRACE("docs/stability.md row '" + row + "'");
    const auto check = checks.find(row);
    ASSERT_NE(check, checks.end()) << "a documented row without its check";
    check->second();
  }
  for (const auto& [row, check] : checks)
    EXPECT_NE(std::find(rows.begin(), rows.end(), row), rows.end()) << row << ": not in the doc";
}

// White points from 1e-300 to 1e300 on a real image, through the reference, the fast CPU path
// and the GPU: every
// output sample is a finite float (a burnt-out Ld of the largest float times a colour factor
// above 1 was +Inf, and a white below float's range reached the GPU as 0, no burn-out at
// all). Smaller whites burn out more (Eq. 4 is decreasing in the white point), whites far
// below every L burn out every lit pixel, whites far above every L change nothing.
TEST_F(ExtremeInputs, EveryWhitePointFrom1e300To1e300) {
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/studio.exr"));
  tonemap::ToneMapParams params;
  const tonemap::FrameResult open = tonemap::tone_map(image, params);  // white = inf
  const tonemap::ImageD fast_open = fast_cpu(image, params);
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
    const tonemap::ImageD fast = fast_cpu(image, params);
    // Ld = L (1 + L / W^2) / (1 + L) >= L^2 / (W^2 (1 + L)), above 1 for every lit pixel when
    // W^2 < L_min^2 / (1 + L_min) (the float limit: W < 1e-19 arrives as W^2 = 0); the largest
    // channel is at least Ld (its C / Lw is at least 1).
    const bool all_burnt = white * white < l_min * l_min / (1 + l_min) && white < 1e-19;
    // (L / W) / W below 2^-53 leaves 1 + it = 1: Eq. 3 exactly, in double and in float.
    const bool none_burnt = l_max / white / white < 0x1p-60 && white > 1e30;
    for (const auto* out : {&ref.image, &fast, &gpu}) {
      const char* what = out == &gpu ? "GPU" : out == &fast ? "fast CPU" : "reference";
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
      EXPECT_EQ(fast.data, fast_open.data) << "fast CPU, white 1e" << exponent;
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

// Alternating black and 1e6 frames, every frame, on the GPU and the fast CPU path (with
// tonemap::Adaptation, as hdrtm map runs a sequence): the adaptation state and the output stay
// defined, and the state never leaves the range of the targets.
TEST_F(ExtremeInputs, AlternatingBlackAndBrightFrames) {
  const tonemap::Image black = filled(32, 16, [](int, int, int) { return 0.0f; });
  const tonemap::Image bright = filled(32, 16, [](int, int, int) { return 1e6f; });
  pipeline_->set_parameters({});
  tonemap::Adaptation adaptation;
  for (int f = 0; f < 200; ++f) {
    const tonemap::Image& frame = f % 2 ? bright : black;
    const tonemap::ImageD out = pipeline_->process_linear(frame, 1.0 / 60, f == 0);
    expect_defined(out, "alternating frame " + std::to_string(f), true);
    tonemap::FrameResult fast;
    expect_defined(
        fast_cpu(frame, {}, &fast, [&](double l) { return adaptation.update(l, 1.0 / 60); }),
        "fast CPU alternating frame " + std::to_string(f), true);
    for (double key : {pipeline_->last_statistics().key_luminance, fast.key_luminance}) {
      ASSERT_TRUE(std::isfinite(key)) << f;
      EXPECT_GE(key, 1e-5 * 0.999) << f;
      EXPECT_LE(key, 1e6 * 1.001) << f;
    }
  }
}

// Every extreme input through every global operator of tonemap/operators.hpp, exact and by
// each sampling strategy: the linear output is finite and non-negative, and the display
// luminance within [0, 1] for every operator bounded by its definition (tumblin99's power law
// is not: it burns out without limit, and stays finite).
TEST(ExtremeInputsOperators, EveryOperatorExactAndSampledIsDefinedForEveryCase) {
  namespace sp = tonemap::sampling;
  for (const Case& k : cases()) {
    const tonemap::Image image = k.make();
    for (const auto& info : tonemap::operators::operator_list()) {
      for (sp::Strategy s : {sp::Strategy::Exact, sp::Strategy::Halton, sp::Strategy::Downsample,
                             sp::Strategy::Random}) {
        tonemap::OperatorFrameOptions options;
        options.sampling.strategy = s;
        options.sampling.samples = 256;
        tonemap::OperatorFrames frames(tonemap::operators::make_operator(info.name, {}), options);
        const tonemap::OperatorFrame f = frames.process(image, 1.0 / 30, true);
        const std::string what =
            k.name + " " + std::string(info.name) + " " + std::string(sp::strategy_name(s));
        size_t bad = 0, above = 0;
        for (double v : f.image.data) bad += !(std::isfinite(v) && v >= 0.0);
        for (double ld : f.display.data) {
          bad += !(std::isfinite(ld) && ld >= 0.0);
          above += info.name != "tumblin99" && ld > 1.0 + 1e-12;
        }
        EXPECT_EQ(bad, 0u) << what;
        EXPECT_EQ(above, 0u) << what;
      }
    }
  }
}

// pattanaik00 on alternating black and 1e6 frames, sampled with temporal reuse, for time steps
// from 1e-6 to 1e6 times its fastest constant (80 ms): every frame defined and in [0, 1].
TEST(ExtremeInputsOperators, TimeDependentOperatorIsStableForEveryStep) {
  const tonemap::Image black = filled(32, 16, [](int, int, int) { return 0.0f; });
  const tonemap::Image bright = filled(32, 16, [](int, int, int) { return 1e6f; });
  for (double ratio = 1e-6; ratio <= 1e6; ratio *= 100.0) {
    tonemap::OperatorFrameOptions options;
    options.sampling.samples = 256;
    tonemap::OperatorFrames frames(tonemap::operators::make_operator("pattanaik00", {}), options);
    for (int f = 0; f < 40; ++f) {
      const tonemap::OperatorFrame out =
          frames.process(f % 2 ? bright : black, 0.080 * ratio, f == 0);
      for (double ld : out.display.data) {
        ASSERT_TRUE(std::isfinite(ld) && ld >= 0.0 && ld <= 1.0) << ratio << " frame " << f;
      }
      for (double v : out.image.data) ASSERT_TRUE(std::isfinite(v) && v >= 0.0) << ratio;
    }
  }
}

}  // namespace
