#include "redirect.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "frame_output.hpp"
#include "gamma_ramp.hpp"
#include "hud.hpp"
#include "keys.hpp"
#include "log.hpp"
#include "real.hpp"
#include "scissor_off.hpp"
#include "settings.hpp"
#include "tonemap/parameters.hpp"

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

namespace {

// Creates our framebuffer, or gives its buffers a new size, in the program's context.
bool ensure_framebuffer(ContextRecord& c, int width, int height) {
  if (settings().fault == Fault::Framebuffer) return false;
  ErrorStash stash(c);
  const bool complete = c.framebuffer.resize(c.app_gl, c.format, color_format(), width, height);
  if (stash.failed() || !complete) return false;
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
  c.program.logical_draw = static_cast<GLuint>(draw);
  c.program.logical_read = static_cast<GLuint>(read);
  if (draw == 0) {
    GLint buffer = GL_BACK;
    gl.GetIntegerv(c.gles ? GL_DRAW_BUFFER0 : GL_DRAW_BUFFER, &buffer);
    c.program.draw_buffer = static_cast<GLenum>(buffer);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, c.framebuffer.name());
  }
  if (read == 0) {
    GLint buffer = GL_BACK;
    gl.GetIntegerv(GL_READ_BUFFER, &buffer);
    c.program.read_buffer = static_cast<GLenum>(buffer);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, c.framebuffer.name());
  }
  if (c.compatibility && !c.program.clamp_off) {  // what is set now is the program's clamping
    gl.GetIntegerv(kClampVertexColor, &c.program.clamp_vertex);
    gl.GetIntegerv(kClampFragmentColor, &c.program.clamp_fragment);
  }
  c.redirected = true;
  follow_clamping(c);
}

// The program's own colour clamping, back.
void restore_clamping(ContextRecord& c) {
  if (!c.program.clamp_off) return;
  set_clamping(c, false);
  c.program.clamp_off = false;
}

// Gives the program the real framebuffer 0 back wherever it believes it is bound, with the
// draw and read buffers it asked for.
void unredirect(ContextRecord& c) {
  if (!c.redirected) return;
  GladGLContext& gl = c.app_gl;
  ErrorStash stash(c);
  restore_clamping(c);
  if (c.program.logical_draw == 0) {
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    if (c.gles) {
      gl.DrawBuffers(1, &c.program.draw_buffer);
    } else {
      gl.DrawBuffer(c.program.draw_buffer);
    }
  }
  if (c.program.logical_read == 0) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    gl.ReadBuffer(c.program.read_buffer);
  }
  c.redirected = false;
}

InputDecision input_of(ContextRecord& c) {
  const InputEncoding input = settings().input;
  if (input == InputEncoding::Linear || input == InputEncoding::Srgb)
    return decide_input(input, false);
  // A program that enabled GL_FRAMEBUFFER_SRGB writes linear values for the hardware to
  // encode; one that did not writes display values.
  if (c.gles) return decide_input(input, !c.format.srgb_surface);
  ErrorStash stash(c);
  return decide_input(input, !c.app_gl.IsEnabled(GL_FRAMEBUFFER_SRGB));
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

// The parameters the pipeline runs on, in the program's units: with Reinhard's operators
// scaling every input value by HDRSHIM_INPUT_SCALE changes the picture only through the
// log-average's guard delta, which is absolute: log(delta + s Lw) = log s + log(delta / s + Lw)
// (the key's normalisation takes the log s away), so the frame is left as it is and delta
// divided instead; the statistics report luminances times s (frame_output.cpp).
tonemap::ToneMapParams scaled_params(const Settings& s, const InputDecision& input) {
  tonemap::ToneMapParams params = params_for(s, input);
  params.delta /= s.input_scale;
  // a / L̄w of the scaled frame is the pipeline's (on unscaled values) over the scale.
  params.max_lift *= s.input_scale;
  // An expanded frame comes back to the program's own picture at a / L̄w = white / peak.
  if (input.expand)
    params.max_lift =
        std::min(params.max_lift, s.expand_lift * s.expansion.white / s.expansion.peak);
  return params;
}

// The pipeline's parameters from the settings, at its creation and after each reload. An
// operator the pipeline refuses (values each valid alone that it cannot take together) leaves
// Reinhard's operator, with one warning: the program runs on.
void configure_pipeline(ContextRecord& c, const Settings& s, const InputDecision& input) {
  c.settings_generation = settings_generation();
  c.configured_input = input;
  c.pipeline->set_parameters(scaled_params(s, input), s.adaptation, s.precision, s.blur);
  c.pipeline->set_statistics_sampling(s.statistics_samples);
  try {
    if (s.fault == Fault::Operator && !s.operator_name.empty())
      throw tonemap::ParameterError("forced failure (HDRSHIM_FAULT=operator)");
    c.pipeline->set_operator(tonemap::gpu::SampledOperator::named(
        s.operator_name, s.operator_values, s.sampling, s.segments, s.input_scale));
    c.tone_operator = s.operator_name.empty() ? "reinhard" : s.operator_name;
  } catch (const std::invalid_argument& e) {
    c.tone_operator = "reinhard";
    log_once(
        LogLevel::Warn, "operator " + s.operator_name,
        "HDRSHIM_OPERATOR=" + s.operator_name + " is refused (" + e.what() + "); using reinhard");
    c.pipeline->set_operator({});
  }
}

}  // namespace

std::string tone_operator_text(const ContextRecord& c, const Settings& s) {
  if (c.tone_operator != "reinhard") {
    return c.tone_operator + ", " + std::to_string(s.sampling.samples) + " " +
           std::string(tonemap::sampling::strategy_name(s.sampling.strategy)) + " samples";
  }
  if (!s.params.auto_zones && s.params.zones == 0) return "reinhard global";
  return "reinhard local, " + s.params.zones_text() + " zones";
}

namespace {

// The frame in the private context: the pipeline into the drawable, captures, statistics,
// then the real swap.
void run_private(ContextRecord& c, GLsync fence, const InputDecision& input, bool front) {
  reload_settings_if_changed();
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
    configure_pipeline(c, s, input);
    if (!s.stats_path.empty() || !s.capture_dir.empty()) c.pipeline->set_timing(true);
    log(LogLevel::Info,
        context_label(c) + ": tone mapping " + std::to_string(c.framebuffer.width()) + "x" +
            std::to_string(c.framebuffer.height()) + ", " + tone_operator_text(c, s));
  }
  if (c.settings_generation != settings_generation()) {  // a config file changed
    configure_pipeline(c, s, input);
    c.ramp_generation = 0;  // HDRSHIM_GAMMA_RAMP may have changed
    if (s.gamma_ramp != GammaRampMode::Input) c.pipeline->set_gamma_ramp({});
  } else if (c.configured_input != input) {  // the program switched GL_FRAMEBUFFER_SRGB
    configure_pipeline(c, s, input);
  }
  c.pipeline->set_input_encoding(input.srgb);
  c.pipeline->set_expansion(input.expand ? std::optional<tonemap::Expansion>(s.expansion)
                                         : std::nullopt);
  if (s.gamma_ramp == GammaRampMode::Input && program_ramp_generation() != c.ramp_generation) {
    c.ramp_generation = program_ramp_generation();
    c.pipeline->set_gamma_ramp(program_ramp());
  }
  if (c.framebuffer.samples() > 1) c.framebuffer.resolve_in_private(c.private_gl);
  const auto now = std::chrono::steady_clock::now();
  const bool first = c.timing.frames == 0;
  const double dt = s.fixed_dt.value_or(first ? 0.0 : seconds_between(c.timing.last_present, now));
  c.timing.last_present = now;
  if (front) c.private_gl.DrawBuffer(GL_FRONT);
  c.pipeline->process_texture(
      c.framebuffer.color(), c.framebuffer.width(), c.framebuffer.height(), dt, first, 0,
      s.dither ? tonemap::gpu::Encoding::SrgbDither : tonemap::gpu::Encoding::Srgb,
      static_cast<unsigned>(c.timing.frames));
  draw_hud(c, s);  // HDRSHIM_HUD: over the tone-mapped picture, before captures and the swap
  if (!s.stats_path.empty() || capture_wanted(c)) {
    const nlohmann::json statistics = frame_statistics(c, dt, input);
    write_statistics_line(statistics);
    if (capture_wanted(c)) capture_frame(c, statistics, front);
  }
  if (front) {
    c.private_gl.Flush();
    c.private_gl.DrawBuffer(GL_BACK);
  } else {
    c.system->present(c);
  }
  ++c.timing.frames;
}

}  // namespace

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
  if (std::find(c.program.pending_errors.begin(), c.program.pending_errors.end(), error) ==
      c.program.pending_errors.end())
    c.program.pending_errors.push_back(error);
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
bool title_matches(ContextRecord& c, std::uintptr_t drawable, const std::string& pattern) {
  if (pattern == "*") return true;
  const std::optional<std::string> title = c.system->window_title(c);
  const bool matches = !title || fnmatch(pattern.c_str(), title->c_str(), 0) == 0;
  if (title && c.title_checked_drawable != drawable) {
    c.title_checked_drawable = drawable;
    log(LogLevel::Info, std::string(c.system->name()) + " window \"" + *title + "\" " +
                            (matches ? "matches" : "does not match") + " HDRSHIM_WINDOW_TITLE" +
                            (matches ? "" : ": left alone"));
  }
  return matches;
}

}  // namespace

void on_made_current(ContextRecord& c, bool window, std::uintptr_t drawable) {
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
  if (!title_matches(c, drawable, s.window_title)) {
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
  if (!c.framebuffer.made() || width != c.framebuffer.width() || height != c.framebuffer.height()) {
    if (!ensure_framebuffer(c, width, height)) {
      fall_back(c, "cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                       " float framebuffer");
      return;
    }
  }
  if (toggled_off()) {
    c.toggled_off = true;  // the toggle key: the window stays the program's
    return;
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
      c.timing.frame_boundary_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
    }
  } elapsed{c, start};
  const Settings& s = settings();
  const InputDecision input = input_of(c);
  // The drawable now: after a resize the frame was drawn at the old size (ours follows from
  // the next frame), and only what overlaps shows.
  int width = c.framebuffer.width(), height = c.framebuffer.height();
  c.system->drawable_size(c, width, height);
  c.size_checks.viewport_asked_width = c.size_checks.viewport_asked_height =
      -1;  // a new frame may ask again
  c.size_checks.asked_at_clear = false;
  c.size_checks.shown_width = std::min(width, c.framebuffer.width());
  c.size_checks.shown_height = std::min(height, c.framebuffer.height());
  GLsync fence =
      c.app_gl.FenceSync ? c.app_gl.FenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0) : nullptr;
  c.app_gl.Flush();
  std::string failure;
  bool presented = false;
  if (s.fault == Fault::Present) {
    failure = "forced failure (HDRSHIM_FAULT=present)";
  } else if (!timed(c.timing.switch_to_private_ms,
                    [&] { return c.system->make_private_current(c); })) {
    failure = "cannot make the private context current on the drawable";
  } else {
    try {
      run_private(c, fence, input, front);
      presented = true;
    } catch (const std::exception& e) {
      failure = e.what();
    } catch (...) {
      failure = "unknown error";
    }
    if (!presented && c.pipeline) {
      c.pipeline.reset();  // its private context is still current here
    }
    timed(c.timing.switch_back_ms, [&] {
      c.system->make_program_current(c);
      return true;
    });
  }
  if (fence) c.app_gl.DeleteSync(fence);
  if (!presented) {
    fall_back(c, failure);
    return false;
  }
  if (width > 0 && height > 0 &&
      (width != c.framebuffer.width() || height != c.framebuffer.height()))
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
  if (!c.redirected || c.program.logical_draw != 0 ||
      (width == c.framebuffer.width() && height == c.framebuffer.height()))
    return;
  if (compiling_display_list(c)) return;  // glViewport is compiled, not run, and so would ours be
  // A program that keeps a viewport smaller than its window asks once per frame, not per call.
  if (width == c.size_checks.viewport_asked_width && height == c.size_checks.viewport_asked_height)
    return;
  c.size_checks.viewport_asked_width = width;
  c.size_checks.viewport_asked_height = height;
  int w = 0, h = 0;
  if (!c.system->drawable_size(c, w, h) || w != width || h != height) return;
  resize_or_fall_back(c, w, h);
}

void follow_keys(ContextRecord& c);  // below, beside fall_back

bool present_if_redirected(ContextRecord* c) {
  if (RealCall::active() || !c || !(c->redirected || c->toggled_off)) return false;
  try {
    follow_keys(*c);
    if (!c->redirected) return false;
    return present_frame(*c);
  } catch (...) {
    return false;
  }
}

void follow_drawable_at_clear(ContextRecord& c) {
  if (!c.redirected || c.program.logical_draw != 0 || c.size_checks.asked_at_clear) return;
  if (compiling_display_list(c)) return;  // the clear is compiled, and so would our calls be
  c.size_checks.asked_at_clear = true;
  int w = 0, h = 0;
  if (!c.system->drawable_size(c, w, h) || w <= 0 || h <= 0 ||
      (w == c.framebuffer.width() && h == c.framebuffer.height()))
    return;
  resize_or_fall_back(c, w, h);
}

// What the frame holds so far goes to the real framebuffer, so no frame is lost, and the
// program gets the real framebuffer 0 back wherever it believes it is bound.
void hand_back_window(ContextRecord& c) {
  if (!c.redirected) return;
  GladGLContext& gl = c.app_gl;
  ErrorStash stash(c);
  std::optional<ScissorOff> scissor(std::in_place, gl);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, c.framebuffer.name());
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  if (c.gles) {
    gl.DrawBuffers(1, &c.program.draw_buffer);
  } else {
    gl.DrawBuffer(c.program.draw_buffer);
  }
  gl.BlitFramebuffer(0, 0, c.framebuffer.width(), c.framebuffer.height(), 0, 0,
                     c.framebuffer.width(), c.framebuffer.height(), GL_COLOR_BUFFER_BIT,
                     GL_NEAREST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gl.ReadBuffer(c.program.read_buffer);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, c.program.logical_draw);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, c.program.logical_read);
  scissor.reset();
  restore_clamping(c);
  c.redirected = false;
}

// The toggle and cycle keys, at a frame boundary of `c`: toggled off, the window goes back to
// the program (this frame as it drew it) and stays so; toggled on again, the next frame is
// redirected. Our framebuffer and private context are kept meanwhile, to come back at once.
void follow_keys(ContextRecord& c) {
  const KeyPresses presses = poll_keys();
  if (presses.cycle) cycle_zones();
  if (toggled_off()) {
    if (c.redirected) {
      hand_back_window(c);
      c.toggled_off = true;
    }
    return;
  }
  if (!c.toggled_off || c.redirected || c.pass_through || c.destroyed) return;
  c.toggled_off = false;
  int width = 0, height = 0;
  if (!c.system->drawable_size(c, width, height) || width <= 0 || height <= 0) return;
  if (width != c.framebuffer.width() || height != c.framebuffer.height())
    resize_or_fall_back(c, width, height);
  if (!c.pass_through) redirect(c);
}

void fall_back(ContextRecord& c, const std::string& why) {
  log_once(LogLevel::Warn, "fallback" + std::to_string(c.number),
           context_label(c) + ": " + why + "; it runs without tone mapping from now on");
  c.pass_through = true;
  hand_back_window(c);
  if (c.app_gl_loaded && c.framebuffer.holds_objects()) {
    ErrorStash stash(c);
    c.framebuffer.destroy(c.app_gl);
  }
  release_private(c);
}

void set_clamping(ContextRecord& c, bool off) {
  c.app_gl.ClampColor(kClampVertexColor,
                      off ? GL_FALSE : static_cast<GLenum>(c.program.clamp_vertex));
  c.app_gl.ClampColor(kClampFragmentColor,
                      off ? GL_FALSE : static_cast<GLenum>(c.program.clamp_fragment));
}

void follow_clamping(ContextRecord& c) {
  const bool off = c.redirected && c.compatibility && c.program.logical_draw == 0;
  if (off == c.program.clamp_off) return;
  set_clamping(c, off);
  c.program.clamp_off = off;
}

}  // namespace hdrshim
