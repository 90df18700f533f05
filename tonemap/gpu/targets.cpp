#include "gpu/targets.hpp"

#include <string>

#include "gpu/hex_code.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

GLuint make_texture(const GladGLContext& gl, int width, int height, GLenum internal_format,
                    GLenum format, GLenum type) {
  GLuint texture = 0;
  gl.GenTextures(1, &texture);
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  if (gl.TexStorage2D) {
    gl.TexStorage2D(GL_TEXTURE_2D, 1, internal_format, width, height);
  } else {
    gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, format,
                  type, nullptr);
  }
  return texture;
}

void check_complete(const GladGLContext& gl, const char* what) {
  const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw GpuError(std::string(what) + " is incomplete (status " + hex_code(status) + ")");
}

Target make_target(const GladGLContext& gl, int width, int height, GLenum internal_format,
                   GLenum format, GLenum type) {
  Target t{make_texture(gl, width, height, internal_format, format, type), 0, width, height};
  gl.GenFramebuffers(1, &t.framebuffer);
  gl.BindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.texture, 0);
  try {
    check_complete(
        gl,
        ("a " + std::to_string(width) + "x" + std::to_string(height) + " render target").c_str());
  } catch (...) {
    release(gl, t);
    throw;
  }
  return t;
}

Target make_float_target(const GladGLContext& gl, int width, int height) {
  return make_target(gl, width, height, GL_RGBA32F, GL_RGBA, GL_FLOAT);
}

void fit_float_target(const GladGLContext& gl, Target& target, GLenum& made_format, int width,
                      int height, GLenum internal_format) {
  if (target.texture &&
      (target.width != width || target.height != height || made_format != internal_format))
    release(gl, target);
  if (!target.texture) {
    target = make_target(gl, width, height, internal_format, GL_RGBA, GL_FLOAT);
    made_format = internal_format;
  }
}

void attach_color(const GladGLContext& gl, const Target& target, int index, GLuint texture,
                  const char* what) {
  gl.BindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + index, GL_TEXTURE_2D, texture, 0);
  GLenum buffers[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                       GL_COLOR_ATTACHMENT3};
  gl.DrawBuffers(index + 1, buffers);
  check_complete(gl, what);
}

void release(const GladGLContext& gl, Target& target) {
  gl.DeleteFramebuffers(1, &target.framebuffer);
  gl.DeleteTextures(1, &target.texture);
  target = Target{};
}

void bind_pack_buffer(const GladGLContext& gl, GLuint& buffer, GLsizeiptr bytes) {
  if (!buffer) {
    gl.GenBuffers(1, &buffer);
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, buffer);
    gl.BufferData(GL_PIXEL_PACK_BUFFER, bytes, nullptr, GL_STREAM_READ);
  }
  gl.BindBuffer(GL_PIXEL_PACK_BUFFER, buffer);
}

}  // namespace tonemap::gpu
