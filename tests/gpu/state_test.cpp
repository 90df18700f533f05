// Running the pipeline in a context leaves the context's GL state as it was.
#include <gtest/gtest.h>

#include <EGL/egl.h>
#include <GLES3/gl3.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"

namespace {

using tonemap::gpu::GlApi;
using Snapshot = std::map<std::string, std::vector<GLint>>;

// The state an application could have set and the pipeline's passes touch or might touch.
Snapshot snapshot() {
  Snapshot s;
  auto ints = [&](const char* name, GLenum e, int n) {
    std::vector<GLint> v(n);
    glGetIntegerv(e, v.data());
    s[name] = v;
  };
  ints("program", GL_CURRENT_PROGRAM, 1);
  ints("vao", GL_VERTEX_ARRAY_BINDING, 1);
  ints("draw fbo", GL_DRAW_FRAMEBUFFER_BINDING, 1);
  ints("read fbo", GL_READ_FRAMEBUFFER_BINDING, 1);
  ints("active texture", GL_ACTIVE_TEXTURE, 1);
  ints("viewport", GL_VIEWPORT, 4);
  ints("scissor box", GL_SCISSOR_BOX, 4);
  ints("pack buffer", GL_PIXEL_PACK_BUFFER_BINDING, 1);
  ints("unpack buffer", GL_PIXEL_UNPACK_BUFFER_BINDING, 1);
  ints("array buffer", GL_ARRAY_BUFFER_BINDING, 1);
  ints("renderbuffer", GL_RENDERBUFFER_BINDING, 1);
  for (GLenum e :
       {GL_PACK_ALIGNMENT, GL_UNPACK_ALIGNMENT, GL_PACK_ROW_LENGTH, GL_UNPACK_ROW_LENGTH,
        GL_PACK_SKIP_ROWS, GL_PACK_SKIP_PIXELS, GL_UNPACK_SKIP_ROWS, GL_UNPACK_SKIP_PIXELS,
        GL_BLEND_SRC_RGB, GL_BLEND_DST_RGB, GL_BLEND_EQUATION_RGB, GL_DEPTH_FUNC, GL_CULL_FACE_MODE,
        GL_FRONT_FACE, GL_STENCIL_FUNC, GL_STENCIL_REF, GL_STENCIL_WRITEMASK}) {
    ints(("enum " + std::to_string(e)).c_str(), e, 1);
  }
  ints("color clear", GL_COLOR_CLEAR_VALUE, 4);
  GLboolean mask[4];
  glGetBooleanv(GL_COLOR_WRITEMASK, mask);
  s["color mask"] = {mask[0], mask[1], mask[2], mask[3]};
  for (GLenum cap : {GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST, GL_CULL_FACE,
                     GL_RASTERIZER_DISCARD, GL_POLYGON_OFFSET_FILL, GL_SAMPLE_ALPHA_TO_COVERAGE,
                     GL_SAMPLE_COVERAGE, GL_DITHER}) {
    s["enabled " + std::to_string(cap)] = {glIsEnabled(cap)};
  }
  GLint active = 0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  for (int u = 0; u < 6; ++u) {
    glActiveTexture(GL_TEXTURE0 + u);
    ints(("texture unit " + std::to_string(u)).c_str(), GL_TEXTURE_BINDING_2D, 1);
    ints(("sampler unit " + std::to_string(u)).c_str(), GL_SAMPLER_BINDING, 1);
  }
  glActiveTexture(active);
  return s;
}

// An application's state, far from the defaults.
void set_application_state() {
  GLuint objects[8];
  glGenTextures(6, objects);
  for (int u = 0; u < 6; ++u) {
    glActiveTexture(GL_TEXTURE0 + u);
    glBindTexture(GL_TEXTURE_2D, objects[u]);
  }
  glActiveTexture(GL_TEXTURE3);
  GLuint samplers[2];
  glGenSamplers(2, samplers);
  glBindSampler(0, samplers[0]);
  glBindSampler(2, samplers[1]);
  GLuint fbos[2];
  glGenFramebuffers(2, fbos);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbos[0]);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbos[1]);
  GLuint buffers[3];
  glGenBuffers(3, buffers);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, buffers[0]);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffers[1]);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[2]);
  GLuint vao, rb;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  // A linked program in use ("#version 300 es" compiles in GL 4.3+ and GLES 3 contexts).
  const char* vs = "#version 300 es\nvoid main() { gl_Position = vec4(0.0); }";
  const char* fs =
      "#version 300 es\nprecision mediump float;\nout vec4 c;\nvoid main() { c = vec4(1.0); }";
  const GLuint program = glCreateProgram();
  for (auto [type, text] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    glAttachShader(program, shader);
  }
  glLinkProgram(program);
  glUseProgram(program);
  glViewport(3, 5, 77, 33);
  glScissor(1, 2, 30, 40);
  for (GLenum cap : {GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST, GL_CULL_FACE,
                     GL_POLYGON_OFFSET_FILL, GL_SAMPLE_COVERAGE}) {
    glEnable(cap);
  }
  glDisable(GL_DITHER);
  glBlendFunc(GL_ONE, GL_ONE);
  glBlendEquation(GL_FUNC_SUBTRACT);
  glDepthFunc(GL_GREATER);
  glCullFace(GL_FRONT_AND_BACK);
  glFrontFace(GL_CW);
  glStencilFunc(GL_NEVER, 3, 0xff);
  glStencilMask(0x0f);
  glColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_FALSE);
  glClearColor(0.1f, 0.2f, 0.3f, 0.4f);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  glPixelStorei(GL_PACK_ROW_LENGTH, 13);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 17);
  glPixelStorei(GL_PACK_SKIP_ROWS, 1);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 2);
}

class GpuState : public ::testing::TestWithParam<GlApi> {};

TEST_P(GpuState, ProcessingLeavesTheApplicationsStateAndNoError) {
  auto context = tonemap::gpu::HeadlessContext::create(GetParam());
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  set_application_state();
  ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  const Snapshot before = snapshot();
  ASSERT_GE(before.size(), 45u);
  ASSERT_NE(before.at("program")[0], 0);
  const tonemap::Image image = tonemap::read_image(test::data_path("hdr/studio.exr"));
  for (int zones : {0, 8}) {
    tonemap::ToneMapParams params;
    params.zones = zones;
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

  for (int zones : {0, 8}) {
    tonemap::ToneMapParams params;
    params.zones = zones;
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
