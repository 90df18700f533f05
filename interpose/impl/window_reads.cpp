// Reads of the window: glReadPixels, glReadnPixels, glCopyPixels and every copy into a
// texture read the default framebuffer, which is ours. Ours cannot always serve them the way
// a window does: reading or copying from a multisampled framebuffer object is an error where a
// multisampled window resolves, and OpenGL ES reads and copies a float buffer only into float
// formats where a window holds bytes. For the time of one such call the read framebuffer is a
// single-sampled copy of the region read: resolved colour (and depth/stencil when the call
// reads them), in ES the colour converted to bytes by a blit, as the window would store it.
#include <algorithm>

#include "context.hpp"
#include "gl_hook_support.hpp"
#include "hooks_internal.hpp"
#include "redirect.hpp"
#include "scissor_off.hpp"

namespace hdrshim {

namespace {

constexpr GLbitfield kAllBuffers =
    GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT;

struct Region {
  GLint x, y;
  GLsizei width, height;
};

class WindowSource {
 public:
  // `buffers`: which of the window's buffers the call reads (GL_*_BUFFER_BIT). `by_name`: the
  // call names the window (direct state access with framebuffer 0) whatever is bound.
  WindowSource(ContextRecord* c, Region r, GLbitfield buffers, bool by_name = false) {
    if (!c || (!by_name && c->program.logical_read != 0)) return;
    if (c->gles) buffers &= GL_COLOR_BUFFER_BIT;  // ES reads and copies colour only
    // Without a read buffer colour reads fail as they would on the window: left to GL.
    const bool no_read_buffer = c->program.read_buffer == GL_NONE;
    if (no_read_buffer) buffers &= ~GL_COLOR_BUFFER_BIT;
    RedirectedFramebuffer& ours = c->framebuffer;
    const bool multisampled = ours.samples() > 1 && ours.resolve_framebuffer();
    const bool bytes = c->gles && buffers;
    // Display lists compile some of our calls (scissor, enables) but run the blits now.
    if ((!multisampled && !bytes) || !buffers || compiling_display_list(*c)) return;
    GladGLContext& gl = c->app_gl;
    ErrorStash stash(*c);
    const ScissorOff scissor(gl);
    const GLboolean discard = gl.IsEnabled(GL_RASTERIZER_DISCARD);
    if (discard) gl.Disable(GL_RASTERIZER_DISCARD);
    GLint draw = 0, read = 0;
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
    gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
    // The region read, inside the window (the rest reads as undefined either way).
    const auto clip = [](long long v, int size) {
      return static_cast<GLint>(std::clamp<long long>(v, 0, size));
    };
    const GLint x0 = clip(r.x, ours.width()),
                x1 = clip(static_cast<long long>(r.x) + r.width, ours.width());
    const GLint y0 = clip(r.y, ours.height()),
                y1 = clip(static_cast<long long>(r.y) + r.height, ours.height());
    const auto blit = [&](GLuint from, GLuint into, GLbitfield mask) {
      gl.BindFramebuffer(GL_READ_FRAMEBUFFER, from);
      gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, into);
      if (mask && x1 > x0 && y1 > y0)
        gl.BlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1, mask, GL_NEAREST);
    };
    GLuint source = ours.name();
    if (multisampled) {
      GLbitfield resolved = buffers & GL_COLOR_BUFFER_BIT;
      if ((ours.has_resolve_depth_stencil() || (buffers & ~GL_COLOR_BUFFER_BIT)) &&
          ours.size_resolve_depth_stencil(gl, c->format))
        resolved |= buffers & (GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
      blit(ours.name(), ours.resolve_framebuffer(), resolved);
      source = ours.resolve_framebuffer();
    }
    if (bytes) {
      ours.size_bytes(gl, c->format.srgb_surface);
      if (source != ours.name()) {
        gl.BindFramebuffer(GL_READ_FRAMEBUFFER, source);
        gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
      }
      blit(source, ours.bytes_framebuffer(), GL_COLOR_BUFFER_BIT);
      source = ours.bytes_framebuffer();
    }
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw));
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, source);
    // The program's read buffer, as its window's (none: colour reads fail there too).
    gl.ReadBuffer(no_read_buffer ? GL_NONE : GL_COLOR_ATTACHMENT0);
    if (by_name) gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read));
    if (discard) gl.Enable(GL_RASTERIZER_DISCARD);
    c_ = c;
    source_ = source;
    restore_read_ = by_name ? 0 : static_cast<GLuint>(read);
  }

  ~WindowSource() {
    if (!c_ || restore_read_ == 0) return;
    ErrorStash stash(*c_);
    c_->app_gl.BindFramebuffer(GL_READ_FRAMEBUFFER, restore_read_);
  }

  // What a call naming the window's framebuffer reads now.
  GLuint framebuffer(const ContextRecord& c) const { return c_ ? source_ : c.framebuffer.name(); }

  WindowSource(const WindowSource&) = delete;
  WindowSource& operator=(const WindowSource&) = delete;

 private:
  ContextRecord* c_ = nullptr;  // set while another framebuffer serves the window's reads
  GLuint source_ = 0;
  GLuint restore_read_ = 0;  // the read binding to put back (ours), unless by name
};

// The real call, made while the read framebuffer serves it as the window would.
template <typename F, typename... Args>
void read_window(ContextRecord* c, F real, Region region, GLbitfield buffers, Args... args) {
  if (!real) return;
  const WindowSource source(c, region, buffers);
  real(args...);
}

GLbitfield buffers_of_format(GLenum format) {
  switch (format) {
    case GL_DEPTH_COMPONENT:
      return GL_DEPTH_BUFFER_BIT;
    case GL_STENCIL_INDEX:
      return GL_STENCIL_BUFFER_BIT;
    case GL_DEPTH_STENCIL:
      return GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT;
    default:
      return GL_COLOR_BUFFER_BIT;
  }
}

// glCopyPixels' type: GL_COLOR, GL_DEPTH, GL_STENCIL, or one of the depth-stencil copies.
GLbitfield buffers_of_copy(GLenum type) {
  constexpr GLenum kColor = 0x1800, kDepth = 0x1801, kStencil = 0x1802;  // compatibility only
  return type == kColor     ? GL_COLOR_BUFFER_BIT
         : type == kDepth   ? GL_DEPTH_BUFFER_BIT
         : type == kStencil ? GL_STENCIL_BUFFER_BIT
                            : GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT;
}

// A new texture image copied from the window: its internal format says what is read.
GLbitfield buffers_of_internal_format(GLenum format) {
  switch (format) {
    case GL_DEPTH_COMPONENT:
    case GL_DEPTH_COMPONENT16:
    case GL_DEPTH_COMPONENT24:
    case GL_DEPTH_COMPONENT32:
    case GL_DEPTH_COMPONENT32F:
      return GL_DEPTH_BUFFER_BIT;
    case GL_DEPTH_STENCIL:
    case GL_DEPTH24_STENCIL8:
    case GL_DEPTH32F_STENCIL8:
      return GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT;
    default:
      return GL_COLOR_BUFFER_BIT;
  }
}

// Copies into an existing image read what its format needs, which only a query would tell:
// every buffer is made ready (a cost only multisampled visuals pay).
void copy_sub_image(ContextRecord* c, auto real, Region region, auto... args) {
  read_window(c, real, region, kAllBuffers, args...);
}

// Blits from the window: a multisampled source resolves first (a resolve blit into a format
// other than ours would fail where the window's would not), ES reads the window's bytes.
Region blit_source(GLint x0, GLint y0, GLint x1, GLint y1) {
  return {std::min(x0, x1), std::min(y0, y1), std::abs(x1 - x0), std::abs(y1 - y0)};
}

}  // namespace

void hook_glBlitFramebuffer(GLint sx0, GLint sy0, GLint sx1, GLint sy1, GLint dx0, GLint dy0,
                            GLint dx1, GLint dy1, GLbitfield mask, GLenum filter) {
  ContextRecord* c = redirected();
  read_window(c, GL_REAL(c, BlitFramebuffer, PFNGLBLITFRAMEBUFFERPROC, glBlitFramebuffer),
              blit_source(sx0, sy0, sx1, sy1), mask, sx0, sy0, sx1, sy1, dx0, dy0, dx1, dy1, mask,
              filter);
}

void hook_glBlitFramebufferEXT(GLint sx0, GLint sy0, GLint sx1, GLint sy1, GLint dx0, GLint dy0,
                               GLint dx1, GLint dy1, GLbitfield mask, GLenum filter) {
  read_window(redirected(), GL_EXT_REAL(PFNGLBLITFRAMEBUFFERPROC, glBlitFramebufferEXT),
              blit_source(sx0, sy0, sx1, sy1), mask, sx0, sy0, sx1, sy1, dx0, dy0, dx1, dy1, mask,
              filter);
}

// Direct state access with framebuffer 0 means the window: ours, or what serves its reads.
void hook_glBlitNamedFramebuffer(GLuint read, GLuint draw, GLint sx0, GLint sy0, GLint sx1,
                                 GLint sy1, GLint dx0, GLint dy0, GLint dx1, GLint dy1,
                                 GLbitfield mask, GLenum filter) {
  ContextRecord* c = redirected();
  auto real =
      GL_REAL(c, BlitNamedFramebuffer, PFNGLBLITNAMEDFRAMEBUFFERPROC, glBlitNamedFramebuffer);
  if (!real) return;
  if (!c) return real(read, draw, sx0, sy0, sx1, sy1, dx0, dy0, dx1, dy1, mask, filter);
  const WindowSource source(read == 0 ? c : nullptr, blit_source(sx0, sy0, sx1, sy1), mask, true);
  real(read == 0 ? source.framebuffer(*c) : read, draw == 0 ? c->framebuffer.name() : draw, sx0,
       sy0, sx1, sy1, dx0, dy0, dx1, dy1, mask, filter);
}

void hook_glReadPixels(GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, void* p) {
  ContextRecord* c = redirected();
  read_window(c, GL_REAL(c, ReadPixels, PFNGLREADPIXELSPROC, glReadPixels), {x, y, w, h},
              buffers_of_format(f), x, y, w, h, f, t, p);
}

void hook_glReadnPixels(GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, GLsizei n,
                        void* p) {
  ContextRecord* c = redirected();
  read_window(c, GL_REAL(c, ReadnPixels, PFNGLREADNPIXELSPROC, glReadnPixels), {x, y, w, h},
              buffers_of_format(f), x, y, w, h, f, t, n, p);
}

void hook_glReadnPixelsARB(GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, GLsizei n,
                           void* p) {
  read_window(redirected(), GL_EXT_REAL(PFNGLREADNPIXELSPROC, glReadnPixelsARB), {x, y, w, h},
              buffers_of_format(f), x, y, w, h, f, t, n, p);
}

void hook_glReadnPixelsKHR(GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, GLsizei n,
                           void* p) {
  read_window(redirected(), GL_EXT_REAL(PFNGLREADNPIXELSPROC, glReadnPixelsKHR), {x, y, w, h},
              buffers_of_format(f), x, y, w, h, f, t, n, p);
}

void hook_glReadnPixelsEXT(GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, GLsizei n,
                           void* p) {
  read_window(redirected(), GL_EXT_REAL(PFNGLREADNPIXELSPROC, glReadnPixelsEXT), {x, y, w, h},
              buffers_of_format(f), x, y, w, h, f, t, n, p);
}

void hook_glCopyPixels(GLint x, GLint y, GLsizei w, GLsizei h, GLenum type) {
  read_window(redirected(), REAL_AS(void (*)(GLint, GLint, GLsizei, GLsizei, GLenum), glCopyPixels),
              {x, y, w, h}, buffers_of_copy(type), x, y, w, h, type);
}

void hook_glCopyTexImage1D(GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLint b) {
  ContextRecord* c = redirected();
  read_window(c, GL_REAL(c, CopyTexImage1D, PFNGLCOPYTEXIMAGE1DPROC, glCopyTexImage1D),
              {x, y, w, 1}, buffers_of_internal_format(f), t, l, f, x, y, w, b);
}

void hook_glCopyTexImage2D(GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLsizei h,
                           GLint b) {
  ContextRecord* c = redirected();
  read_window(c, GL_REAL(c, CopyTexImage2D, PFNGLCOPYTEXIMAGE2DPROC, glCopyTexImage2D),
              {x, y, w, h}, buffers_of_internal_format(f), t, l, f, x, y, w, h, b);
}

void hook_glCopyTexImage1DEXT(GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLint b) {
  read_window(redirected(), GL_EXT_REAL(PFNGLCOPYTEXIMAGE1DPROC, glCopyTexImage1DEXT), {x, y, w, 1},
              buffers_of_internal_format(f), t, l, f, x, y, w, b);
}

void hook_glCopyTexImage2DEXT(GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLsizei h,
                              GLint b) {
  read_window(redirected(), GL_EXT_REAL(PFNGLCOPYTEXIMAGE2DPROC, glCopyTexImage2DEXT), {x, y, w, h},
              buffers_of_internal_format(f), t, l, f, x, y, w, h, b);
}

void hook_glCopyTexSubImage1D(GLenum t, GLint l, GLint xo, GLint x, GLint y, GLsizei w) {
  ContextRecord* c = redirected();
  copy_sub_image(c, GL_REAL(c, CopyTexSubImage1D, PFNGLCOPYTEXSUBIMAGE1DPROC, glCopyTexSubImage1D),
                 {x, y, w, 1}, t, l, xo, x, y, w);
}

void hook_glCopyTexSubImage2D(GLenum t, GLint l, GLint xo, GLint yo, GLint x, GLint y, GLsizei w,
                              GLsizei h) {
  ContextRecord* c = redirected();
  copy_sub_image(c, GL_REAL(c, CopyTexSubImage2D, PFNGLCOPYTEXSUBIMAGE2DPROC, glCopyTexSubImage2D),
                 {x, y, w, h}, t, l, xo, yo, x, y, w, h);
}

void hook_glCopyTexSubImage3D(GLenum t, GLint l, GLint xo, GLint yo, GLint zo, GLint x, GLint y,
                              GLsizei w, GLsizei h) {
  ContextRecord* c = redirected();
  copy_sub_image(c, GL_REAL(c, CopyTexSubImage3D, PFNGLCOPYTEXSUBIMAGE3DPROC, glCopyTexSubImage3D),
                 {x, y, w, h}, t, l, xo, yo, zo, x, y, w, h);
}

void hook_glCopyTexSubImage1DEXT(GLenum t, GLint l, GLint xo, GLint x, GLint y, GLsizei w) {
  copy_sub_image(redirected(), GL_EXT_REAL(PFNGLCOPYTEXSUBIMAGE1DPROC, glCopyTexSubImage1DEXT),
                 {x, y, w, 1}, t, l, xo, x, y, w);
}

void hook_glCopyTexSubImage2DEXT(GLenum t, GLint l, GLint xo, GLint yo, GLint x, GLint y, GLsizei w,
                                 GLsizei h) {
  copy_sub_image(redirected(), GL_EXT_REAL(PFNGLCOPYTEXSUBIMAGE2DPROC, glCopyTexSubImage2DEXT),
                 {x, y, w, h}, t, l, xo, yo, x, y, w, h);
}

void hook_glCopyTexSubImage3DEXT(GLenum t, GLint l, GLint xo, GLint yo, GLint zo, GLint x, GLint y,
                                 GLsizei w, GLsizei h) {
  copy_sub_image(redirected(), GL_EXT_REAL(PFNGLCOPYTEXSUBIMAGE3DPROC, glCopyTexSubImage3DEXT),
                 {x, y, w, h}, t, l, xo, yo, zo, x, y, w, h);
}

// Direct state access (ARB and EXT): the same reads of the read framebuffer.
void hook_glCopyTextureSubImage1D(GLuint tex, GLint l, GLint xo, GLint x, GLint y, GLsizei w) {
  ContextRecord* c = redirected();
  copy_sub_image(
      c, GL_REAL(c, CopyTextureSubImage1D, PFNGLCOPYTEXTURESUBIMAGE1DPROC, glCopyTextureSubImage1D),
      {x, y, w, 1}, tex, l, xo, x, y, w);
}

void hook_glCopyTextureSubImage2D(GLuint tex, GLint l, GLint xo, GLint yo, GLint x, GLint y,
                                  GLsizei w, GLsizei h) {
  ContextRecord* c = redirected();
  copy_sub_image(
      c, GL_REAL(c, CopyTextureSubImage2D, PFNGLCOPYTEXTURESUBIMAGE2DPROC, glCopyTextureSubImage2D),
      {x, y, w, h}, tex, l, xo, yo, x, y, w, h);
}

void hook_glCopyTextureSubImage3D(GLuint tex, GLint l, GLint xo, GLint yo, GLint zo, GLint x,
                                  GLint y, GLsizei w, GLsizei h) {
  ContextRecord* c = redirected();
  copy_sub_image(
      c, GL_REAL(c, CopyTextureSubImage3D, PFNGLCOPYTEXTURESUBIMAGE3DPROC, glCopyTextureSubImage3D),
      {x, y, w, h}, tex, l, xo, yo, zo, x, y, w, h);
}

void hook_glCopyTextureImage1DEXT(GLuint tex, GLenum t, GLint l, GLenum f, GLint x, GLint y,
                                  GLsizei w, GLint b) {
  using Fn = void (*)(GLuint, GLenum, GLint, GLenum, GLint, GLint, GLsizei, GLint);
  read_window(redirected(), GL_EXT_REAL(Fn, glCopyTextureImage1DEXT), {x, y, w, 1},
              buffers_of_internal_format(f), tex, t, l, f, x, y, w, b);
}

void hook_glCopyTextureImage2DEXT(GLuint tex, GLenum t, GLint l, GLenum f, GLint x, GLint y,
                                  GLsizei w, GLsizei h, GLint b) {
  using Fn = void (*)(GLuint, GLenum, GLint, GLenum, GLint, GLint, GLsizei, GLsizei, GLint);
  read_window(redirected(), GL_EXT_REAL(Fn, glCopyTextureImage2DEXT), {x, y, w, h},
              buffers_of_internal_format(f), tex, t, l, f, x, y, w, h, b);
}

void hook_glCopyTextureSubImage1DEXT(GLuint tex, GLenum t, GLint l, GLint xo, GLint x, GLint y,
                                     GLsizei w) {
  using Fn = void (*)(GLuint, GLenum, GLint, GLint, GLint, GLint, GLsizei);
  copy_sub_image(redirected(), GL_EXT_REAL(Fn, glCopyTextureSubImage1DEXT), {x, y, w, 1}, tex, t, l,
                 xo, x, y, w);
}

void hook_glCopyTextureSubImage2DEXT(GLuint tex, GLenum t, GLint l, GLint xo, GLint yo, GLint x,
                                     GLint y, GLsizei w, GLsizei h) {
  using Fn = void (*)(GLuint, GLenum, GLint, GLint, GLint, GLint, GLint, GLsizei, GLsizei);
  copy_sub_image(redirected(), GL_EXT_REAL(Fn, glCopyTextureSubImage2DEXT), {x, y, w, h}, tex, t, l,
                 xo, yo, x, y, w, h);
}

void hook_glCopyTextureSubImage3DEXT(GLuint tex, GLenum t, GLint l, GLint xo, GLint yo, GLint zo,
                                     GLint x, GLint y, GLsizei w, GLsizei h) {
  using Fn = void (*)(GLuint, GLenum, GLint, GLint, GLint, GLint, GLint, GLint, GLsizei, GLsizei);
  copy_sub_image(redirected(), GL_EXT_REAL(Fn, glCopyTextureSubImage3DEXT), {x, y, w, h}, tex, t, l,
                 xo, yo, zo, x, y, w, h);
}

void hook_glCopyMultiTexImage1DEXT(GLenum u, GLenum t, GLint l, GLenum f, GLint x, GLint y,
                                   GLsizei w, GLint b) {
  using Fn = void (*)(GLenum, GLenum, GLint, GLenum, GLint, GLint, GLsizei, GLint);
  read_window(redirected(), GL_EXT_REAL(Fn, glCopyMultiTexImage1DEXT), {x, y, w, 1},
              buffers_of_internal_format(f), u, t, l, f, x, y, w, b);
}

void hook_glCopyMultiTexImage2DEXT(GLenum u, GLenum t, GLint l, GLenum f, GLint x, GLint y,
                                   GLsizei w, GLsizei h, GLint b) {
  using Fn = void (*)(GLenum, GLenum, GLint, GLenum, GLint, GLint, GLsizei, GLsizei, GLint);
  read_window(redirected(), GL_EXT_REAL(Fn, glCopyMultiTexImage2DEXT), {x, y, w, h},
              buffers_of_internal_format(f), u, t, l, f, x, y, w, h, b);
}

void hook_glCopyMultiTexSubImage1DEXT(GLenum u, GLenum t, GLint l, GLint xo, GLint x, GLint y,
                                      GLsizei w) {
  using Fn = void (*)(GLenum, GLenum, GLint, GLint, GLint, GLint, GLsizei);
  copy_sub_image(redirected(), GL_EXT_REAL(Fn, glCopyMultiTexSubImage1DEXT), {x, y, w, 1}, u, t, l,
                 xo, x, y, w);
}

void hook_glCopyMultiTexSubImage2DEXT(GLenum u, GLenum t, GLint l, GLint xo, GLint yo, GLint x,
                                      GLint y, GLsizei w, GLsizei h) {
  using Fn = void (*)(GLenum, GLenum, GLint, GLint, GLint, GLint, GLint, GLsizei, GLsizei);
  copy_sub_image(redirected(), GL_EXT_REAL(Fn, glCopyMultiTexSubImage2DEXT), {x, y, w, h}, u, t, l,
                 xo, yo, x, y, w, h);
}

void hook_glCopyMultiTexSubImage3DEXT(GLenum u, GLenum t, GLint l, GLint xo, GLint yo, GLint zo,
                                      GLint x, GLint y, GLsizei w, GLsizei h) {
  using Fn = void (*)(GLenum, GLenum, GLint, GLint, GLint, GLint, GLint, GLint, GLsizei, GLsizei);
  copy_sub_image(redirected(), GL_EXT_REAL(Fn, glCopyMultiTexSubImage3DEXT), {x, y, w, h}, u, t, l,
                 xo, yo, zo, x, y, w, h);
}

}  // namespace hdrshim
