// RedirectedFramebuffer (interpose/impl/redirected_framebuffer.cpp) in a headless GL 3.3 core
// context (Mesa's EGL surfaceless), standing in for the program's: what it makes for a visual,
// that the program's bindings and masks survive it, resizes, multisampling, and the buffers
// reads of the window ask for.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "redirected_framebuffer.hpp"
#include "tonemap/gpu.hpp"

namespace hdrshim {
namespace {

class RedirectedFramebufferTest : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = tonemap::gpu::HeadlessContext::create(tonemap::gpu::GlApi::OpenGL);
    ASSERT_NE(gladLoadGLContext(&gl, context_->loader()), 0);
  }

  GLint integer(GLenum pname) {
    GLint v = -1;
    gl.GetIntegerv(pname, &v);
    return v;
  }
  GLint attachment(GLuint framebuffer, GLenum point, GLenum pname) {
    GLint v = -1;
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    gl.GetFramebufferAttachmentParameteriv(GL_READ_FRAMEBUFFER, point, pname, &v);
    return v;
  }
  GLenum status(GLuint framebuffer) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    return gl.CheckFramebufferStatus(GL_READ_FRAMEBUFFER);
  }
  GLint texture_level(GLuint texture, GLenum pname) {
    GLint v = -1;
    gl.BindTexture(GL_TEXTURE_2D, texture);
    gl.GetTexLevelParameteriv(GL_TEXTURE_2D, 0, pname, &v);
    return v;
  }
  // Colour (RGBA) of what `framebuffer` reads at (x, y).
  std::vector<float> pixel(GLuint framebuffer, int x, int y) {
    std::vector<float> rgba(4, -1.0f);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    gl.ReadPixels(x, y, 1, 1, GL_RGBA, GL_FLOAT, rgba.data());
    return rgba;
  }

  GladGLContext gl{};
  FramebufferFormat visual;  // 8-bit colour, 24-bit depth, no stencil: FramebufferFormat's own
  RedirectedFramebuffer ours;

 private:
  std::unique_ptr<tonemap::gpu::HeadlessContext> context_;
};

TEST_F(RedirectedFramebufferTest, MakesTheBuffersTheVisualAsksForAndKeepsTheProgramsState) {
  visual.stencil = 8;
  // The program has its own framebuffer, texture and renderbuffer bound, and writes masked.
  GLuint theirs = 0, texture = 0, renderbuffer = 0;
  gl.GenFramebuffers(1, &theirs);
  gl.GenTextures(1, &texture);
  gl.GenRenderbuffers(1, &renderbuffer);
  gl.BindFramebuffer(GL_FRAMEBUFFER, theirs);
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.BindRenderbuffer(GL_RENDERBUFFER, renderbuffer);
  gl.ColorMask(GL_FALSE, GL_TRUE, GL_FALSE, GL_TRUE);
  gl.DepthMask(GL_FALSE);
  gl.StencilMask(0x0f);
  gl.Enable(GL_SCISSOR_TEST);
  gl.Scissor(0, 0, 1, 1);

  ASSERT_TRUE(ours.resize(gl, visual, GL_RGBA16F, 64, 48));
  EXPECT_EQ(integer(GL_DRAW_FRAMEBUFFER_BINDING), static_cast<GLint>(theirs));
  EXPECT_EQ(integer(GL_READ_FRAMEBUFFER_BINDING), static_cast<GLint>(theirs));
  EXPECT_EQ(integer(GL_TEXTURE_BINDING_2D), static_cast<GLint>(texture));
  EXPECT_EQ(integer(GL_RENDERBUFFER_BINDING), static_cast<GLint>(renderbuffer));
  GLboolean mask[4];
  gl.GetBooleanv(GL_COLOR_WRITEMASK, mask);
  EXPECT_TRUE(!mask[0] && mask[1] && !mask[2] && mask[3]);
  EXPECT_EQ(integer(GL_DEPTH_WRITEMASK), GL_FALSE);
  EXPECT_EQ(integer(GL_STENCIL_WRITEMASK), 0x0f);
  EXPECT_TRUE(gl.IsEnabled(GL_SCISSOR_TEST));

  EXPECT_TRUE(ours.made() && ours.holds_objects());
  EXPECT_EQ(ours.width(), 64);
  EXPECT_EQ(ours.height(), 48);
  EXPECT_LE(ours.samples(), 1);
  EXPECT_EQ(status(ours.name()), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
  EXPECT_EQ(attachment(ours.name(), GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME),
            static_cast<GLint>(ours.color()));
  EXPECT_EQ(texture_level(ours.color(), GL_TEXTURE_INTERNAL_FORMAT), GL_RGBA16F);
  EXPECT_EQ(texture_level(ours.color(), GL_TEXTURE_WIDTH), 64);
  EXPECT_EQ(texture_level(ours.color(), GL_TEXTURE_HEIGHT), 48);
  EXPECT_EQ(
      attachment(ours.name(), GL_DEPTH_STENCIL_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE),
      GL_RENDERBUFFER);
  EXPECT_EQ(attachment(ours.name(), GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE), 24);
  EXPECT_EQ(attachment(ours.name(), GL_STENCIL_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE),
            8);
  // Cleared through the program's masks and scissor: colour 0 everywhere, depth 1.
  for (float v : pixel(ours.name(), 63, 47)) EXPECT_EQ(v, 0.0f);
  float depth = -1;
  gl.ReadPixels(10, 10, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
  EXPECT_EQ(depth, 1.0f);
  EXPECT_EQ(gl.GetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_F(RedirectedFramebufferTest, AResizeKeepsTheNamesAndChangesTheStorage) {
  ASSERT_TRUE(ours.resize(gl, visual, GL_RGBA32F, 64, 48));
  const GLuint name = ours.name(), color = ours.color();
  ASSERT_TRUE(ours.resize(gl, visual, GL_RGBA32F, 30, 20));
  EXPECT_EQ(ours.name(), name);
  EXPECT_EQ(ours.color(), color);
  EXPECT_EQ(ours.width(), 30);
  EXPECT_EQ(ours.height(), 20);
  EXPECT_EQ(texture_level(color, GL_TEXTURE_INTERNAL_FORMAT), GL_RGBA32F);
  EXPECT_EQ(texture_level(color, GL_TEXTURE_WIDTH), 30);
  EXPECT_EQ(status(name), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
  GLint width = -1;
  gl.BindRenderbuffer(GL_RENDERBUFFER,
                      static_cast<GLuint>(attachment(name, GL_DEPTH_ATTACHMENT,
                                                     GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME)));
  gl.GetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_WIDTH, &width);
  EXPECT_EQ(width, 30) << "the depth buffer kept its old size";
}

TEST_F(RedirectedFramebufferTest, AVisualWithoutDepthOrStencilGetsNeither) {
  visual.depth = 0;
  ASSERT_TRUE(ours.resize(gl, visual, GL_RGBA16F, 16, 16));
  EXPECT_EQ(attachment(ours.name(), GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE),
            GL_NONE);
  EXPECT_EQ(attachment(ours.name(), GL_STENCIL_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE),
            GL_NONE);
  EXPECT_FALSE(ours.size_resolve_depth_stencil(gl, visual));
}

TEST_F(RedirectedFramebufferTest, DepthAndStencilFormatsFollowTheVisual) {
  const auto format = [](int depth, int stencil) {
    FramebufferFormat f;
    f.depth = depth;
    f.stencil = stencil;
    GLenum format = 0, point = 0;
    return depth_stencil_format(f, format, point) ? std::vector<GLenum>{format, point}
                                                  : std::vector<GLenum>{};
  };
  EXPECT_EQ(format(24, 8), (std::vector<GLenum>{GL_DEPTH24_STENCIL8, GL_DEPTH_STENCIL_ATTACHMENT}));
  EXPECT_EQ(format(32, 8),
            (std::vector<GLenum>{GL_DEPTH32F_STENCIL8, GL_DEPTH_STENCIL_ATTACHMENT}));
  EXPECT_EQ(format(32, 0), (std::vector<GLenum>{GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT}));
  EXPECT_EQ(format(24, 0), (std::vector<GLenum>{GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT}));
  EXPECT_EQ(format(16, 0), (std::vector<GLenum>{GL_DEPTH_COMPONENT16, GL_DEPTH_ATTACHMENT}));
  EXPECT_EQ(format(0, 8), (std::vector<GLenum>{GL_STENCIL_INDEX8, GL_STENCIL_ATTACHMENT}));
  EXPECT_TRUE(format(0, 0).empty());
}

// A 4-sample visual: the program draws into multisampled buffers, `color` is their resolve
// (made in the private context at each frame: here the same context), and reads of the
// window get a single-sampled framebuffer of it, with depth/stencil once asked for.
TEST_F(RedirectedFramebufferTest, AMultisampledVisualResolvesIntoTheColourTexture) {
  visual.samples = 4;
  visual.stencil = 8;
  ASSERT_TRUE(ours.resize(gl, visual, GL_RGBA16F, 32, 32));
  const int expected = std::min(4, static_cast<int>(integer(GL_MAX_SAMPLES)));
  ASSERT_GT(expected, 1) << "the GL has no multisampling";
  EXPECT_EQ(ours.samples(), expected);
  EXPECT_EQ(attachment(ours.name(), GL_COLOR_ATTACHMENT0, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE),
            GL_RENDERBUFFER);
  ASSERT_NE(ours.resolve_framebuffer(), 0u);
  EXPECT_EQ(status(ours.resolve_framebuffer()), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));

  const GLfloat bright[4] = {4.0f, 2.0f, 0.5f, 1.0f};
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, ours.name());
  gl.ClearBufferfv(GL_COLOR, 0, bright);
  ours.resolve_in_private(gl);
  ours.bind_color_for_reading(gl);
  std::vector<float> resolved(4);
  gl.ReadPixels(5, 7, 1, 1, GL_RGBA, GL_FLOAT, resolved.data());
  EXPECT_EQ(resolved, std::vector<float>(bright, bright + 4)) << "HDR values lost in the resolve";

  EXPECT_FALSE(ours.has_resolve_depth_stencil());
  EXPECT_TRUE(ours.size_resolve_depth_stencil(gl, visual));
  EXPECT_TRUE(ours.has_resolve_depth_stencil());
  EXPECT_EQ(attachment(ours.resolve_framebuffer(), GL_DEPTH_STENCIL_ATTACHMENT,
                       GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE),
            GL_RENDERBUFFER);
  EXPECT_EQ(gl.GetError(), static_cast<GLenum>(GL_NO_ERROR));
}

// OpenGL ES reads of the window get bytes, encoded as the surface encodes.
TEST_F(RedirectedFramebufferTest, TheByteCopyFollowsTheSurfaceEncoding) {
  ASSERT_TRUE(ours.resize(gl, visual, GL_RGBA16F, 20, 10));
  ours.size_bytes(gl, true);
  ASSERT_NE(ours.bytes_framebuffer(), 0u);
  EXPECT_EQ(status(ours.bytes_framebuffer()), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
  EXPECT_EQ(attachment(ours.bytes_framebuffer(), GL_COLOR_ATTACHMENT0,
                       GL_FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING),
            GL_SRGB);
  ours.size_bytes(gl, false);
  EXPECT_EQ(attachment(ours.bytes_framebuffer(), GL_COLOR_ATTACHMENT0,
                       GL_FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING),
            GL_LINEAR);
}

TEST_F(RedirectedFramebufferTest, DestroyDeletesWhatItMade) {
  visual.samples = 4;
  ASSERT_TRUE(ours.resize(gl, visual, GL_RGBA16F, 16, 16));
  ours.size_resolve_depth_stencil(gl, visual);
  const GLuint name = ours.name(), color = ours.color(), resolve = ours.resolve_framebuffer();
  ours.destroy(gl);
  EXPECT_FALSE(ours.made());
  EXPECT_FALSE(ours.holds_objects());
  EXPECT_FALSE(gl.IsFramebuffer(name));
  EXPECT_FALSE(gl.IsFramebuffer(resolve));
  EXPECT_FALSE(gl.IsTexture(color));
}

}  // namespace
}  // namespace hdrshim
