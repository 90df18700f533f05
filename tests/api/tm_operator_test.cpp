// tmSetOperator and its setters reach the pipeline: the result texture of a frame rendered
// into the library's float buffer is the CPU twin's (tonemap::OperatorFrames) for the same
// operator, parameters, samples and segments, and "reinhard" gives Reinhard's operator back.
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <vector>

#include "tonemap/encode.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/operator_frame.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/tm.h"

namespace {

constexpr int kWidth = 64, kHeight = 32;

// Four vertical bands of radiance 2^-6 .. 2^6 (exact in the fp16 buffer), as tonemap::Image
// (rows top-down) and drawn by scissored clears (GL rows bottom-up: the bands are columns, so
// the two agree).
const float kBands[4][3] = {
    {0.015625f, 0.0078125f, 0.03125f}, {0.25f, 0.5f, 0.125f}, {4.0f, 2.0f, 1.0f}, {64, 48, 32}};

tonemap::Image bands_image() {
  tonemap::Image image(kWidth, kHeight, 3, 0.0f);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = kBands[x / (kWidth / 4)][c];
    }
  }
  return image;
}

class TmOperator : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = tonemap::gpu::HeadlessContext::create();
    ASSERT_EQ(tmInit(reinterpret_cast<TMloader>(context_->loader()), kWidth, kHeight), TM_OK)
        << tmGetErrorMessage();
  }
  void TearDown() override {
    tmSetOperator("reinhard");
    tmShutdown();
  }

  // Draws the bands, tone-maps them twice (the first frame after a change of operator waits
  // for its own samples; the second uses the first's, the same frame) and reads the result.
  std::vector<unsigned char> compress_bands() {
    EXPECT_EQ(tmEnable(), TM_OK);
    glEnable(GL_SCISSOR_TEST);
    for (int b = 0; b < 4; ++b) {
      glScissor(b * kWidth / 4, 0, kWidth / 4, kHeight);
      glClearColor(kBands[b][0], kBands[b][1], kBands[b][2], 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
    }
    glDisable(GL_SCISSOR_TEST);
    EXPECT_EQ(tmDisable(), TM_OK);
    for (int frame = 0; frame < 2; ++frame)
      EXPECT_EQ(tmCompress(0.0), TM_OK) << tmGetErrorMessage();
    EXPECT_EQ(tmBind(0), TM_OK);
    GLint result = 0;
    glActiveTexture(GL_TEXTURE0);
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &result);
    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                           static_cast<GLuint>(result), 0);
    std::vector<unsigned char> pixels(static_cast<size_t>(kWidth) * kHeight * 4);
    glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    return pixels;
  }

  std::unique_ptr<tonemap::gpu::HeadlessContext> context_;
};

// The largest difference in codes between the texture (rows bottom-up) and `expected`.
int max_codes(const std::vector<unsigned char>& texture, const tonemap::Image8& expected) {
  int worst = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      for (int c = 0; c < 3; ++c) {
        const int got = texture[(static_cast<size_t>(kHeight - 1 - y) * kWidth + x) * 4 + c];
        worst = std::max(worst, std::abs(got - static_cast<int>(expected.at(x, y, c))));
      }
    }
  }
  return worst;
}

// The bands have four luminances, which the curve's knots take exactly: the GPU's float
// against the twin's double differs at a rounding boundary at most, one code (measured: 0).
TEST_F(TmOperator, CompressAppliesTheOperatorAndReinhardGivesItBack) {
  ASSERT_EQ(tmSetOperator("drago03"), TM_OK);
  ASSERT_EQ(tmSetOperatorParameter("drago03-bias", 0.6), TM_OK);
  ASSERT_EQ(tmSetSamples(512), TM_OK);
  ASSERT_EQ(tmSetSegments(8), TM_OK);
  ASSERT_EQ(tmSetSampling("downsample"), TM_OK);
  const std::vector<unsigned char> drago = compress_bands();
  tonemap::OperatorFrameOptions options;
  options.sampling.samples = 512;
  options.sampling.strategy = tonemap::sampling::Strategy::Downsample;
  options.segments = 8;
  tonemap::OperatorFrames twin(
      tonemap::operators::make_operator("drago03", {{"drago03-bias", 0.6}}), options);
  const tonemap::Image8 expected =
      tonemap::encode_srgb8(twin.process(bands_image(), 0.0, true).image);
  const int codes = max_codes(drago, expected);
  std::cout << "drago03 through tm*: result - CPU twin, largest " << codes << " codes\n";
  EXPECT_LE(codes, 1);
  const tonemap::Image8 reinhard =
      tonemap::encode_srgb8(tonemap::tone_map(bands_image(), tonemap::ToneMapParams{}).image);
  EXPECT_GE(max_codes(drago, reinhard), 10) << "drago03 looks like Reinhard's operator";

  ASSERT_EQ(tmSetOperator("reinhard"), TM_OK);
  EXPECT_LE(max_codes(compress_bands(), reinhard), 1);
}

// reinhard02 reads tmSetKey's key: a key set after the operator, between frames, reaches it
// (the pipeline's set_parameters starts the operator again for a new key).
TEST_F(TmOperator, Reinhard02FollowsTheKey) {
  ASSERT_EQ(tmSetOperator("reinhard02"), TM_OK);
  ASSERT_EQ(tmSetSamples(512), TM_OK);
  compress_bands();
  ASSERT_EQ(tmSetKey(0.5), TM_OK);
  const std::vector<unsigned char> keyed = compress_bands();
  ASSERT_EQ(tmSetKey(0.18), TM_OK);
  tonemap::OperatorFrameOptions options;
  options.sampling.samples = 512;
  tonemap::ToneMapParams params;
  params.key = 0.5;
  tonemap::OperatorFrames twin(tonemap::operators::make_operator("reinhard02", {}, params),
                               options);
  const tonemap::Image8 expected =
      tonemap::encode_srgb8(twin.process(bands_image(), 0.0, true).image);
  EXPECT_LE(max_codes(keyed, expected), 1);
}

}  // namespace
