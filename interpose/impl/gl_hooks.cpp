// The GL calls through which a program could notice that its default framebuffer is ours:
// binding framebuffer 0 binds ours, queries answer as the window would, draw and read
// buffers map the window's names onto our attachment, and glGetError returns the program's
// errors that our own calls drained. glFinish and glFlush end frames where the window system
// says they do.
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "context.hpp"
#include "gl_hook_support.hpp"
#include "hooks_internal.hpp"
#include "real.hpp"
#include "redirect.hpp"

namespace hdrshim {

namespace {

bool is_window_buffer(GLenum buffer, bool double_buffered) {
  switch (buffer) {
    case GL_FRONT_LEFT:
    case GL_FRONT:
    case GL_LEFT:
    case GL_FRONT_AND_BACK:
      return true;
    case GL_BACK_LEFT:
    case GL_BACK:
      return double_buffered;
    default:
      return false;
  }
}

// Answers for queries that would reveal the redirection; false: ask the real GL.
bool spoofed(const ContextRecord& c, GLenum pname, GLint64& value) {
  const bool draw_default = c.program.logical_draw == 0, read_default = c.program.logical_read == 0;
  const FramebufferFormat& f = c.format;
  switch (pname) {
    case GL_DRAW_FRAMEBUFFER_BINDING:
      value = c.program.logical_draw;
      return true;
    case GL_READ_FRAMEBUFFER_BINDING:
      value = c.program.logical_read;
      return true;
    case GL_DRAW_BUFFER:
    case GL_DRAW_BUFFER0:
      value = c.program.draw_buffer;
      return draw_default;
    case GL_READ_BUFFER:
      value = c.program.read_buffer;
      return read_default;
    case GL_DOUBLEBUFFER:
      value = f.double_buffered;
      return draw_default;
    case GL_STEREO:
      value = 0;
      return draw_default;
    case GL_RED_BITS:
      value = f.red;
      return draw_default;
    case GL_GREEN_BITS:
      value = f.green;
      return draw_default;
    case GL_BLUE_BITS:
      value = f.blue;
      return draw_default;
    case GL_ALPHA_BITS:
      value = f.alpha;
      return draw_default;
    case GL_DEPTH_BITS:
      value = f.depth;
      return draw_default;
    case GL_STENCIL_BITS:
      value = f.stencil;
      return draw_default;
    case GL_SAMPLES:
      value = c.framebuffer.samples() > 1 ? c.framebuffer.samples() : 0;
      return draw_default;
    case GL_SAMPLE_BUFFERS:
      value = c.framebuffer.samples() > 1;
      return draw_default;
    case kClampVertexColor:  // the program's value, not ours
      value = c.program.clamp_vertex;
      return c.program.clamp_off;
    case kClampFragmentColor:
      value = c.program.clamp_fragment;
      return c.program.clamp_off;
    case GL_IMPLEMENTATION_COLOR_READ_FORMAT:
      value = GL_RGBA;
      return read_default;
    case GL_IMPLEMENTATION_COLOR_READ_TYPE:
      value = GL_UNSIGNED_BYTE;
      return read_default;
    default:
      if (pname > GL_DRAW_BUFFER0 && pname <= GL_DRAW_BUFFER15) {
        value = GL_NONE;
        return draw_default;
      }
      return false;
  }
}

// After a real bind: what the program now has bound, in its terms.
void update_logical(ContextRecord& c) {
  GLint draw = 0, read = 0;
  c.app_gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  c.app_gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  c.program.logical_draw =
      static_cast<GLuint>(draw) == c.framebuffer.name() ? 0 : static_cast<GLuint>(draw);
  c.program.logical_read =
      static_cast<GLuint>(read) == c.framebuffer.name() ? 0 : static_cast<GLuint>(read);
}

void bind_framebuffer(ContextRecord& c, PFNGLBINDFRAMEBUFFERPROC bind, GLenum target,
                      GLuint framebuffer) {
  bind(target, framebuffer == 0 ? c.framebuffer.name() : framebuffer);
  const bool draw = target == GL_FRAMEBUFFER || target == GL_DRAW_FRAMEBUFFER;
  const bool read = target == GL_FRAMEBUFFER || target == GL_READ_FRAMEBUFFER;
  if (!draw && !read) return;  // GL_INVALID_ENUM: nothing changed
  if (framebuffer != 0 && !c.program.known_framebuffers.contains(framebuffer)) {
    // A name not seen bound yet may be invalid (core profiles: never generated), and then
    // nothing changed: ask what is bound.
    update_logical(c);
    if ((draw ? c.program.logical_draw : c.program.logical_read) == framebuffer)
      c.program.known_framebuffers.insert(framebuffer);
  } else {
    if (draw) c.program.logical_draw = framebuffer;
    if (read) c.program.logical_read = framebuffer;
  }
  if (draw) follow_clamping(c);
}

void delete_framebuffers(ContextRecord* c, PFNGLDELETEFRAMEBUFFERSPROC destroy, GLsizei n,
                         const GLuint* names) {
  if (!c || n <= 0 || !names) {
    destroy(n, names);
    return;
  }
  // Our framebuffer is not the program's to delete (programs that pick names themselves
  // may hit it); deleting what is bound reverts to the default framebuffer: ours.
  std::vector<GLuint> theirs(names, names + n);
  theirs.erase(std::remove(theirs.begin(), theirs.end(), c->framebuffer.name()), theirs.end());
  for (GLuint name : theirs) c->program.known_framebuffers.erase(name);
  destroy(static_cast<GLsizei>(theirs.size()), theirs.data());
  GLint draw = 0, read = 0;
  c->app_gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  c->app_gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  if (draw == 0) c->app_gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, c->framebuffer.name());
  if (read == 0) c->app_gl.BindFramebuffer(GL_READ_FRAMEBUFFER, c->framebuffer.name());
  update_logical(*c);
  follow_clamping(*c);
}

template <typename T>
void get(GLenum pname, T* data, void (*convert)(GLint64, T*), const std::function<void()>& real) {
  ContextRecord* c = redirected();
  GLint64 value = 0;
  if (c && data && spoofed(*c, pname, value)) {
    convert(value, data);
    return;
  }
  real();
}

}  // namespace

void hook_glBindFramebuffer(GLenum target, GLuint framebuffer) {
  ContextRecord* c = redirected();
  auto bind = GL_REAL(c, BindFramebuffer, PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer);
  if (!bind) return;
  if (!c) return bind(target, framebuffer);
  bind_framebuffer(*c, bind, target, framebuffer);
}

void hook_glBindFramebufferEXT(GLenum target, GLuint framebuffer) {
  ContextRecord* c = redirected();
  // EXT_framebuffer_object has the core signatures and semantics for what we do here.
  auto bind = c && c->bind_framebuffer_ext
                  ? c->bind_framebuffer_ext
                  : GL_EXT_REAL(PFNGLBINDFRAMEBUFFERPROC, glBindFramebufferEXT);
  if (!bind) return;
  if (!c) return bind(target, framebuffer);
  bind_framebuffer(*c, bind, target, framebuffer);
}

void hook_glDeleteFramebuffers(GLsizei n, const GLuint* names) {
  ContextRecord* c = redirected();
  auto destroy = GL_REAL(c, DeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers);
  if (destroy) delete_framebuffers(c, destroy, n, names);
}

void hook_glDeleteFramebuffersEXT(GLsizei n, const GLuint* names) {
  ContextRecord* c = redirected();
  auto destroy = c && c->delete_framebuffers_ext
                     ? c->delete_framebuffers_ext
                     : GL_EXT_REAL(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffersEXT);
  if (destroy) delete_framebuffers(c, destroy, n, names);
}

void hook_glDrawBuffer(GLenum buffer) {
  ContextRecord* c = redirected();
  auto draw = GL_REAL(c, DrawBuffer, PFNGLDRAWBUFFERPROC, glDrawBuffer);
  if (!draw) return;
  if (!c || c->program.logical_draw != 0) return draw(buffer);
  if (buffer == GL_NONE || is_window_buffer(buffer, c->format.double_buffered)) {
    draw(buffer == GL_NONE ? GL_NONE : GL_COLOR_ATTACHMENT0);
    c->program.draw_buffer = buffer;
  } else {
    // A buffer the window lacks (right, aux, an attachment): the same error it would raise.
    draw(GL_FRONT_LEFT);
  }
}

void hook_glDrawBuffers(GLsizei n, const GLenum* buffers) {
  ContextRecord* c = redirected();
  auto draw = GL_REAL(c, DrawBuffers, PFNGLDRAWBUFFERSPROC, glDrawBuffers);
  if (!draw) return;
  if (!c || c->program.logical_draw != 0 || n != 1 || !buffers) return draw(n, buffers);
  const GLenum b = buffers[0];
  const bool window = b == GL_NONE || b == GL_FRONT_LEFT ||
                      (b == GL_BACK_LEFT && c->format.double_buffered) || (b == GL_BACK && c->gles);
  if (!window) return draw(n, buffers);
  const GLenum mapped = b == GL_NONE ? GL_NONE : GL_COLOR_ATTACHMENT0;
  draw(1, &mapped);
  c->program.draw_buffer = b;
}

void hook_glReadBuffer(GLenum buffer) {
  ContextRecord* c = redirected();
  auto read = GL_REAL(c, ReadBuffer, PFNGLREADBUFFERPROC, glReadBuffer);
  if (!read) return;
  if (!c || c->program.logical_read != 0) return read(buffer);
  if (buffer == GL_NONE || is_window_buffer(buffer, c->format.double_buffered)) {
    read(buffer == GL_NONE ? GL_NONE : GL_COLOR_ATTACHMENT0);
    c->program.read_buffer = buffer;
  } else {
    read(GL_FRONT_LEFT);
  }
}

void hook_glGetIntegerv(GLenum pname, GLint* data) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, GetIntegerv, PFNGLGETINTEGERVPROC, glGetIntegerv);
  get<GLint>(
      pname, data, [](GLint64 v, GLint* out) { *out = static_cast<GLint>(v); },
      [&] {
        if (real) real(pname, data);
      });
}

void hook_glGetInteger64v(GLenum pname, GLint64* data) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, GetInteger64v, PFNGLGETINTEGER64VPROC, glGetInteger64v);
  get<GLint64>(
      pname, data, [](GLint64 v, GLint64* out) { *out = v; },
      [&] {
        if (real) real(pname, data);
      });
}

void hook_glGetBooleanv(GLenum pname, GLboolean* data) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, GetBooleanv, PFNGLGETBOOLEANVPROC, glGetBooleanv);
  get<GLboolean>(
      pname, data, [](GLint64 v, GLboolean* out) { *out = v != 0 ? GL_TRUE : GL_FALSE; },
      [&] {
        if (real) real(pname, data);
      });
}

void hook_glGetFloatv(GLenum pname, GLfloat* data) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, GetFloatv, PFNGLGETFLOATVPROC, glGetFloatv);
  get<GLfloat>(
      pname, data, [](GLint64 v, GLfloat* out) { *out = static_cast<GLfloat>(v); },
      [&] {
        if (real) real(pname, data);
      });
}

void hook_glGetDoublev(GLenum pname, GLdouble* data) {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, GetDoublev, PFNGLGETDOUBLEVPROC, glGetDoublev);
  get<GLdouble>(
      pname, data, [](GLint64 v, GLdouble* out) { *out = static_cast<GLdouble>(v); },
      [&] {
        if (real) real(pname, data);
      });
}

namespace {

// The default framebuffer's attachments, as the program's visual describes them; false when
// `attachment` or `pname` is not one the emulation answers (then the real GL does).
bool default_attachment_parameter(const ContextRecord& c, GLenum attachment, GLenum pname,
                                  GLint* data) {
  const FramebufferFormat& f = c.format;
  const bool color = attachment == GL_FRONT_LEFT || attachment == GL_BACK_LEFT ||
                     (c.gles && attachment == GL_BACK);
  const bool depth = attachment == GL_DEPTH, stencil = attachment == GL_STENCIL;
  if (!color && !depth && !stencil) return false;
  const bool exists = color   ? (attachment != GL_BACK_LEFT || f.double_buffered)
                      : depth ? f.depth > 0
                              : f.stencil > 0;
  switch (pname) {
    case GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE:
      *data = exists ? GL_FRAMEBUFFER_DEFAULT : GL_NONE;
      return true;
    case GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME:
      *data = 0;
      return true;
    case GL_FRAMEBUFFER_ATTACHMENT_RED_SIZE:
      *data = color ? f.red : 0;
      return true;
    case GL_FRAMEBUFFER_ATTACHMENT_GREEN_SIZE:
      *data = color ? f.green : 0;
      return true;
    case GL_FRAMEBUFFER_ATTACHMENT_BLUE_SIZE:
      *data = color ? f.blue : 0;
      return true;
    case GL_FRAMEBUFFER_ATTACHMENT_ALPHA_SIZE:
      *data = color ? f.alpha : 0;
      return true;
    case GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE:
      *data = depth ? f.depth : 0;
      return true;
    case GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE:
      *data = stencil ? f.stencil : 0;
      return true;
    case GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE:
      *data = stencil ? GL_UNSIGNED_INT : GL_UNSIGNED_NORMALIZED;
      return true;
    case GL_FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING:
      *data = c.format.srgb_surface ? GL_SRGB : GL_LINEAR;
      return true;
    default:
      return false;
  }
}

// The default framebuffer's attachment names (GL_COLOR, GL_DEPTH, GL_STENCIL) as ours.
std::vector<GLenum> our_attachments(GLsizei n, const GLenum* attachments) {
  std::vector<GLenum> out(attachments, attachments + std::max<GLsizei>(n, 0));
  for (GLenum& a : out) {
    a = a == GL_COLOR     ? GL_COLOR_ATTACHMENT0
        : a == GL_DEPTH   ? GL_DEPTH_ATTACHMENT
        : a == GL_STENCIL ? GL_STENCIL_ATTACHMENT
                          : a;
  }
  return out;
}

// The program's framebuffer name in our terms: its 0 is ours.
GLuint ours(const ContextRecord* c, GLuint framebuffer) {
  return c && framebuffer == 0 ? c->framebuffer.name() : framebuffer;
}

}  // namespace

void hook_glGetFramebufferAttachmentParameteriv(GLenum target, GLenum attachment, GLenum pname,
                                                GLint* data) {
  ContextRecord* c = redirected();
  auto real =
      GL_REAL(c, GetFramebufferAttachmentParameteriv, PFNGLGETFRAMEBUFFERATTACHMENTPARAMETERIVPROC,
              glGetFramebufferAttachmentParameteriv);
  if (!real) return;
  const GLuint logical = !c                              ? 1
                         : target == GL_READ_FRAMEBUFFER ? c->program.logical_read
                                                         : c->program.logical_draw;
  if (c && logical == 0 && data && default_attachment_parameter(*c, attachment, pname, data))
    return;
  real(target, attachment, pname, data);
}

void hook_glGetNamedFramebufferAttachmentParameteriv(GLuint framebuffer, GLenum attachment,
                                                     GLenum pname, GLint* data) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, GetNamedFramebufferAttachmentParameteriv,
                      PFNGLGETNAMEDFRAMEBUFFERATTACHMENTPARAMETERIVPROC,
                      glGetNamedFramebufferAttachmentParameteriv);
  if (!real) return;
  if (c && framebuffer == 0 && data && default_attachment_parameter(*c, attachment, pname, data))
    return;
  real(ours(c, framebuffer), attachment, pname, data);
}

// Invalidating the window's buffers names them GL_COLOR/GL_DEPTH/GL_STENCIL; ours are
// attachments.
void hook_glInvalidateFramebuffer(GLenum target, GLsizei n, const GLenum* attachments) {
  ContextRecord* c = redirected();
  auto real =
      GL_REAL(c, InvalidateFramebuffer, PFNGLINVALIDATEFRAMEBUFFERPROC, glInvalidateFramebuffer);
  if (!real) return;
  const GLuint logical = !c                              ? 1
                         : target == GL_READ_FRAMEBUFFER ? c->program.logical_read
                                                         : c->program.logical_draw;
  if (!c || logical != 0 || !attachments) return real(target, n, attachments);
  const std::vector<GLenum> mapped = our_attachments(n, attachments);
  real(target, n, mapped.data());
}

void hook_glInvalidateSubFramebuffer(GLenum target, GLsizei n, const GLenum* attachments, GLint x,
                                     GLint y, GLsizei width, GLsizei height) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, InvalidateSubFramebuffer, PFNGLINVALIDATESUBFRAMEBUFFERPROC,
                      glInvalidateSubFramebuffer);
  if (!real) return;
  const GLuint logical = !c                              ? 1
                         : target == GL_READ_FRAMEBUFFER ? c->program.logical_read
                                                         : c->program.logical_draw;
  if (!c || logical != 0 || !attachments) return real(target, n, attachments, x, y, width, height);
  const std::vector<GLenum> mapped = our_attachments(n, attachments);
  real(target, n, mapped.data(), x, y, width, height);
}

void hook_glInvalidateNamedFramebufferData(GLuint framebuffer, GLsizei n,
                                           const GLenum* attachments) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, InvalidateNamedFramebufferData, PFNGLINVALIDATENAMEDFRAMEBUFFERDATAPROC,
                      glInvalidateNamedFramebufferData);
  if (!real) return;
  if (!c || framebuffer != 0 || !attachments) return real(framebuffer, n, attachments);
  const std::vector<GLenum> mapped = our_attachments(n, attachments);
  real(c->framebuffer.name(), n, mapped.data());
}

void hook_glClearNamedFramebufferfv(GLuint framebuffer, GLenum buffer, GLint index,
                                    const GLfloat* value) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, ClearNamedFramebufferfv, PFNGLCLEARNAMEDFRAMEBUFFERFVPROC,
                      glClearNamedFramebufferfv);
  if (real) real(ours(c, framebuffer), buffer, index, value);
}

void hook_glClearNamedFramebufferiv(GLuint framebuffer, GLenum buffer, GLint index,
                                    const GLint* value) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, ClearNamedFramebufferiv, PFNGLCLEARNAMEDFRAMEBUFFERIVPROC,
                      glClearNamedFramebufferiv);
  if (real) real(ours(c, framebuffer), buffer, index, value);
}

void hook_glClearNamedFramebufferuiv(GLuint framebuffer, GLenum buffer, GLint index,
                                     const GLuint* value) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, ClearNamedFramebufferuiv, PFNGLCLEARNAMEDFRAMEBUFFERUIVPROC,
                      glClearNamedFramebufferuiv);
  if (real) real(ours(c, framebuffer), buffer, index, value);
}

void hook_glClearNamedFramebufferfi(GLuint framebuffer, GLenum buffer, GLint index, GLfloat depth,
                                    GLint stencil) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, ClearNamedFramebufferfi, PFNGLCLEARNAMEDFRAMEBUFFERFIPROC,
                      glClearNamedFramebufferfi);
  if (real) real(ours(c, framebuffer), buffer, index, depth, stencil);
}

GLenum hook_glCheckNamedFramebufferStatus(GLuint framebuffer, GLenum target) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, CheckNamedFramebufferStatus, PFNGLCHECKNAMEDFRAMEBUFFERSTATUSPROC,
                      glCheckNamedFramebufferStatus);
  return real ? real(ours(c, framebuffer), target) : 0;
}

namespace {

// Direct state access to framebuffer 0's draw and read buffers (ARB and EXT: the same
// signatures): the window's names map onto ours.
void named_draw_buffer(ContextRecord* c, PFNGLNAMEDFRAMEBUFFERDRAWBUFFERPROC draw,
                       GLuint framebuffer, GLenum buffer) {
  if (!c || framebuffer != 0) return draw(framebuffer, buffer);
  if (buffer == GL_NONE || is_window_buffer(buffer, c->format.double_buffered)) {
    draw(c->framebuffer.name(), buffer == GL_NONE ? GL_NONE : GL_COLOR_ATTACHMENT0);
    c->program.draw_buffer = buffer;
  } else {
    draw(c->framebuffer.name(), GL_FRONT_LEFT);  // the error the window would raise
  }
}

void named_draw_buffers(ContextRecord* c, PFNGLNAMEDFRAMEBUFFERDRAWBUFFERSPROC draw,
                        GLuint framebuffer, GLsizei n, const GLenum* buffers) {
  if (!c || framebuffer != 0 || n != 1 || !buffers) return draw(ours(c, framebuffer), n, buffers);
  const GLenum b = buffers[0];
  if (b != GL_NONE && b != GL_FRONT_LEFT && !(b == GL_BACK_LEFT && c->format.double_buffered))
    return draw(c->framebuffer.name(), n, buffers);
  const GLenum mapped = b == GL_NONE ? GL_NONE : GL_COLOR_ATTACHMENT0;
  draw(c->framebuffer.name(), 1, &mapped);
  c->program.draw_buffer = b;
}

void named_read_buffer(ContextRecord* c, PFNGLNAMEDFRAMEBUFFERREADBUFFERPROC read,
                       GLuint framebuffer, GLenum buffer) {
  if (!c || framebuffer != 0) return read(framebuffer, buffer);
  if (buffer == GL_NONE || is_window_buffer(buffer, c->format.double_buffered)) {
    read(c->framebuffer.name(), buffer == GL_NONE ? GL_NONE : GL_COLOR_ATTACHMENT0);
    c->program.read_buffer = buffer;
  } else {
    read(c->framebuffer.name(), GL_FRONT_LEFT);
  }
}

}  // namespace

void hook_glNamedFramebufferDrawBuffer(GLuint framebuffer, GLenum buffer) {
  ContextRecord* c = redirected();
  auto draw = GL_REAL(c, NamedFramebufferDrawBuffer, PFNGLNAMEDFRAMEBUFFERDRAWBUFFERPROC,
                      glNamedFramebufferDrawBuffer);
  if (draw) named_draw_buffer(c, draw, framebuffer, buffer);
}

void hook_glNamedFramebufferDrawBuffers(GLuint framebuffer, GLsizei n, const GLenum* buffers) {
  ContextRecord* c = redirected();
  auto draw = GL_REAL(c, NamedFramebufferDrawBuffers, PFNGLNAMEDFRAMEBUFFERDRAWBUFFERSPROC,
                      glNamedFramebufferDrawBuffers);
  if (draw) named_draw_buffers(c, draw, framebuffer, n, buffers);
}

void hook_glNamedFramebufferReadBuffer(GLuint framebuffer, GLenum buffer) {
  ContextRecord* c = redirected();
  auto read = GL_REAL(c, NamedFramebufferReadBuffer, PFNGLNAMEDFRAMEBUFFERREADBUFFERPROC,
                      glNamedFramebufferReadBuffer);
  if (read) named_read_buffer(c, read, framebuffer, buffer);
}

void hook_glFramebufferDrawBufferEXT(GLuint framebuffer, GLenum buffer) {
  auto draw = GL_EXT_REAL(PFNGLNAMEDFRAMEBUFFERDRAWBUFFERPROC, glFramebufferDrawBufferEXT);
  if (draw) named_draw_buffer(redirected(), draw, framebuffer, buffer);
}

void hook_glFramebufferDrawBuffersEXT(GLuint framebuffer, GLsizei n, const GLenum* buffers) {
  auto draw = GL_EXT_REAL(PFNGLNAMEDFRAMEBUFFERDRAWBUFFERSPROC, glFramebufferDrawBuffersEXT);
  if (draw) named_draw_buffers(redirected(), draw, framebuffer, n, buffers);
}

void hook_glFramebufferReadBufferEXT(GLuint framebuffer, GLenum buffer) {
  auto read = GL_EXT_REAL(PFNGLNAMEDFRAMEBUFFERREADBUFFERPROC, glFramebufferReadBufferEXT);
  if (read) named_read_buffer(redirected(), read, framebuffer, buffer);
}

// EXT direct state access asks framebuffer 0 for the draw and read buffers the program set.
void hook_glGetFramebufferParameterivEXT(GLuint framebuffer, GLenum pname, GLint* data) {
  ContextRecord* c = redirected();
  auto real = GL_EXT_REAL(void (*)(GLuint, GLenum, GLint*), glGetFramebufferParameterivEXT);
  if (!real) return;
  const bool draw = pname == GL_DRAW_BUFFER || pname == GL_DRAW_BUFFER0;
  if (c && framebuffer == 0 && data && (draw || pname == GL_READ_BUFFER)) {
    *data = static_cast<GLint>(draw ? c->program.draw_buffer : c->program.read_buffer);
  } else if (c && framebuffer == 0 && data && pname > GL_DRAW_BUFFER0 &&
             pname <= GL_DRAW_BUFFER15) {
    *data = GL_NONE;
  } else {
    real(framebuffer, pname, data);
  }
}

// The parameters a default framebuffer answers (GL 4.5, table 23.74) as the window would; the
// ones only framebuffer objects have raise the error they raise on the window.
void hook_glGetFramebufferParameteriv(GLenum target, GLenum pname, GLint* data) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, GetFramebufferParameteriv, PFNGLGETFRAMEBUFFERPARAMETERIVPROC,
                      glGetFramebufferParameteriv);
  if (!real) return;
  const bool target_ok =
      target == GL_FRAMEBUFFER || target == GL_DRAW_FRAMEBUFFER || target == GL_READ_FRAMEBUFFER;
  const GLuint logical = !c                              ? 1
                         : target == GL_READ_FRAMEBUFFER ? c->program.logical_read
                                                         : c->program.logical_draw;
  if (!c || !target_ok || logical != 0 || !data) return real(target, pname, data);
  // Only OpenGL 4.5 answers these for a default framebuffer; before, and in ES, asking one is
  // an error.
  if (c->gles || !c->app_gl.VERSION_4_5) return raise_program_error(*c, GL_INVALID_OPERATION);
  switch (pname) {
    case GL_DOUBLEBUFFER:
    case GL_STEREO:
    case GL_SAMPLES:
    case GL_SAMPLE_BUFFERS:
    case GL_IMPLEMENTATION_COLOR_READ_FORMAT:
    case GL_IMPLEMENTATION_COLOR_READ_TYPE: {
      GLint64 value = 0;
      spoofed(*c, pname, value);  // sets the window's value whichever binding it is for
      *data = static_cast<GLint>(value);
      return;
    }
    case GL_FRAMEBUFFER_DEFAULT_WIDTH:
    case GL_FRAMEBUFFER_DEFAULT_HEIGHT:
    case GL_FRAMEBUFFER_DEFAULT_LAYERS:
    case GL_FRAMEBUFFER_DEFAULT_SAMPLES:
    case GL_FRAMEBUFFER_DEFAULT_FIXED_SAMPLE_LOCATIONS:
      raise_program_error(*c, GL_INVALID_OPERATION);
      return;
    default:
      real(target, pname, data);  // GL_INVALID_ENUM, as on the window
  }
}

namespace {

// The attribute stack's depth: a push that overflows, one compiled into a display list, or a
// pop that underflows changes nothing, and lists called later push and pop without us.
GLint attrib_stack_depth(ContextRecord* c) {
  auto get = GL_REAL(c, GetIntegerv, PFNGLGETINTEGERVPROC, glGetIntegerv);
  constexpr GLenum kAttribStackDepth = 0x0BB0;  // compatibility only: not in our loader
  GLint depth = -1;
  if (get) get(kAttribStackDepth, &depth);
  return depth;
}

}  // namespace

// The attribute stack restores draw and read buffers: the program's names for them follow.
// Only pushes that took are recorded, and a pop restores our record only if it pops that push.
void hook_glPushAttrib(GLbitfield mask) {
  ContextRecord* c = redirected();
  auto push = REAL_AS(void (*)(GLbitfield), glPushAttrib);
  if (!push) return;
  if (!c || !c->compatibility) return push(mask);  // no stack: the program's error
  const GLint before = attrib_stack_depth(c);
  push(mask);
  const GLint after = attrib_stack_depth(c);
  if (before >= 0 && after == before + 1)
    c->program.attrib_stack.push_back({mask, c->program.draw_buffer, c->program.read_buffer,
                                       c->program.clamp_vertex, c->program.clamp_fragment, after});
}

void hook_glPopAttrib() {
  ContextRecord* c = redirected();
  auto pop = REAL_AS(void (*)(), glPopAttrib);
  if (!pop) return;
  if (!c || !c->compatibility) return pop();
  const GLint before = attrib_stack_depth(c);
  pop();
  // Entries above the one popped were pushed where we did not see them (a display list).
  while (!c->program.attrib_stack.empty() && c->program.attrib_stack.back().depth > before)
    c->program.attrib_stack.pop_back();
  if (c->program.attrib_stack.empty() || c->program.attrib_stack.back().depth != before ||
      attrib_stack_depth(c) != before - 1)
    return;
  const ProgramState::PushedBuffers pushed = c->program.attrib_stack.back();
  c->program.attrib_stack.pop_back();
  if (pushed.mask & GL_COLOR_BUFFER_BIT) c->program.draw_buffer = pushed.draw_buffer;
  // Compatibility-only groups: the read buffer, and where each clamp is saved.
  constexpr GLbitfield kPixelModeBit = 0x20, kLightingBit = 0x40, kEnableBit = 0x2000;
  if (pushed.mask & kPixelModeBit) c->program.read_buffer = pushed.read_buffer;
  const bool vertex = pushed.mask & (kLightingBit | kEnableBit);
  const bool fragment = pushed.mask & (GL_COLOR_BUFFER_BIT | kEnableBit);
  if (vertex) c->program.clamp_vertex = pushed.clamp_vertex;
  if (fragment) c->program.clamp_fragment = pushed.clamp_fragment;
  // The stack put back the clamping of the push, ours or the program's: set what holds now.
  if (c->compatibility && (vertex || fragment)) set_clamping(*c, c->program.clamp_off);
}

namespace {

// The program's clamping is its own to set; while it draws into its window ours (off) holds
// and its values wait until it binds one of its framebuffers.
void clamp_color(ContextRecord* c, PFNGLCLAMPCOLORPROC clamp_color, GLenum target, GLenum clamp) {
  const bool valid = clamp == GL_TRUE || clamp == GL_FALSE || clamp == GL_FIXED_ONLY;
  if (!c || !c->compatibility || !valid ||
      (target != kClampVertexColor && target != kClampFragmentColor))
    return clamp_color(target, clamp);  // the read clamp, or the error the call raises
  (target == kClampVertexColor ? c->program.clamp_vertex : c->program.clamp_fragment) =
      static_cast<GLint>(clamp);
  if (!c->program.clamp_off) clamp_color(target, clamp);
}

}  // namespace

void hook_glClampColor(GLenum target, GLenum clamp) {
  ContextRecord* c = redirected();
  auto real = GL_REAL(c, ClampColor, PFNGLCLAMPCOLORPROC, glClampColor);
  if (real) clamp_color(c, real, target, clamp);
}

void hook_glClampColorARB(GLenum target, GLenum clamp) {
  ContextRecord* c = redirected();
  auto real = GL_EXT_REAL(PFNGLCLAMPCOLORPROC, glClampColorARB);
  if (real) clamp_color(c, real, target, clamp);
}

// A program that resized its window sets the new viewport before drawing the frame: the moment
// to follow the resize (VirtualGL's choice too). Only a full-window viewport of a size other
// than ours asks the window its size.
void hook_glViewport(GLint x, GLint y, GLsizei width, GLsizei height) {
  ContextRecord* c = redirected();
  auto viewport = GL_REAL(c, Viewport, PFNGLVIEWPORTPROC, glViewport);
  if (c && x == 0 && y == 0) {
    try {
      follow_viewport(*c, width, height);
    } catch (...) {
    }
  }
  if (viewport) viewport(x, y, width, height);
}

namespace {

// Before the real clear: a resized window gets its new size first (once a frame).
void before_clear(ContextRecord* c) {
  if (!c || c->size_checks.asked_at_clear) return;
  try {
    follow_drawable_at_clear(*c);
  } catch (...) {
  }
}

}  // namespace

void hook_glClear(GLbitfield mask) {
  ContextRecord* c = redirected();
  before_clear(c);
  if (auto clear = GL_REAL(c, Clear, PFNGLCLEARPROC, glClear)) clear(mask);
}

void hook_glClearBufferfv(GLenum buffer, GLint index, const GLfloat* value) {
  ContextRecord* c = redirected();
  before_clear(c);
  if (auto clear = GL_REAL(c, ClearBufferfv, PFNGLCLEARBUFFERFVPROC, glClearBufferfv))
    clear(buffer, index, value);
}

void hook_glClearBufferiv(GLenum buffer, GLint index, const GLint* value) {
  ContextRecord* c = redirected();
  before_clear(c);
  if (auto clear = GL_REAL(c, ClearBufferiv, PFNGLCLEARBUFFERIVPROC, glClearBufferiv))
    clear(buffer, index, value);
}

void hook_glClearBufferuiv(GLenum buffer, GLint index, const GLuint* value) {
  ContextRecord* c = redirected();
  before_clear(c);
  if (auto clear = GL_REAL(c, ClearBufferuiv, PFNGLCLEARBUFFERUIVPROC, glClearBufferuiv))
    clear(buffer, index, value);
}

void hook_glClearBufferfi(GLenum buffer, GLint index, GLfloat depth, GLint stencil) {
  ContextRecord* c = redirected();
  before_clear(c);
  if (auto clear = GL_REAL(c, ClearBufferfi, PFNGLCLEARBUFFERFIPROC, glClearBufferfi))
    clear(buffer, index, depth, stencil);
}

GLenum hook_glGetError() {
  ContextRecord* c = current_context();
  if (c && !c->program.pending_errors.empty() && !RealCall::active()) {
    const GLenum e = c->program.pending_errors.front();
    c->program.pending_errors.erase(c->program.pending_errors.begin());
    return e;
  }
  auto real = GL_REAL(c, GetError, PFNGLGETERRORPROC, glGetError);
  return real ? real() : GL_NO_ERROR;
}

namespace {

// glFinish and glFlush end a frame where the window system says so (OSMesa), and a frame of
// front-buffer rendering to a window.
void frame_boundary(bool finish) {
  ContextRecord* c = redirected();
  if (!c) return;
  bool front = false;
  switch (c->system->flush_ends(finish)) {
    case WindowSystem::FlushEnds::Nothing:
      return;
    case WindowSystem::FlushEnds::Frame:
      break;
    case WindowSystem::FlushEnds::FrontBufferFrame: {
      if (c->gles || c->program.logical_draw != 0) return;
      const GLenum b = c->program.draw_buffer;
      if (b != GL_FRONT && b != GL_FRONT_LEFT && b != GL_FRONT_AND_BACK && b != GL_LEFT) return;
      front = true;
      break;
    }
  }
  try {
    present_frame(*c, front);
  } catch (...) {
  }
}

}  // namespace

void hook_glFinish() {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, Finish, PFNGLFINISHPROC, glFinish);
  if (real) real();
  if (!RealCall::active()) frame_boundary(true);
}

void hook_glFlush() {
  ContextRecord* c = current_context();
  auto real = GL_REAL(c, Flush, PFNGLFLUSHPROC, glFlush);
  if (real) real();
  if (!RealCall::active()) frame_boundary(false);
}

}  // namespace hdrshim
