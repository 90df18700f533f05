// The tm* C API (tonemap/tm.h) as an HDR-aware program uses it.
#include "tonemap/tm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>

#include <cmath>
#include <string>

#include "gl_state.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/pipeline.hpp"

namespace {

class TmApi : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = tonemap::gpu::HeadlessContext::create();
    // The settings are the thread's and outlive tmShutdown: each test starts from the defaults
    // (tm.h), as it would in a process of its own.
    tmSetKey(0.18);
    tmSetZones(0);
    tmSetEpsilon(0.05);
    tmSetPhi(8);
    tmSetSaturation(0.6);
    tmSetTau(0.1, 0.4);
    tmSetWhite(0);
    tmSetPrecision(0);
  }
  void TearDown() override { tmShutdown(); }
  TMloader loader() const { return reinterpret_cast<TMloader>(context_->loader()); }
  std::unique_ptr<tonemap::gpu::HeadlessContext> context_;
};

TEST_F(TmApi, ErrorsAreCodesWithMessages) {
  EXPECT_EQ(tmEnable(), TM_ERROR_NOT_INITIALISED);
  EXPECT_STREQ(tmGetErrorMessage(), "tmInit has not succeeded on this thread");
  EXPECT_EQ(tmInit(loader(), 0, 10), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetZones(9), TM_ERROR_INVALID_VALUE);
  EXPECT_NE(std::string(tmGetErrorMessage()).find("zones"), std::string::npos);
  EXPECT_EQ(tmGetZones(), 0);  // unchanged
  EXPECT_EQ(tmSetKey(NAN), TM_ERROR_INVALID_VALUE);
  ASSERT_EQ(tmInit(loader(), 64, 32), TM_OK) << tmGetErrorMessage();
  EXPECT_EQ(tmDisable(), TM_ERROR_INVALID_STATE);
  EXPECT_EQ(tmEnable(), TM_OK);
  EXPECT_EQ(tmEnable(), TM_ERROR_INVALID_STATE);
  EXPECT_EQ(tmDisable(), TM_OK);
  EXPECT_EQ(tmBind(-1), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmGetStatistics(nullptr), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_F(TmApi, DisableRestoresEveryPieceOfStateAndCompressLeavesItAlone) {
  ASSERT_EQ(tmInit(loader(), 96, 48), TM_OK) << tmGetErrorMessage();
  ASSERT_EQ(tmSetZones(4), TM_OK);
  gl_state::set_application_state();
  ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  const gl_state::Snapshot before = gl_state::snapshot();
  ASSERT_GE(gl_state::value_count(before), 100u);
  RecordProperty("values", static_cast<int>(gl_state::value_count(before)));
  ASSERT_EQ(tmEnable(), TM_OK);
  glClear(GL_COLOR_BUFFER_BIT);  // the program draws with its own state
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK) << tmGetErrorMessage();
  ASSERT_EQ(tmDisable(), TM_OK);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK) << tmGetErrorMessage();
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  const gl_state::Snapshot after = gl_state::snapshot();
  for (const auto& [name, value] : before) EXPECT_EQ(after.at(name), value) << name;
}

TEST_F(TmApi, CompressTonemapsWhatWasRendered) {
  ASSERT_EQ(tmInit(loader(), 32, 16), TM_OK) << tmGetErrorMessage();
  ASSERT_EQ(tmSetSaturation(1.0), TM_OK);
  ASSERT_EQ(tmEnable(), TM_OK);
  glClearColor(4.0f, 2.0f, 1.0f, 1.0f);  // HDR radiance, unclamped in the float buffer
  glClear(GL_COLOR_BUFFER_BIT);
  ASSERT_EQ(tmDisable(), TM_OK);
  ASSERT_EQ(tmCompress(0.0), TM_OK) << tmGetErrorMessage();
  ASSERT_EQ(tmCompress(0.0), TM_OK) << tmGetErrorMessage();  // statistics arrive a frame late
  TMstatistics stats;
  ASSERT_EQ(tmGetStatistics(&stats), TM_OK);
  const double lw = 0.2126 * 4 + 0.7152 * 2 + 0.0722;
  EXPECT_NEAR(stats.log_average, lw + 1e-5, 1e-5 * lw);  // the float buffer held the HDR value

  // The result texture, read through a framebuffer, is the reference's 8-bit encoding.
  ASSERT_EQ(tmBind(0), TM_OK);
  GLint result = 0;
  glActiveTexture(GL_TEXTURE0);
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &result);
  GLuint fbo;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                         static_cast<GLuint>(result), 0);
  unsigned char pixel[4];
  glReadPixels(5, 5, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, pixel);
  tonemap::ToneMapParams params;
  params.saturation = 1.0;
  const tonemap::Image image(4, 4, 3, 0.0f);
  tonemap::Image hdr = image;
  for (size_t i = 0; i < hdr.pixels(); ++i) {
    hdr.pixel(i)[0] = 4;
    hdr.pixel(i)[1] = 2;
    hdr.pixel(i)[2] = 1;
  }
  const tonemap::Image8 expected = tonemap::encode_srgb8(tonemap::tone_map(hdr, params).image);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(pixel[c], expected.data[c], 1) << c;
}

// Live GL objects of every kind the library makes, by probing names (Mesa hands out ever
// larger names, so a freed name is not reused and cannot reveal a leak by itself).
size_t live_objects() {
  // Up to the newest name of each kind and beyond: names run high when one process runs every
  // test (a fixed limit made objects made late in such a process invisible).
  GLuint newest[7] = {};
  glGenTextures(1, &newest[0]);
  glGenFramebuffers(1, &newest[1]);
  glGenRenderbuffers(1, &newest[2]);
  glGenVertexArrays(1, &newest[3]);
  glGenQueries(1, &newest[4]);
  glGenBuffers(1, &newest[5]);
  newest[6] = glCreateProgram();  // programs and shaders share one name space
  glDeleteTextures(1, &newest[0]);
  glDeleteFramebuffers(1, &newest[1]);
  glDeleteRenderbuffers(1, &newest[2]);
  glDeleteVertexArrays(1, &newest[3]);
  glDeleteQueries(1, &newest[4]);
  glDeleteBuffers(1, &newest[5]);
  glDeleteProgram(newest[6]);
  const GLuint limit = *std::max_element(std::begin(newest), std::end(newest)) + 1000;
  size_t n = 0;
  for (GLuint name = 1; name < limit; ++name) {
    n += glIsTexture(name) + glIsFramebuffer(name) + glIsRenderbuffer(name) + glIsProgram(name) +
         glIsShader(name) + glIsVertexArray(name) + glIsQuery(name) + glIsBuffer(name);
  }
  return n;
}

// An error the program left pending is still there for it after every tm* call.
TEST_F(TmApi, ThePendingErrorOfTheProgramSurvives) {
  glEnable(0x1234);  // GL_INVALID_ENUM, not read yet
  ASSERT_EQ(tmInit(loader(), 16, 16), TM_OK) << tmGetErrorMessage();
  ASSERT_EQ(tmEnable(), TM_OK);
  ASSERT_EQ(tmDisable(), TM_OK);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_INVALID_ENUM));
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

// Leave out what a frame does not need: with zones = 0 no local-operator program or buffer
// exists; they appear with zones > 0 and go again with zones = 0.
TEST_F(TmApi, TheLocalOperatorExistsOnlyWhileFramesUseIt) {
  ASSERT_EQ(tmInit(loader(), 64, 32), TM_OK) << tmGetErrorMessage();
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);  // both statistics buffers exist from here on
  const size_t global = live_objects();
  ASSERT_EQ(tmSetZones(8), TM_OK);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);
  const size_t local = live_objects();
  EXPECT_GE(local, global + 3 + 10 + 1)
      << "three programs, five targets (texture + framebuffer), a stencil renderbuffer";
  ASSERT_EQ(tmSetZones(0), TM_OK);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);
  EXPECT_EQ(live_objects(), global);
  tmShutdown();
}

// zones = auto adds its own: three programs, two block targets, the step texture and the
// occlusion queries; back to fixed zones they go.
TEST_F(TmApi, AutoZonesObjectsExistOnlyWhileFramesUseThem) {
  ASSERT_EQ(tmInit(loader(), 64, 32), TM_OK) << tmGetErrorMessage();
  ASSERT_EQ(tmSetZones(8), TM_OK);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);
  const size_t eight = live_objects();
  ASSERT_EQ(tmSetZones(TM_ZONES_AUTO), TM_OK);
  EXPECT_EQ(tmGetZones(), TM_ZONES_AUTO);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);
  EXPECT_GE(live_objects(), eight + 3 + 4 + 1 + 1);
  ASSERT_EQ(tmSetZones(8), TM_OK);
  ASSERT_EQ(tmCompress(1.0 / 60), TM_OK);
  EXPECT_EQ(live_objects(), eight);
  EXPECT_EQ(tmSetZones(-2), TM_ERROR_INVALID_VALUE);
  tmShutdown();
}

TEST_F(TmApi, InitAndShutdownDoNotLeakGlObjects) {
  // One full cycle first: Mesa keeps the last compute program it ran referenced (deleted, but
  // alive) until another runs or the context goes; the count must not grow from there.
  ASSERT_EQ(tmInit(loader(), 16, 16), TM_OK);
  ASSERT_EQ(tmCompress(0.0), TM_OK);
  const size_t while_initialised = live_objects();
  tmShutdown();
  const size_t before = live_objects();
  EXPECT_GT(while_initialised, before);  // the probe sees the library's objects
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(tmInit(loader(), 16 + i % 7, 16), TM_OK) << tmGetErrorMessage();
    ASSERT_EQ(tmSetZones(i % 3), TM_OK);
    ASSERT_EQ(tmCompress(0.0), TM_OK) << tmGetErrorMessage();
    tmShutdown();
  }
  EXPECT_EQ(live_objects(), before);
}

}  // namespace
