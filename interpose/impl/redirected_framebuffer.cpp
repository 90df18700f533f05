#include "redirected_framebuffer.hpp"

#include <algorithm>

#include "scissor_off.hpp"

namespace hdrshim {

bool depth_stencil_format(const FramebufferFormat& f, GLenum& format, GLenum& attachment) {
  if (f.depth > 0 && f.stencil > 0) {
    format = f.depth > 24 ? GL_DEPTH32F_STENCIL8 : GL_DEPTH24_STENCIL8;
    attachment = GL_DEPTH_STENCIL_ATTACHMENT;
  } else if (f.depth > 0) {
    format = f.depth > 24   ? GL_DEPTH_COMPONENT32F
             : f.depth > 16 ? GL_DEPTH_COMPONENT24
                            : GL_DEPTH_COMPONENT16;
    attachment = GL_DEPTH_ATTACHMENT;
  } else if (f.stencil > 0) {
    format = GL_STENCIL_INDEX8;
    attachment = GL_STENCIL_ATTACHMENT;
  } else {
    return false;
  }
  return true;
}

// A new buffer's contents are undefined: cleared with the state clears obey set to let them
// through, and that state put back.
void RedirectedFramebuffer::clear_new_buffers(const GladGLContext& gl,
                                              const FramebufferFormat& format) {
  const ScissorOff scissor(gl);
  const GLboolean discard = gl.IsEnabled(GL_RASTERIZER_DISCARD);
  GLboolean color_mask[4], depth_mask = GL_TRUE;
  GLint stencil_front = 0, stencil_back = 0;
  // Our framebuffer has one draw buffer: only its mask matters, the others stay as they are.
  const bool indexed_mask = gl.ColorMaski && gl.GetBooleani_v;
  if (indexed_mask) {
    gl.GetBooleani_v(GL_COLOR_WRITEMASK, 0, color_mask);
  } else {
    gl.GetBooleanv(GL_COLOR_WRITEMASK, color_mask);
  }
  gl.GetBooleanv(GL_DEPTH_WRITEMASK, &depth_mask);
  gl.GetIntegerv(GL_STENCIL_WRITEMASK, &stencil_front);
  gl.GetIntegerv(GL_STENCIL_BACK_WRITEMASK, &stencil_back);
  gl.Disable(GL_RASTERIZER_DISCARD);
  if (indexed_mask) {
    gl.ColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  } else {
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  }
  gl.DepthMask(GL_TRUE);
  gl.StencilMask(0xffffffffu);
  const GLfloat zero[4] = {0, 0, 0, 0};
  gl.ClearBufferfv(GL_COLOR, 0, zero);
  if (format.depth > 0 && format.stencil > 0) {
    gl.ClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
  } else if (format.depth > 0) {
    const GLfloat one = 1.0f;
    gl.ClearBufferfv(GL_DEPTH, 0, &one);
  } else if (format.stencil > 0) {
    const GLint none = 0;
    gl.ClearBufferiv(GL_STENCIL, 0, &none);
  }
  if (discard) gl.Enable(GL_RASTERIZER_DISCARD);
  if (indexed_mask) {
    gl.ColorMaski(0, color_mask[0], color_mask[1], color_mask[2], color_mask[3]);
  } else {
    gl.ColorMask(color_mask[0], color_mask[1], color_mask[2], color_mask[3]);
  }
  gl.DepthMask(depth_mask);
  gl.StencilMaskSeparate(GL_FRONT, static_cast<GLuint>(stencil_front));
  gl.StencilMaskSeparate(GL_BACK, static_cast<GLuint>(stencil_back));
}

bool RedirectedFramebuffer::resize(const GladGLContext& gl, const FramebufferFormat& format,
                                   GLenum color_format, int width, int height) {
  GLint texture = 0, renderbuffer = 0, draw = 0, read = 0, unpack = 0;
  gl.GetIntegerv(GL_TEXTURE_BINDING_2D, &texture);
  gl.GetIntegerv(GL_RENDERBUFFER_BINDING, &renderbuffer);
  gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  gl.GetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &unpack);
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);

  if (!color_) gl.GenTextures(1, &color_);
  gl.BindTexture(GL_TEXTURE_2D, color_);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(color_format), width, height, 0, GL_RGBA,
                GL_FLOAT, nullptr);
  GLint max_samples = 0;
  if (format.samples > 1) gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::min(format.samples, static_cast<int>(max_samples));
  if (samples_ > 1) {
    if (!color_multisample_) gl.GenRenderbuffers(1, &color_multisample_);
    gl.BindRenderbuffer(GL_RENDERBUFFER, color_multisample_);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, color_format, width, height);
  }
  GLenum ds_format = 0, ds_attachment = 0;
  const bool has_depth_stencil = depth_stencil_format(format, ds_format, ds_attachment);
  if (has_depth_stencil) {
    if (!depth_stencil_) gl.GenRenderbuffers(1, &depth_stencil_);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depth_stencil_);
    if (samples_ > 1) {
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, ds_format, width, height);
    } else {
      gl.RenderbufferStorage(GL_RENDERBUFFER, ds_format, width, height);
    }
  }
  if (!framebuffer_) gl.GenFramebuffers(1, &framebuffer_);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_);
  // Re-attached after every resize: a context sees new storage of an attachment only then.
  if (samples_ > 1) {
    gl.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                               color_multisample_);
  } else {
    gl.FramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  }
  if (has_depth_stencil)
    gl.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, ds_attachment, GL_RENDERBUFFER, depth_stencil_);
  GLenum status = gl.CheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
  if (status == GL_FRAMEBUFFER_COMPLETE) clear_new_buffers(gl, format);
  if (status == GL_FRAMEBUFFER_COMPLETE && samples_ > 1) {
    // Where reads of the window resolve to, in the program's context.
    if (!resolve_framebuffer_) gl.GenFramebuffers(1, &resolve_framebuffer_);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_framebuffer_);
    gl.FramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
    status = gl.CheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
  }

  gl.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(texture));
  gl.BindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(renderbuffer));
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw));
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read));
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, static_cast<GLuint>(unpack));
  if (status != GL_FRAMEBUFFER_COMPLETE) return false;
  width_ = width;
  height_ = height;
  return true;
}

bool RedirectedFramebuffer::holds_objects() const {
  return framebuffer_ || color_ || depth_stencil_ || color_multisample_;
}

void RedirectedFramebuffer::destroy(const GladGLContext& gl) {
  gl.DeleteFramebuffers(1, &framebuffer_);
  gl.DeleteTextures(1, &color_);
  gl.DeleteRenderbuffers(1, &depth_stencil_);
  gl.DeleteRenderbuffers(1, &color_multisample_);
  gl.DeleteFramebuffers(1, &resolve_framebuffer_);
  gl.DeleteRenderbuffers(1, &resolve_depth_stencil_);
  gl.DeleteFramebuffers(1, &bytes_framebuffer_);
  gl.DeleteRenderbuffers(1, &bytes_color_);
  framebuffer_ = color_ = depth_stencil_ = color_multisample_ = resolve_framebuffer_ = 0;
  resolve_depth_stencil_ = bytes_framebuffer_ = bytes_color_ = 0;
}

void RedirectedFramebuffer::forget_private() {
  capture_framebuffer_ = private_read_framebuffer_ = private_draw_framebuffer_ = 0;
}

// Creates or resizes a renderbuffer to our size and attaches it to `framebuffer`, keeping the
// program's renderbuffer binding. `made_*` is the size it has.
void RedirectedFramebuffer::size_renderbuffer(const GladGLContext& gl, GLuint& renderbuffer,
                                              int& made_width, int& made_height, GLenum format,
                                              GLuint framebuffer, GLenum attachment) {
  if (renderbuffer && made_width == width_ && made_height == height_) return;
  GLint bound = 0;
  gl.GetIntegerv(GL_RENDERBUFFER_BINDING, &bound);
  if (!renderbuffer) gl.GenRenderbuffers(1, &renderbuffer);
  gl.BindRenderbuffer(GL_RENDERBUFFER, renderbuffer);
  gl.RenderbufferStorage(GL_RENDERBUFFER, format, width_, height_);
  gl.BindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(bound));
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
  gl.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, attachment, GL_RENDERBUFFER, renderbuffer);
  made_width = width_;
  made_height = height_;
}

// Kept in step with our size once made: a smaller stale attachment would clip colour resolves
// too.
bool RedirectedFramebuffer::size_resolve_depth_stencil(const GladGLContext& gl,
                                                       const FramebufferFormat& format) {
  GLenum ds_format = 0, attachment = 0;
  if (!depth_stencil_format(format, ds_format, attachment)) return false;
  size_renderbuffer(gl, resolve_depth_stencil_, resolve_depth_width_, resolve_depth_height_,
                    ds_format, resolve_framebuffer_, attachment);
  return true;
}

// An sRGB window surface stores encoded bytes: so does its copy (ES blits encode into sRGB).
// The context may since be current on a surface of the other kind.
void RedirectedFramebuffer::size_bytes(const GladGLContext& gl, bool srgb) {
  const GLenum format = srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
  if (!bytes_framebuffer_) gl.GenFramebuffers(1, &bytes_framebuffer_);
  if (bytes_format_ != format) bytes_width_ = 0;
  size_renderbuffer(gl, bytes_color_, bytes_width_, bytes_height_, format, bytes_framebuffer_,
                    GL_COLOR_ATTACHMENT0);
  bytes_format_ = format;
}

void RedirectedFramebuffer::resolve_in_private(const GladGLContext& gl) {
  if (!private_read_framebuffer_) gl.GenFramebuffers(1, &private_read_framebuffer_);
  if (!private_draw_framebuffer_) gl.GenFramebuffers(1, &private_draw_framebuffer_);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, private_read_framebuffer_);
  gl.FramebufferRenderbuffer(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                             color_multisample_);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, private_draw_framebuffer_);
  gl.FramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  gl.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
}

void RedirectedFramebuffer::bind_color_for_reading(const GladGLContext& gl) {
  if (!capture_framebuffer_) gl.GenFramebuffers(1, &capture_framebuffer_);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, capture_framebuffer_);
  gl.FramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
}

}  // namespace hdrshim
