// What the GPU stage tests share: the contexts they run in, the real images, and the units
// their bounds are derived in (float and half rounding; docs/gpu.md, "Accuracy").
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "tonemap/gpu.hpp"
#include "tonemap/raster.hpp"

namespace gpu_test {

// Unit roundoff of float and half (round to nearest): a stored or computed value is within
// this relative distance of the exact one.
inline constexpr double kFloatRounding = 0x1p-24;
inline constexpr double kHalfRounding = 0x1p-11;
// GLSL's log2 and log are exact to an absolute 2^-21 on [0.5, 2] (GLSL 4.60 §4.7.1, ES 3.00
// §4.5.1), 3 ULP elsewhere; exp2 and exp to (3 + 2|x|) ULP; pow inherits exp2(y log2 x).
inline constexpr double kLogAbsolute = 0x1p-21;

struct Backend {
  tonemap::gpu::GlApi api;
  tonemap::gpu::HeadlessBackend headless;
  const char* name;
};

// EGL with OpenGL 3.3+ and with OpenGL ES 3, and OSMesa: the three ways a pipeline is made.
inline const Backend kBackends[] = {
    {tonemap::gpu::GlApi::OpenGL, tonemap::gpu::HeadlessBackend::Egl, "EglGL"},
    {tonemap::gpu::GlApi::OpenGLES, tonemap::gpu::HeadlessBackend::Egl, "EglGLES"},
    {tonemap::gpu::GlApi::OpenGL, tonemap::gpu::HeadlessBackend::OSMesa, "OSMesaGL"}};

inline std::string backend_name(const ::testing::TestParamInfo<Backend>& info) {
  return info.param.name;
}

// A pipeline in a fresh headless context of each backend.
class PipelineTest : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    context_ = tonemap::gpu::HeadlessContext::create(GetParam().api, GetParam().headless);
    pipeline_ = tonemap::gpu::Pipeline::create(context_->loader());
  }
  bool es() const { return GetParam().api == tonemap::gpu::GlApi::OpenGLES; }
  std::unique_ptr<tonemap::gpu::HeadlessContext> context_;
  std::unique_ptr<tonemap::gpu::Pipeline> pipeline_;
};

inline const char* const kRealImages[] = {"city", "forest", "interior", "studio", "sunrise"};
tonemap::Image real_image(const std::string& name);

// 1e-5 .. 1e5 along x, coloured, varying along y; with `bad`, a NaN, a +Inf, a -Inf and a
// negative sample in row 3.
tonemap::Image ten_orders_ramp(int width, int height, bool bad);

// The largest |test - reference| / reference over the pixels where reference > floor (and
// the pixel it is at, for messages).
struct WorstPixel {
  double relative = 0;
  size_t pixel = 0;
};
WorstPixel max_relative_error(const tonemap::Plane& reference, const tonemap::Plane& test,
                              double floor = 0);
// The largest |test - reference| / (relative * reference + absolute): at most 1 when every
// pixel is within the bound.
WorstPixel max_error_over_bound(const tonemap::Plane& reference, const tonemap::Plane& test,
                                double relative, double absolute);

// Half's subnormals are 2^-24 apart: a store below 2^-14 rounds by up to 2^-25 absolute.
inline constexpr double kHalfSubnormalRounding = 0x1p-25;

// A bound on the GPU's blur of zone `zone` of the stored L (gaussian_test.cpp derives it):
// relative, and absolute for fp16's subnormals (two stores).
double blur_relative_bound(int zone, tonemap::gpu::Precision precision);
inline double blur_absolute_bound(tonemap::gpu::Precision precision) {
  return precision == tonemap::gpu::Precision::Fp16 ? 2 * kHalfSubnormalRounding : 0;
}

}  // namespace gpu_test

namespace gpu_test {

// A bound on |ln(GPU log-average) - ln(reference)| for `image` (derived in
// log_average_test.cpp): each term log(delta + Lw) at its worst (log's absolute 2^-21 or
// 3 ULP, the rounding of Lw and of the sum), and the sum's own rounding as float emulation of
// the GPU's orders gives it, with three standard deviations of independent roundings besides.
double log_average_bound(const tonemap::Image& image, double delta = 1e-5);

}  // namespace gpu_test

namespace gpu_test {

// A relative bound on the GPU's colour recovery (color_recovery.glsl) of channel `c` of a
// pixel of luminance `lw`, beyond the error of Ld itself: C / Lw off by Lw's rounding and the
// division, pow as exp2(s log2 r) with log2's error (2^-21 absolute on [0.5, 2], 3 ULP
// elsewhere) and exp2's (3 + 2|y|) ULP, and the product with Ld. A ratio below float's normal
// range may give anything from 0 to what the smallest normal ratio gives.
double color_recovery_bound(double c, double lw, double saturation);

// The number of samples of `test` off `reference` by more than bound(pixel, channel) times
// the reference plus float's smallest normal (below it GPUs may flush to zero), exactly
// equal where the reference is 0; the first few are printed.
size_t samples_beyond(const tonemap::ImageD& reference, const tonemap::ImageD& test,
                      const std::function<double(size_t pixel, int channel)>& bound,
                      const std::string& what);

}  // namespace gpu_test

namespace gpu_test {

// `image` in an RGBA32F texture (alpha 1), and an RGBA32F target of its size behind a
// framebuffer: a caller's frame for Pipeline::process_texture, made with the global GL
// functions in the current (EGL) context.
struct TextureFrame {
  unsigned input = 0, output = 0, framebuffer = 0;
  // The output's channel `channel` read back.
  tonemap::Plane read(int width, int height, int channel) const;
};
TextureFrame texture_frame(const tonemap::Image& image);

}  // namespace gpu_test
