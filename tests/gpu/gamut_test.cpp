// The gamut stage on the GPU (shaders/gamut.glsl in the display pass) against
// reference/gamut.cpp on the GPU's own input: the display pass's colour with gamut = clip (its
// linear output, not clamped) through fit_gamut in double equals its colour with gamut = scale
// or desaturate, within float's rounding of a division and a multiply-add (1e-6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gpu_test_support.hpp"
#include "tonemap/reference.hpp"

namespace {

class GpuGamut : public gpu_test::PipelineTest {
 protected:
  tonemap::ImageD run(const tonemap::Image& image, tonemap::Gamut gamut) {
    tonemap::ToneMapParams params;
    params.saturation = 1.0;  // the chromaticity kept: bright colours pass 1
    params.gamut = gamut;
    pipeline_->set_parameters(params, {}, tonemap::gpu::Precision::Fp32);
    return pipeline_->process_linear(image, 0.0, true);
  }
};

TEST_P(GpuGamut, ScaleAndDesaturateEqualTheReferenceOnTheRealImages) {
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    const tonemap::ImageD clip = run(image, tonemap::Gamut::Clip);
    for (tonemap::Gamut g : {tonemap::Gamut::Scale, tonemap::Gamut::Desaturate}) {
      const tonemap::ImageD gpu = run(image, g);
      size_t beyond = 0, fitted = 0;
      for (size_t i = 0; i < clip.pixels(); ++i) {
        double expected[3] = {clip.pixel(i)[0], clip.pixel(i)[1], clip.pixel(i)[2]};
        if (std::max({expected[0], expected[1], expected[2]}) > 1.0) ++fitted;
        tonemap::fit_gamut(expected, g);
        for (int c = 0; c < 3; ++c)
          if (!(std::abs(gpu.pixel(i)[c] - expected[c]) <= 1e-6 * expected[c] + 1e-7)) ++beyond;
      }
      EXPECT_EQ(beyond, 0u) << name << " " << tonemap::gamut_name(g);
      EXPECT_GT(fitted, 0u) << name << ": no colour out of range to test";
    }
  }
}

// A saturated red that colour recovery takes past 1: scaled, its channels keep their ratios
// in the 8-bit output too (to the codes' rounding); clipped, its green's share grows.
TEST_P(GpuGamut, SaturatedRedKeepsItsHueUnderScale) {
  tonemap::Image image(16, 16, 3, 0.01f);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      image.at(x, y, 0) = 40.0f, image.at(x, y, 1) = 4.0f, image.at(x, y, 2) = 0.4f;
    }
  const tonemap::ImageD clip = run(image, tonemap::Gamut::Clip);
  const tonemap::ImageD scale = run(image, tonemap::Gamut::Scale);
  const double* unclipped = clip.pixel(0);
  ASSERT_GT(unclipped[0], 1.0) << "the red passes 1";
  EXPECT_NEAR(scale.pixel(0)[0], 1.0, 1e-6);
  EXPECT_NEAR(scale.pixel(0)[1] / scale.pixel(0)[0], unclipped[1] / unclipped[0], 1e-6);
  EXPECT_NEAR(scale.pixel(0)[2] / scale.pixel(0)[0], unclipped[2] / unclipped[0], 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuGamut, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
