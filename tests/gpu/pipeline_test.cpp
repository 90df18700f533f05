// The pipeline as a whole (gpu/pipeline.cpp): a frame from the caller's texture into the
// caller's framebuffer equals the upload path, statistics arrive without a stall, stage
// read-backs say when there is nothing to read, and the contexts say what they cannot make.
#include <gtest/gtest.h>

#include <EGL/egl.h>
#include <GLES3/gl3.h>

#include <vector>

#include "gpu_test_support.hpp"
#include "test_support.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"

namespace {

TEST(GpuTexture, TextureInFramebufferOutEqualsTheUploadPath) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/sunrise.exr"));
  const gpu_test::TextureFrame frame = gpu_test::texture_frame(image);
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));

  for (const char* zones : {"0", "8", "auto"}) {
    tonemap::ToneMapParams params;
    params.set_zones(zones);
    pipeline->set_parameters(params);
    const tonemap::ImageD expected = pipeline->process_linear(image, 0.0, true);
    pipeline->process_texture(frame.input, image.width, image.height, 0.0, true, frame.framebuffer);
    std::vector<float> out(image.pixels() * 4);
    glBindFramebuffer(GL_FRAMEBUFFER, frame.framebuffer);
    glReadPixels(0, 0, image.width, image.height, GL_RGBA, GL_FLOAT, out.data());
    for (size_t i = 0; i < image.pixels(); ++i) {
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(out[4 * i + c], static_cast<float>(expected.pixel(i)[c])) << i;
    }
  }
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

}  // namespace

namespace {

// Statistics of a frame read from the caller's texture reach the CPU through fences, a frame
// or so late, never by waiting: after a few frames they are the frame's.
TEST(GpuTexture, StatisticsArriveWithoutWaiting) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  std::vector<float> rgba(64 * 32 * 4, 0.5f);
  GLuint texture, fbo, target;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 64, 32, 0, GL_RGBA, GL_FLOAT, rgba.data());
  glGenTextures(1, &target);
  glBindTexture(GL_TEXTURE_2D, target);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 64, 32, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target, 0);
  pipeline->set_parameters({});
  EXPECT_EQ(pipeline->last_statistics().log_average, 0.0) << "nothing has arrived yet";
  for (int frame = 0; frame < 4; ++frame) {
    pipeline->process_texture(texture, 64, 32, 1.0 / 60, frame == 0, fbo,
                              tonemap::gpu::Encoding::Srgb);
    glFinish();
  }
  EXPECT_NEAR(pipeline->last_statistics().log_average, 0.5 + 1e-5, 1e-6);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST(GpuStages, ReadBackBeforeAFrameSaysSo) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  EXPECT_THROW(pipeline->read_stage(tonemap::gpu::Stage::DisplayLuminance), tonemap::gpu::GpuError);
  pipeline->set_parameters({});
  pipeline->process_linear(tonemap::Image(8, 8, 3, 1.0f), 0.0, true);
  EXPECT_THROW(pipeline->read_stage(tonemap::gpu::Stage::LocalLuminance), tonemap::gpu::GpuError)
      << "no local-operator frame has run";
  EXPECT_EQ(pipeline->read_stage(tonemap::gpu::Stage::DisplayLuminance).pixels(), 64u);
}

TEST(HeadlessContext, OSMesaHasNoEsContextsAndSaysSo) {
  try {
    tonemap::gpu::HeadlessContext::create(tonemap::gpu::GlApi::OpenGLES,
                                          tonemap::gpu::HeadlessBackend::OSMesa);
    FAIL();
  } catch (const tonemap::gpu::GpuError& e) {
    EXPECT_STREQ(e.what(), "OSMesa has no OpenGL ES contexts; use EGL");
  }
}

}  // namespace
