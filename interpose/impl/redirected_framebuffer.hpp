// Our framebuffer, standing in for the program's window: a float colour buffer the program
// draws into as its framebuffer 0 (multisampled where its visual is, then with a
// single-sampled resolve the pipeline reads) and the depth/stencil its visual describes. It
// also keeps what reads of the window need on demand (a depth/stencil resolve, a byte copy
// for OpenGL ES) and the private context's framebuffers that resolve and read it.
// Methods taking `gl` run in the program's context, those taking `private_gl` in ours.
#pragma once

#include <glad/gl.h>

namespace hdrshim {

// The program's view of its default framebuffer, as the visual or config describes it (and,
// for EGL, the current surface: whether it encodes sRGB).
struct FramebufferFormat {
  bool double_buffered = true;
  int red = 8, green = 8, blue = 8, alpha = 0, depth = 24, stencil = 0, samples = 0;
  bool srgb_surface = false;
};

// The depth/stencil renderbuffer format matching the program's visual, and where it attaches;
// false when the visual has neither.
bool depth_stencil_format(const FramebufferFormat& f, GLenum& format, GLenum& attachment);

class RedirectedFramebuffer {
 public:
  // Makes the framebuffer at width x height, or gives its buffers that size, with as many
  // samples as the visual asks and the GL allows; new buffers are cleared, and what the
  // program has bound stays bound. False when it is not complete (the caller checks for GL
  // errors); the size is kept only when it is.
  bool resize(const GladGLContext& gl, const FramebufferFormat& format, GLenum color_format,
              int width, int height);
  // Whether anything was made in the program's context.
  bool holds_objects() const;
  // Deletes what was made in the program's context, and forgets it.
  void destroy(const GladGLContext& gl);
  // The private context is gone, and its framebuffers with it.
  void forget_private();

  bool made() const { return framebuffer_ != 0; }
  GLuint name() const { return framebuffer_; }  // the program's framebuffer 0
  GLuint color() const { return color_; }       // single-sampled: what is tone-mapped
  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }  // more than 1: multisampled

  // Reads of the window. A multisampled frame resolves into `resolve_framebuffer` (colour),
  // with a depth/stencil buffer too once `size_resolve_depth_stencil` made one (false: the
  // visual has none). ES reads the window's colour as bytes, from `bytes_framebuffer` once
  // `size_bytes` made it for the surface's encoding.
  GLuint resolve_framebuffer() const { return resolve_framebuffer_; }
  bool has_resolve_depth_stencil() const { return resolve_depth_stencil_ != 0; }
  bool size_resolve_depth_stencil(const GladGLContext& gl, const FramebufferFormat& format);
  GLuint bytes_framebuffer() const { return bytes_framebuffer_; }
  void size_bytes(const GladGLContext& gl, bool srgb);

  // The multisampled frame into `color`, in the private context.
  void resolve_in_private(const GladGLContext& private_gl);
  // Binds, as the private context's read framebuffer, one that reads `color`.
  void bind_color_for_reading(const GladGLContext& private_gl);

 private:
  void clear_new_buffers(const GladGLContext& gl, const FramebufferFormat& format);
  void size_renderbuffer(const GladGLContext& gl, GLuint& renderbuffer, int& made_width,
                         int& made_height, GLenum format, GLuint framebuffer, GLenum attachment);

  GLuint framebuffer_ = 0, color_ = 0, depth_stencil_ = 0;
  // Multisampled visuals: the program draws into `color_multisample_`; `color_` is its
  // resolve, made in the private context at each frame (and in the program's for reads).
  int samples_ = 0;
  GLuint color_multisample_ = 0, resolve_framebuffer_ = 0;
  int width_ = 0, height_ = 0;
  // Made at the first read of the window that needs them, in the program's context.
  GLuint resolve_depth_stencil_ = 0;
  int resolve_depth_width_ = 0, resolve_depth_height_ = 0;
  GLuint bytes_framebuffer_ = 0, bytes_color_ = 0;
  int bytes_width_ = 0, bytes_height_ = 0;
  GLenum bytes_format_ = 0;
  // The private context's.
  GLuint private_read_framebuffer_ = 0, private_draw_framebuffer_ = 0;
  GLuint capture_framebuffer_ = 0;
};

}  // namespace hdrshim
