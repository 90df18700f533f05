#include "redirect.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cstring>
#include <optional>

#include "frame_output.hpp"
#include "log.hpp"
#include "real.hpp"
#include "settings.hpp"

namespace hdrshim {

namespace {

const char* api_label(Api api) {
  return api == Api::Glx ? "GLX" : api == Api::Egl ? "EGL" : "OSMesa";
}

std::string context_label(const ContextRecord& c) {
  return std::string(api_label(c.api)) + " context " + std::to_string(c.number);
}

// Loads a glad instance for whatever context is current (any version), through `loader`.
bool load_any(GladGLContext& gl, tonemap::gpu::ProcLoader loader, bool& gles, int& version) {
  auto get_string = reinterpret_cast<const GLubyte* (*)(GLenum)>(loader("glGetString"));
  const char* text = get_string ? reinterpret_cast<const char*>(get_string(GL_VERSION)) : nullptr;
  if (!text) return false;
  gles = std::strncmp(text, "OpenGL ES", 9) == 0;
  const int loaded = gles ? gladLoadGLES2Context(&gl, loader) : gladLoadGLContext(&gl, loader);
  version = GLAD_VERSION_MAJOR(loaded) * 10 + GLAD_VERSION_MINOR(loaded);
  return loaded != 0;
}

GLenum color_format() {
  return settings().precision == tonemap::gpu::Precision::Fp32 ? GL_RGBA32F : GL_RGBA16F;
}

}  // namespace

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

namespace {

// Clears our new buffers with the state clears obey set to let them through, then puts
// that state back: a new buffer's contents are undefined.
void clear_new_buffers(ContextRecord& c) {
  GladGLContext& gl = c.app_gl;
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
  if (c.format.depth > 0 && c.format.stencil > 0) {
    gl.ClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
  } else if (c.format.depth > 0) {
    const GLfloat one = 1.0f;
    gl.ClearBufferfv(GL_DEPTH, 0, &one);
  } else if (c.format.stencil > 0) {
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

// Creates our framebuffer, or gives its buffers a new size, in the program's context; what
// the program has bound stays bound.
bool ensure_framebuffer(ContextRecord& c, int width, int height) {
  if (settings().fault == Fault::Framebuffer) return false;
  GladGLContext& gl = c.app_gl;
  ErrorStash stash(c);
  GLint texture = 0, renderbuffer = 0, draw = 0, read = 0, unpack = 0;
  gl.GetIntegerv(GL_TEXTURE_BINDING_2D, &texture);
  gl.GetIntegerv(GL_RENDERBUFFER_BINDING, &renderbuffer);
  gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  gl.GetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &unpack);
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);

  if (!c.color) gl.GenTextures(1, &c.color);
  gl.BindTexture(GL_TEXTURE_2D, c.color);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  gl.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(color_format()), width, height, 0, GL_RGBA,
                GL_FLOAT, nullptr);
  // A multisampled visual gets multisampled buffers with as many samples as allowed.
  GLint max_samples = 0;
  if (c.format.samples > 1) gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  c.samples = std::min(c.format.samples, static_cast<int>(max_samples));
  if (c.samples > 1) {
    if (!c.color_multisample) gl.GenRenderbuffers(1, &c.color_multisample);
    gl.BindRenderbuffer(GL_RENDERBUFFER, c.color_multisample);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, c.samples, color_format(), width, height);
  }
  GLenum ds_format = 0, ds_attachment = 0;
  const bool has_depth_stencil = depth_stencil_format(c.format, ds_format, ds_attachment);
  if (has_depth_stencil) {
    if (!c.depth_stencil) gl.GenRenderbuffers(1, &c.depth_stencil);
    gl.BindRenderbuffer(GL_RENDERBUFFER, c.depth_stencil);
    if (c.samples > 1) {
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, c.samples, ds_format, width, height);
    } else {
      gl.RenderbufferStorage(GL_RENDERBUFFER, ds_format, width, height);
    }
  }
  if (!c.framebuffer) gl.GenFramebuffers(1, &c.framebuffer);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, c.framebuffer);
  // Re-attached after every resize: a context sees new storage of an attachment only then.
  if (c.samples > 1) {
    gl.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                               c.color_multisample);
  } else {
    gl.FramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, c.color, 0);
  }
  if (has_depth_stencil)
    gl.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, ds_attachment, GL_RENDERBUFFER,
                               c.depth_stencil);
  GLenum status = gl.CheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
  if (status == GL_FRAMEBUFFER_COMPLETE) clear_new_buffers(c);
  if (status == GL_FRAMEBUFFER_COMPLETE && c.samples > 1) {
    // Where reads of the window resolve to, in the program's context.
    if (!c.resolve_framebuffer) gl.GenFramebuffers(1, &c.resolve_framebuffer);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, c.resolve_framebuffer);
    gl.FramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, c.color, 0);
    status = gl.CheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
  }

  gl.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(texture));
  gl.BindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(renderbuffer));
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw));
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read));
  gl.BindBuffer(GL_PIXEL_UNPACK_BUFFER, static_cast<GLuint>(unpack));
  if (stash.failed() || status != GL_FRAMEBUFFER_COMPLETE) return false;
  c.width = width;
  c.height = height;
  log(LogLevel::Debug, context_label(c) + ": " + std::to_string(width) + "x" +
                           std::to_string(height) + " float framebuffer");
  return true;
}

// Binds ours wherever the program believes the default framebuffer is bound.
void redirect(ContextRecord& c) {
  GladGLContext& gl = c.app_gl;
  ErrorStash stash(c);
  GLint draw = 0, read = 0;
  gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  c.logical_draw = static_cast<GLuint>(draw);
  c.logical_read = static_cast<GLuint>(read);
  if (draw == 0) {
    GLint buffer = GL_BACK;
    gl.GetIntegerv(c.gles ? GL_DRAW_BUFFER0 : GL_DRAW_BUFFER, &buffer);
    c.draw_buffer = static_cast<GLenum>(buffer);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, c.framebuffer);
  }
  if (read == 0) {
    GLint buffer = GL_BACK;
    gl.GetIntegerv(GL_READ_BUFFER, &buffer);
    c.read_buffer = static_cast<GLenum>(buffer);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, c.framebuffer);
  }
  if (c.compatibility && !c.clamp_off) {  // what is set now is the program's clamping
    gl.GetIntegerv(kClampVertexColor, &c.clamp_vertex);
    gl.GetIntegerv(kClampFragmentColor, &c.clamp_fragment);
  }
  c.redirected = true;
  follow_clamping(c);
}

// The program's own colour clamping, back.
void restore_clamping(ContextRecord& c) {
  if (!c.clamp_off) return;
  set_clamping(c, false);
  c.clamp_off = false;
}

// Gives the program the real framebuffer 0 back wherever it believes it is bound, with the
// draw and read buffers it asked for.
void unredirect(ContextRecord& c) {
  if (!c.redirected) return;
  GladGLContext& gl = c.app_gl;
  ErrorStash stash(c);
  restore_clamping(c);
  if (c.logical_draw == 0) {
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    if (c.gles) {
      gl.DrawBuffers(1, &c.draw_buffer);
    } else {
      gl.DrawBuffer(c.draw_buffer);
    }
  }
  if (c.logical_read == 0) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    gl.ReadBuffer(c.read_buffer);
  }
  c.redirected = false;
}

bool srgb_input(ContextRecord& c) {
  switch (settings().input) {
    case InputEncoding::Linear:
      return false;
    case InputEncoding::Srgb:
      return true;
    default:
      break;
  }
  // A program that enabled GL_FRAMEBUFFER_SRGB writes linear values for the hardware to
  // encode; one that did not writes display values.
  if (c.gles) return !c.egl_srgb_surface;
  ErrorStash stash(c);
  return !c.app_gl.IsEnabled(GL_FRAMEBUFFER_SRGB);
}

double seconds_between(std::chrono::steady_clock::time_point a,
                       std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Runs `f`, keeping its wall-clock milliseconds in `ms`.
template <typename F>
bool timed(double& ms, F f) {
  const auto start = std::chrono::steady_clock::now();
  const bool ok = f();
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return ok;
}

// The multisampled frame into `color`, where the pipeline reads it.
void resolve_in_private(ContextRecord& c) {
  GladGLContext& gl = c.private_gl;
  if (!c.private_read_framebuffer) gl.GenFramebuffers(1, &c.private_read_framebuffer);
  if (!c.private_draw_framebuffer) gl.GenFramebuffers(1, &c.private_draw_framebuffer);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, c.private_read_framebuffer);
  gl.FramebufferRenderbuffer(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                             c.color_multisample);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, c.private_draw_framebuffer);
  gl.FramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, c.color, 0);
  gl.BlitFramebuffer(0, 0, c.width, c.height, 0, 0, c.width, c.height, GL_COLOR_BUFFER_BIT,
                     GL_NEAREST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
}

// The frame in the private context: the pipeline into the drawable, captures, statistics,
// then the real swap.
void run_private(ContextRecord& c, GLsync fence, bool srgb, bool front) {
  const Settings& s = settings();
  if (!c.private_gl.Finish) {
    bool gles = false;
    int version = 0;
    if (!load_any(c.private_gl, c.system->loader(), gles, version))
      throw tonemap::gpu::GpuError("cannot load the private context's GL functions");
  }
  if (fence) c.private_gl.WaitSync(fence, 0, GL_TIMEOUT_IGNORED);
  if (!c.pipeline) {
    if (s.fault == Fault::Pipeline)
      throw tonemap::gpu::GpuError("forced failure (HDRSHIM_FAULT=pipeline)");
    c.pipeline = tonemap::gpu::Pipeline::create(c.system->loader());
    c.pipeline->set_parameters(s.params, s.adaptation, s.precision, s.blur);
    if (!s.stats_path.empty() || !s.capture_dir.empty()) c.pipeline->set_timing(true);
    log(LogLevel::Info, context_label(c) + ": tone mapping " + std::to_string(c.width) + "x" +
                            std::to_string(c.height) + ", " + s.params.zones_text() + " zones");
  }
  c.pipeline->set_input_encoding(srgb);
  if (c.samples > 1) resolve_in_private(c);
  const auto now = std::chrono::steady_clock::now();
  const bool first = c.frames == 0;
  const double dt = s.fixed_dt.value_or(first ? 0.0 : seconds_between(c.last_present, now));
  c.last_present = now;
  if (front) c.private_gl.DrawBuffer(GL_FRONT);
  c.pipeline->process_texture(
      c.color, c.width, c.height, dt, first, 0,
      s.dither ? tonemap::gpu::Encoding::SrgbDither : tonemap::gpu::Encoding::Srgb,
      static_cast<unsigned>(c.frames));
  if (!s.stats_path.empty() || capture_wanted(c)) {
    const nlohmann::json statistics = frame_statistics(c, dt, srgb);
    write_statistics_line(statistics);
    if (capture_wanted(c)) capture_frame(c, statistics, front);
  }
  if (front) {
    c.private_gl.Flush();
    c.private_gl.DrawBuffer(GL_BACK);
  } else {
    c.system->present(c);
  }
  ++c.frames;
}

}  // namespace

ScissorOff::ScissorOff(const GladGLContext& gl)
    : gl_(gl), indexed_(gl.VERSION_4_1 && gl.IsEnabledi && gl.Enablei && gl.Disablei) {
  was_ = indexed_ ? gl_.IsEnabledi(GL_SCISSOR_TEST, 0) : gl_.IsEnabled(GL_SCISSOR_TEST);
  if (indexed_) {
    gl_.Disablei(GL_SCISSOR_TEST, 0);
  } else {
    gl_.Disable(GL_SCISSOR_TEST);
  }
}

ScissorOff::~ScissorOff() {
  if (!was_) return;
  if (indexed_) {
    gl_.Enablei(GL_SCISSOR_TEST, 0);
  } else {
    gl_.Enable(GL_SCISSOR_TEST);
  }
}

ErrorStash::ErrorStash(ContextRecord& c) : c_(c) {
  if (!c_.app_gl.GetError) return;
  for (int i = 0; i < 16; ++i) {
    const GLenum e = c_.app_gl.GetError();
    if (e == GL_NO_ERROR) break;
    raise_program_error(c_, e);
  }
}

void raise_program_error(ContextRecord& c, GLenum error) {
  // GL keeps one flag per code: a code already pending is not queued twice.
  if (std::find(c.pending_errors.begin(), c.pending_errors.end(), error) == c.pending_errors.end())
    c.pending_errors.push_back(error);
}

bool ErrorStash::failed() {
  if (!c_.app_gl.GetError) return false;
  bool any = false;
  for (int i = 0; i < 16 && c_.app_gl.GetError() != GL_NO_ERROR; ++i) any = true;
  return any;
}

ErrorStash::~ErrorStash() {
  failed();
}

bool load_program_gl(ContextRecord& c) {
  if (c.app_gl_loaded) return true;
  int version = 0;
  if (!load_any(c.app_gl, c.system->loader(), c.gles, version)) return false;
  if (version < 30) {
    log_once(LogLevel::Warn, "version" + std::to_string(c.number),
             context_label(c) + " is OpenGL " + (c.gles ? "ES " : "") +
                 std::to_string(version / 10) + "." + std::to_string(version % 10) +
                 ", below the 3.0 the redirection needs; it runs without tone mapping");
    c.app_gl = GladGLContext{};
    return false;
  }
  c.compatibility = false;
  if (!c.gles) {
    GLint mask = 0;
    if (version >= 32) {
      ErrorStash stash(c);
      c.app_gl.GetIntegerv(GL_CONTEXT_PROFILE_MASK, &mask);
    }
    c.compatibility = version < 32 || (mask & GL_CONTEXT_COMPATIBILITY_PROFILE_BIT) != 0;
  }
  const tonemap::gpu::ProcLoader loader = c.system->loader();
  c.bind_framebuffer_ext =
      reinterpret_cast<PFNGLBINDFRAMEBUFFERPROC>(loader("glBindFramebufferEXT"));
  c.delete_framebuffers_ext =
      reinterpret_cast<PFNGLDELETEFRAMEBUFFERSPROC>(loader("glDeleteFramebuffersEXT"));
  c.app_gl_loaded = true;
  return true;
}

namespace {

// Whether the drawable's window title matches HDRSHIM_WINDOW_TITLE; windows without a title
// the window system can tell (EGL, OSMesa) always do. Said once per drawable.
bool title_matches(ContextRecord& c, const std::string& pattern) {
  if (pattern == "*") return true;
  const std::optional<std::string> title = c.system->window_title(c);
  const bool matches = !title || fnmatch(pattern.c_str(), title->c_str(), 0) == 0;
  if (title && c.title_checked_drawable != c.draw) {
    c.title_checked_drawable = c.draw;
    log(LogLevel::Info, std::string(c.system->name()) + " window \"" + *title + "\" " +
                            (matches ? "matches" : "does not match") + " HDRSHIM_WINDOW_TITLE" +
                            (matches ? "" : ": left alone"));
  }
  return matches;
}

}  // namespace

void on_made_current(ContextRecord& c, bool window) {
  const Settings& s = settings();
  if (!s.enabled || c.pass_through || c.destroyed) return;
  if (!load_program_gl(c)) {
    c.pass_through = true;
    return;
  }
  if (!window) {
    unredirect(c);
    return;
  }
  int width = 0, height = 0;
  if (!c.system->drawable_size(c, width, height) || width <= 0 || height <= 0 ||
      width < s.min_width || height < s.min_height) {
    unredirect(c);  // no drawable size, or smaller than HDRSHIM_MIN_SIZE: left alone
    return;
  }
  if (!title_matches(c, s.window_title)) {
    unredirect(c);  // a splash, launcher or menu window HDRSHIM_WINDOW_TITLE leaves alone
    return;
  }
  // Only a window that is tone-mapped costs a private context.
  if (!c.private_context) {
    if (s.fault == Fault::PrivateContext || !c.system->create_private(c)) {
      fall_back(c, "cannot create the private context that runs the tone mapping");
      return;
    }
  }
  if (!c.framebuffer || width != c.width || height != c.height) {
    if (!ensure_framebuffer(c, width, height)) {
      fall_back(c, "cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                       " float framebuffer");
      return;
    }
  }
  if (!c.redirected) redirect(c);
}

namespace {

// A drawable of a new size: ours follows, or the context falls back (pass-through).
void resize_or_fall_back(ContextRecord& c, int width, int height) {
  if (!ensure_framebuffer(c, width, height))
    fall_back(c, "cannot resize the float framebuffer to " + std::to_string(width) + "x" +
                     std::to_string(height));
}

}  // namespace

bool present_frame(ContextRecord& c, bool front) {
  if (!c.redirected) return false;
  const auto start = std::chrono::steady_clock::now();
  struct Elapsed {  // the whole frame boundary, reported with the next frame
    ContextRecord& c;
    std::chrono::steady_clock::time_point start;
    ~Elapsed() {
      c.frame_boundary_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
    }
  } elapsed{c, start};
  const Settings& s = settings();
  const bool srgb = srgb_input(c);
  // The drawable now: after a resize the frame was drawn at the old size (ours follows from
  // the next frame), and only what overlaps shows.
  int width = c.width, height = c.height;
  c.system->drawable_size(c, width, height);
  c.viewport_asked_width = c.viewport_asked_height = -1;  // a new frame may ask again
  c.size_asked_at_clear = false;
  c.shown_width = std::min(width, c.width);
  c.shown_height = std::min(height, c.height);
  GLsync fence =
      c.app_gl.FenceSync ? c.app_gl.FenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0) : nullptr;
  c.app_gl.Flush();
  std::string failure;
  bool presented = false;
  if (s.fault == Fault::Present) {
    failure = "forced failure (HDRSHIM_FAULT=present)";
  } else if (!timed(c.switch_to_private_ms, [&] { return c.system->make_private_current(c); })) {
    failure = "cannot make the private context current on the drawable";
  } else {
    try {
      run_private(c, fence, srgb, front);
      presented = true;
    } catch (const std::exception& e) {
      failure = e.what();
    } catch (...) {
      failure = "unknown error";
    }
    if (!presented && c.pipeline) {
      c.pipeline.reset();  // its private context is still current here
    }
    timed(c.switch_back_ms, [&] {
      c.system->make_program_current(c);
      return true;
    });
  }
  if (fence) c.app_gl.DeleteSync(fence);
  if (!presented) {
    fall_back(c, failure);
    return false;
  }
  if (width > 0 && height > 0 && (width != c.width || height != c.height))
    resize_or_fall_back(c, width, height);
  return true;
}

bool compiling_display_list(ContextRecord& c) {
  if (!c.compatibility) return false;
  constexpr GLenum kListIndex = 0x0B33;  // GL_LIST_INDEX, compatibility only
  GLint list = 0;
  c.app_gl.GetIntegerv(kListIndex, &list);
  return list != 0;
}

void follow_viewport(ContextRecord& c, int width, int height) {
  if (!c.redirected || c.logical_draw != 0 || (width == c.width && height == c.height)) return;
  if (compiling_display_list(c)) return;  // glViewport is compiled, not run, and so would ours be
  // A program that keeps a viewport smaller than its window asks once per frame, not per call.
  if (width == c.viewport_asked_width && height == c.viewport_asked_height) return;
  c.viewport_asked_width = width;
  c.viewport_asked_height = height;
  int w = 0, h = 0;
  if (!c.system->drawable_size(c, w, h) || w != width || h != height) return;
  resize_or_fall_back(c, w, h);
}

bool present_if_redirected(ContextRecord* c) {
  if (RealCall::active() || !c || !c->redirected) return false;
  try {
    return present_frame(*c);
  } catch (...) {
    return false;
  }
}

void follow_drawable_at_clear(ContextRecord& c) {
  if (!c.redirected || c.logical_draw != 0 || c.size_asked_at_clear) return;
  if (compiling_display_list(c)) return;  // the clear is compiled, and so would our calls be
  c.size_asked_at_clear = true;
  int w = 0, h = 0;
  if (!c.system->drawable_size(c, w, h) || w <= 0 || h <= 0 || (w == c.width && h == c.height))
    return;
  resize_or_fall_back(c, w, h);
}

void fall_back(ContextRecord& c, const std::string& why) {
  log_once(LogLevel::Warn, "fallback" + std::to_string(c.number),
           context_label(c) + ": " + why + "; it runs without tone mapping from now on");
  c.pass_through = true;
  if (c.redirected) {
    GladGLContext& gl = c.app_gl;
    ErrorStash stash(c);
    // What the frame holds so far goes to the real framebuffer, so no frame is lost.
    std::optional<ScissorOff> scissor(std::in_place, gl);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, c.framebuffer);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    if (c.gles) {
      gl.DrawBuffers(1, &c.draw_buffer);
    } else {
      gl.DrawBuffer(c.draw_buffer);
    }
    gl.BlitFramebuffer(0, 0, c.width, c.height, 0, 0, c.width, c.height, GL_COLOR_BUFFER_BIT,
                       GL_NEAREST);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    gl.ReadBuffer(c.read_buffer);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, c.logical_draw);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, c.logical_read);
    scissor.reset();
    restore_clamping(c);
    c.redirected = false;
  }
  if (c.app_gl_loaded && (c.framebuffer || c.color || c.depth_stencil || c.color_multisample)) {
    ErrorStash stash(c);
    c.app_gl.DeleteFramebuffers(1, &c.framebuffer);
    c.app_gl.DeleteTextures(1, &c.color);
    c.app_gl.DeleteRenderbuffers(1, &c.depth_stencil);
    c.app_gl.DeleteRenderbuffers(1, &c.color_multisample);
    c.app_gl.DeleteFramebuffers(1, &c.resolve_framebuffer);
    c.app_gl.DeleteRenderbuffers(1, &c.resolve_depth_stencil);
    c.app_gl.DeleteFramebuffers(1, &c.bytes_framebuffer);
    c.app_gl.DeleteRenderbuffers(1, &c.bytes_color);
    c.framebuffer = c.color = c.depth_stencil = c.color_multisample = c.resolve_framebuffer = 0;
    c.resolve_depth_stencil = c.bytes_framebuffer = c.bytes_color = 0;
  }
  release_private(c);
}

void set_clamping(ContextRecord& c, bool off) {
  c.app_gl.ClampColor(kClampVertexColor, off ? GL_FALSE : static_cast<GLenum>(c.clamp_vertex));
  c.app_gl.ClampColor(kClampFragmentColor, off ? GL_FALSE : static_cast<GLenum>(c.clamp_fragment));
}

void follow_clamping(ContextRecord& c) {
  const bool off = c.redirected && c.compatibility && c.logical_draw == 0;
  if (off == c.clamp_off) return;
  set_clamping(c, off);
  c.clamp_off = off;
}

void release_private(ContextRecord& c) {
  if (c.pipeline) {
    c.pipeline->abandon();  // its objects go with the private context
    c.pipeline.reset();
  }
  if (c.private_context) c.system->destroy_private(c);
  c.private_context = nullptr;
  c.private_gl = GladGLContext{};
  c.capture_framebuffer = c.private_read_framebuffer = c.private_draw_framebuffer = 0;
}

void forget_context(void* handle) {
  ContextRecord* c = find_context(handle);
  if (!c) return;
  c->destroyed = true;  // before the count is read: a thread unbinding it now sees this
  if (c->bound_threads == 0 && claim_release(*c)) {
    release_private(*c);
    remove_context(c);
  }
}

void make_current_record(ContextRecord* next) {
  ContextRecord* unbound = switch_current(next);
  if (unbound && claim_release(*unbound)) {
    release_private(*unbound);
    remove_context(unbound);
  }
}

}  // namespace hdrshim
