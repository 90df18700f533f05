// Running the pipeline in a context leaves the context's GL state as it was.
#include <gtest/gtest.h>

#include <EGL/egl.h>
#include <GLES3/gl3.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gl_state.hpp"
#include "test_support.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"

namespace {

using gl_state::set_application_state;
using gl_state::Snapshot;
using gl_state::snapshot;
using tonemap::gpu::GlApi;

class GpuState : public ::testing::TestWithParam<GlApi> {};

TEST_P(GpuState, ProcessingLeavesTheApplicationsStateAndNoError) {
  auto context = tonemap::gpu::HeadlessContext::create(GetParam());
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  set_application_state();
  ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  const Snapshot before = snapshot();
  ASSERT_GE(gl_state::value_count(before), 100u);
  ASSERT_NE(before.at("program")[0], 0);
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/studio.exr"));
  for (const char* zones : {"0", "8", "auto"}) {
    tonemap::ToneMapParams params;
    params.set_zones(zones);
    pipeline->set_parameters(params, {}, tonemap::gpu::Precision::Fp16,
                             tonemap::gpu::BlurMethod::Pyramid);
    pipeline->process_linear(image, 0.0, true);
    pipeline->process_srgb8(image, 0.01, false, true, 1);
  }
  pipeline->read_stage(tonemap::gpu::Stage::LocalLuminance);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  const Snapshot after = snapshot();
  for (const auto& [name, value] : before) EXPECT_EQ(after.at(name), value) << name;
}

INSTANTIATE_TEST_SUITE_P(Apis, GpuState, ::testing::Values(GlApi::OpenGL, GlApi::OpenGLES),
                         [](const auto& info) {
                           return info.param == GlApi::OpenGL ? "GL" : "GLES";
                         });

}  // namespace

namespace {

TEST(GpuTexture, TextureInFramebufferOutEqualsTheUploadPath) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/sunrise.exr"));
  std::vector<float> rgba(image.pixels() * 4, 1.0f);
  for (size_t i = 0; i < image.pixels(); ++i) {
    for (int c = 0; c < 3; ++c) rgba[4 * i + c] = image.pixel(i)[c];
  }
  GLuint textures[2], fbo;
  glGenTextures(2, textures);
  for (int t = 0; t < 2; ++t) {
    glBindTexture(GL_TEXTURE_2D, textures[t]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, image.width, image.height, 0, GL_RGBA, GL_FLOAT,
                 t == 0 ? rgba.data() : nullptr);
  }
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, textures[1], 0);
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));

  for (const char* zones : {"0", "8", "auto"}) {
    tonemap::ToneMapParams params;
    params.set_zones(zones);
    pipeline->set_parameters(params);
    const tonemap::ImageD expected = pipeline->process_linear(image, 0.0, true);
    pipeline->process_texture(textures[0], image.width, image.height, 0.0, true, fbo);
    std::vector<float> out(image.pixels() * 4);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glReadPixels(0, 0, image.width, image.height, GL_RGBA, GL_FLOAT, out.data());
    for (size_t i = 0; i < image.pixels(); ++i) {
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(out[4 * i + c], static_cast<float>(expected.pixel(i)[c])) << i;
    }
  }
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

}  // namespace
