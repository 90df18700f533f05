// The settled-blocks stage on the GPU (gpu/settled_blocks.cpp, shaders/settled_blocks*), that
// is zones = auto: against fixed 8 zones of the same configuration, against the reference's
// settled blocks (reference/settled_blocks.cpp), on low-range, mixed and real frames, in each
// kind of context.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "scenes.hpp"
#include "test_support.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"
#include "tonemap/pipeline.hpp"

namespace {

using tonemap::gpu::blur_method_name;
using tonemap::gpu::BlurMethod;
using tonemap::gpu::GlApi;
using tonemap::gpu::HeadlessBackend;
using tonemap::gpu::Precision;

struct Context {
  const char* name;
  GlApi api;
  HeadlessBackend backend;
};

tonemap::ToneMapParams with_zones(const char* zones) {
  tonemap::ToneMapParams p;
  p.set_zones(zones);
  return p;
}

// Pixels whose 8-bit encodings are within one code in every channel.
double within_one_code(const tonemap::Image8& a, const tonemap::Image8& b) {
  size_t close = 0;
  for (size_t i = 0; i < a.pixels(); ++i) {
    bool ok = true;
    for (int c = 0; c < 3; ++c) ok = ok && std::abs(a.pixel(i)[c] - b.pixel(i)[c]) <= 1;
    close += ok;
  }
  return static_cast<double>(close) / static_cast<double>(a.pixels());
}

tonemap::Image real(const char* name) {
  return tonemap::read_image(test::data_path(std::string("hdr/") + name + ".exr"));
}

class GpuAuto : public ::testing::TestWithParam<Context> {
 protected:
  void SetUp() override {
    context_ = tonemap::gpu::HeadlessContext::create(GetParam().api, GetParam().backend);
    automatic_ = tonemap::gpu::Pipeline::create(context_->loader());
    fixed_ = tonemap::gpu::Pipeline::create(context_->loader());
  }

  void configure(BlurMethod blur) {
    automatic_->set_parameters(with_zones("auto"), {}, Precision::Fp16, blur);
    fixed_->set_parameters(with_zones("8"), {}, Precision::Fp16, blur);
  }

  bool es() const { return GetParam().api == GlApi::OpenGLES; }

  std::unique_ptr<tonemap::gpu::HeadlessContext> context_;
  std::unique_ptr<tonemap::gpu::Pipeline> automatic_, fixed_;
};

// Required: on the real images auto matches full 8 zones within 1/255 on >= 99.9 % of pixels,
// with either of the fast blurs.
TEST_P(GpuAuto, RealImagesMatchEightZones) {
  for (const BlurMethod blur : {BlurMethod::Pyramid, BlurMethod::Multiscale}) {
    configure(blur);
    for (const char* name : {"city", "forest", "interior", "studio", "sunrise"}) {
      const tonemap::Image image = real(name);
      const tonemap::Image8 a = automatic_->process_srgb8(image, 0, true);
      EXPECT_EQ(automatic_->last_statistics().zones_run, 8) << name;
      const tonemap::Image8 b = fixed_->process_srgb8(image, 0, true);
      EXPECT_GE(within_one_code(a, b), 0.999) << name << " " << blur_method_name(blur);
    }
  }
}

// Low-range frames: no scale runs and the result is the global operator's, byte for byte.
TEST_P(GpuAuto, LowRangeScenesRunTheGlobalOperatorOnly) {
  auto global = tonemap::gpu::Pipeline::create(context_->loader());
  global->set_parameters(with_zones("0"));
  for (const BlurMethod blur : {BlurMethod::Pyramid, BlurMethod::Multiscale}) {
    configure(blur);
    for (const auto& [name, image] : test::low_range_scenes(1024, 512)) {
      const std::string what = name + " " + blur_method_name(blur);
      const tonemap::Image8 a = automatic_->process_srgb8(image, 0, true);
      const tonemap::gpu::FrameStatistics s = automatic_->last_statistics();
      const tonemap::Image8 g = global->process_srgb8(image, 0, true);
      if (automatic_->conditional_rendering()) {
        EXPECT_EQ(s.zones_run, 0) << what;
        const int global_passes = global->last_statistics().passes;
        EXPECT_EQ(s.passes, global_passes + 2) << what << ": the block window and settle passes";
      }
      EXPECT_EQ(s.blocks, 128 * 64) << what;
      EXPECT_EQ(s.unsettled_blocks, es() ? -1 : 0) << what;
      EXPECT_EQ(a.data, g.data) << what;
    }
  }
}

// The settled blocks are the reference's, up to fp32 against double near the threshold.
TEST_P(GpuAuto, SettledBlocksAgreeWithTheReference) {
  if (es()) GTEST_SKIP() << "ES occlusion queries are boolean: no block count";
  configure(BlurMethod::Exact);
  auto scenes = test::mixed_scenes(512, 256);
  scenes.emplace_back("valleys", test::valleys(1024, 64));
  scenes.emplace_back("pits", test::pits(1024, 128));
  scenes.emplace_back("studio", real("studio"));
  for (const auto& [name, image] : scenes) {
    // The pyramid reaches further than the exact kernels: never fewer unsettled blocks.
    auto pyramid = tonemap::gpu::Pipeline::create(context_->loader());
    pyramid->set_parameters(with_zones("auto"), {}, Precision::Fp16, BlurMethod::Pyramid);
    pyramid->process_srgb8(image, 0, true);
    // A fresh pipeline: after a frame that needed every scale, the next checks only once
    // (and reports every scale), so each scene is its pipeline's first frame.
    automatic_ = tonemap::gpu::Pipeline::create(context_->loader());
    configure(BlurMethod::Exact);
    const tonemap::FrameResult ref = tonemap::tone_map(image, with_zones("auto"));
    automatic_->process_srgb8(image, 0, true);
    const tonemap::gpu::FrameStatistics s = automatic_->last_statistics();
    const long long ref_unsettled =
        static_cast<long long>(s.blocks) -
        static_cast<long long>(ref.settled_pixels / 64);  // interior blocks: 64 pixels each
    EXPECT_NEAR(static_cast<double>(s.unsettled_blocks), static_cast<double>(ref_unsettled),
                0.01 * static_cast<double>(s.blocks) + 2)
        << name;
    EXPECT_EQ(s.zones_run, ref.zones_run) << name;
    EXPECT_GE(pyramid->last_statistics().unsettled_blocks, s.unsettled_blocks) << name;
  }
}

// +Inf pixels in a dim frame scale past float: the global operator's limit is 1, as in the
// reference, and auto leaves such blocks to the local operator.
TEST_P(GpuAuto, InfinitePixelsInADimFrameStayWhite) {
  configure(BlurMethod::Pyramid);
  const auto scenes = test::mixed_scenes(1024, 512);
  const tonemap::Image& image = std::find_if(scenes.begin(), scenes.end(), [](const auto& s) {
                                  return s.first == "infinite";
                                })->second;
  for (Precision precision : {Precision::Fp16, Precision::Fp32}) {
    automatic_->set_parameters(with_zones("auto"), {}, precision, BlurMethod::Pyramid);
    fixed_->set_parameters(with_zones("8"), {}, precision, BlurMethod::Pyramid);
    const tonemap::Image8 a = automatic_->process_srgb8(image, 0, true);
    const tonemap::Image8 b = fixed_->process_srgb8(image, 0, true);
    EXPECT_EQ(a.pixel(512 * 1024 / 2 + 512)[0], 255);
    EXPECT_GE(within_one_code(a, b), 0.999);
    const tonemap::ImageD linear = automatic_->process_linear(image, 0, true);
    for (double v : linear.data) ASSERT_TRUE(std::isfinite(v));
  }
  auto global = tonemap::gpu::Pipeline::create(context_->loader());
  global->set_parameters(with_zones("0"));
  EXPECT_EQ(global->process_srgb8(image, 0, true).pixel(512 * 1024 / 2 + 512)[0], 255);
}

// Half checker, half flat: the flat half is settled and closed, so the checker half's early
// stop is the frame's, as in the reference.
TEST_P(GpuAuto, SettledPixelsDoNotKeepScalesRunning) {
  if (!automatic_->conditional_rendering()) GTEST_SKIP() << "every scale runs without it";
  configure(BlurMethod::Exact);
  const auto scenes = test::mixed_scenes(256, 128);
  const tonemap::Image& image = std::find_if(scenes.begin(), scenes.end(), [](const auto& s) {
                                  return s.first == "half checker";
                                })->second;
  automatic_->process_srgb8(image, 0, true);
  const int reference = tonemap::tone_map(image, with_zones("auto")).zones_run;
  EXPECT_LT(reference, 8);
  EXPECT_EQ(automatic_->last_statistics().zones_run, reference);
}

// A checkerboard settles within a few scales: auto stops there with the 8-zone result.
TEST_P(GpuAuto, StopsWhenNoPixelIsOpen) {
  configure(BlurMethod::Exact);
  const tonemap::Image checker = test::mixed_scenes(256, 128)[2].second;
  const tonemap::Image8 a = automatic_->process_srgb8(checker, 0, true);
  const int run = automatic_->last_statistics().zones_run;
  if (automatic_->conditional_rendering()) {
    EXPECT_EQ(run, tonemap::tone_map(checker, with_zones("auto")).zones_run);
    EXPECT_LT(run, 8);
  }
  EXPECT_EQ(a.data, fixed_->process_srgb8(checker, 0, true).data);
}

// Frames that switch between settled and not: after a settled frame, or one that needed
// every scale, the next one is checked once, not step by step; every frame still equals 8
// zones. A frame that can stop early is found again within eight frames.
TEST_P(GpuAuto, SequencesSwitchingBetweenSkipAndFullWork) {
  configure(BlurMethod::Pyramid);
  const tonemap::Image sky = test::low_range_scenes(1024, 512)[0].second;
  const tonemap::Image city = real("city");
  const tonemap::Image* frames[] = {&sky, &city, &city, &sky, &sky, &city};
  const int expected[] = {0, 8, 8, 0, 0, 8};
  for (int f = 0; f < 6; ++f) {
    const tonemap::Image8 a = automatic_->process_srgb8(*frames[f], 0, true);
    if (automatic_->conditional_rendering()) {
      EXPECT_EQ(automatic_->last_statistics().zones_run, expected[f]) << f;
    }
    EXPECT_GE(within_one_code(a, fixed_->process_srgb8(*frames[f], 0, true)), 0.999) << f;
  }
  if (!automatic_->conditional_rendering()) return;
  const tonemap::Image checker = test::mixed_scenes(1024, 512)[2].second;
  int first_early = -1;
  for (int f = 0; f < 10 && first_early < 0; ++f) {
    const tonemap::Image8 a = automatic_->process_srgb8(checker, 0, true);
    if (automatic_->last_statistics().zones_run < 8) first_early = f;
    ASSERT_EQ(a.data, fixed_->process_srgb8(checker, 0, true).data) << f;
  }
  EXPECT_GE(first_early, 0) << "the early stop was never looked for again";
  EXPECT_LE(first_early, 8);
}

INSTANTIATE_TEST_SUITE_P(
    Contexts, GpuAuto,
    ::testing::Values(Context{"EglGL", GlApi::OpenGL, HeadlessBackend::Egl},
                      Context{"EglGLES", GlApi::OpenGLES, HeadlessBackend::Egl},
                      Context{"OSMesaGL", GlApi::OpenGL, HeadlessBackend::OSMesa}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
