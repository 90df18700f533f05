// EGL: window surfaces are redirected (tested through EGL's X11 platform); pbuffer and pixmap
// surfaces and surfaceless contexts pass through. The private context has the program's API
// (GL 3.3 core or GLES 3) and config, and shares objects with the program's context.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "context.hpp"
#include "hooks_internal.hpp"
#include "log.hpp"
#include "real.hpp"
#include "redirect.hpp"
#include "settings.hpp"

namespace hdrshim {

namespace {

tonemap::gpu::ProcAddress egl_loader(const char* name) {
  auto get = REAL(eglGetProcAddress);
  return get ? reinterpret_cast<tonemap::gpu::ProcAddress>(get(name)) : nullptr;
}

// Window surfaces we have seen created, with whether they encode sRGB.
std::mutex surfaces_mutex;
std::unordered_map<EGLSurface, bool>& window_surfaces() {
  static auto* map = new std::unordered_map<EGLSurface, bool>();
  return *map;
}

void record_window_surface(EGLSurface surface, bool srgb) {
  if (surface == EGL_NO_SURFACE) return;
  const std::lock_guard lock(surfaces_mutex);
  window_surfaces()[surface] = srgb;
}

template <typename Attribute>
bool asks_srgb(const Attribute* attributes) {
  for (; attributes && attributes[0] != EGL_NONE; attributes += 2) {
    if (attributes[0] == EGL_GL_COLORSPACE && attributes[1] == EGL_GL_COLORSPACE_SRGB) return true;
  }
  return false;
}

// Restores the thread's bound EGL API after we bound another.
class ApiScope {
 public:
  explicit ApiScope(EGLenum api) : previous_(REAL(eglQueryAPI)()) {
    if (previous_ != api) REAL(eglBindAPI)(api);
    api_ = api;
  }
  ~ApiScope() {
    if (previous_ != api_) REAL(eglBindAPI)(previous_);
  }

 private:
  EGLenum previous_, api_ = 0;
};

// What EGL keeps of a context: its display, config and API, and the surfaces it is current on.
struct EglState final : WindowSystemState {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLConfig config = nullptr;
  EGLenum api = 0;  // EGL_OPENGL_API or EGL_OPENGL_ES_API, as bound at creation
  EGLSurface draw = EGL_NO_SURFACE, read = EGL_NO_SURFACE;
};

EglState& egl(ContextRecord& c) {
  return static_cast<EglState&>(*c.system_state);  // EGL records are made with one
}

EGLConfig config_of_surface(EGLDisplay d, EGLSurface surface) {
  EGLint id = 0, n = 0;
  if (!REAL(eglQuerySurface)(d, surface, EGL_CONFIG_ID, &id)) return nullptr;
  const EGLint attributes[] = {EGL_CONFIG_ID, id, EGL_NONE};
  EGLConfig config = nullptr;
  if (!REAL(eglChooseConfig)(d, attributes, &config, 1, &n) || n != 1) return nullptr;
  return config;
}

FramebufferFormat format_of_config(EGLDisplay d, EGLConfig config) {
  FramebufferFormat f;
  auto get = REAL(eglGetConfigAttrib);
  if (!config || !get) return f;
  EGLint v = 0;
  f.double_buffered = true;  // window surfaces render to the back buffer
  if (get(d, config, EGL_RED_SIZE, &v)) f.red = v;
  if (get(d, config, EGL_GREEN_SIZE, &v)) f.green = v;
  if (get(d, config, EGL_BLUE_SIZE, &v)) f.blue = v;
  if (get(d, config, EGL_ALPHA_SIZE, &v)) f.alpha = v;
  if (get(d, config, EGL_DEPTH_SIZE, &v)) f.depth = v;
  if (get(d, config, EGL_STENCIL_SIZE, &v)) f.stencil = v;
  if (get(d, config, EGL_SAMPLES, &v)) f.samples = v;
  return f;
}

class EglSystem final : public WindowSystem {
 public:
  const char* name() const override { return "EGL"; }

  bool create_private(ContextRecord& c) override {
    const EglState& e = egl(c);
    EGLConfig config = e.config;
    if (!config) config = config_of_surface(e.display, e.draw);
    if (!config) return false;
    const bool gl = e.api == EGL_OPENGL_API;
    const EGLint gl_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    3,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
    const EGLint es_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_NONE};
    const ApiScope api(e.api);
    const RealCall real;
    EGLContext context =
        REAL(eglCreateContext)(e.display, config, c.handle, gl ? gl_attributes : es_attributes);
    if (context == EGL_NO_CONTEXT) {
      REAL(eglGetError)();  // the program's call succeeded: its next eglGetError says so
      return false;
    }
    c.private_context = context;
    return true;
  }

  bool make_private_current(ContextRecord& c) override {
    const EglState& e = egl(c);
    const RealCall real;
    return REAL(eglMakeCurrent)(e.display, e.draw, e.draw, c.private_context);
  }

  void make_program_current(ContextRecord& c) override {
    const EglState& e = egl(c);
    const RealCall real;
    REAL(eglMakeCurrent)(e.display, e.draw, e.read, c.handle);
  }

  void destroy_private(ContextRecord& c) override {
    const RealCall real;
    REAL(eglDestroyContext)(egl(c).display, c.private_context);
  }

  bool drawable_size(ContextRecord& c, int& width, int& height) override {
    const EglState& e = egl(c);
    EGLint w = 0, h = 0;
    const RealCall real;
    if (!REAL(eglQuerySurface)(e.display, e.draw, EGL_WIDTH, &w) ||
        !REAL(eglQuerySurface)(e.display, e.draw, EGL_HEIGHT, &h))
      return false;
    width = w;
    height = h;
    return true;
  }

  void present(ContextRecord& c) override {
    const RealCall real;
    REAL(eglSwapBuffers)(egl(c).display, egl(c).draw);
  }

  tonemap::gpu::ProcLoader loader() const override { return egl_loader; }
};

EglSystem& egl_system() {
  static auto* system = new EglSystem();
  return *system;
}

// The frame boundary of every swap variant: the whole frame is tone-mapped and swapped, so
// damage rectangles are not needed.
bool swap(EGLDisplay d, EGLSurface surface) {
  ContextRecord* c = current_context();
  return c && c->api == Api::Egl && egl(*c).draw == surface && egl(*c).display == d &&
         present_if_redirected(c);
}

}  // namespace

EGLContext hook_eglCreateContext(EGLDisplay d, EGLConfig config, EGLContext share,
                                 const EGLint* attributes) {
  EGLContext context;
  {
    const RealCall real;
    context = REAL(eglCreateContext)(d, config, share, attributes);
  }
  if (context == EGL_NO_CONTEXT || RealCall::active()) return context;
  auto state = std::make_unique<EglState>();
  state->display = d;
  state->config = config;
  state->api = REAL(eglQueryAPI)();
  ContextRecord& c = add_context(Api::Egl, context);
  c.system = &egl_system();
  c.format = format_of_config(d, config);
  c.system_state = std::move(state);
  return context;
}

EGLBoolean hook_eglDestroyContext(EGLDisplay d, EGLContext context) {
  if (!RealCall::active()) {
    forget_context(context);
  }
  const RealCall real;
  return REAL(eglDestroyContext)(d, context);
}

namespace {

// Every window-surface creation: the real call, then the surface is recorded as a window
// (redirected at MakeCurrent) with whether it asked for sRGB encoding.
template <typename Create, typename Window, typename Attribute>
EGLSurface create_window_surface(Create create, EGLDisplay d, EGLConfig config, Window window,
                                 const Attribute* attributes) {
  if (!create) return EGL_NO_SURFACE;
  EGLSurface surface;
  {
    const RealCall real;
    surface = create(d, config, window, attributes);
  }
  record_window_surface(surface, asks_srgb(attributes));
  return surface;
}

}  // namespace

EGLSurface hook_eglCreateWindowSurface(EGLDisplay d, EGLConfig config, EGLNativeWindowType window,
                                       const EGLint* attributes) {
  return create_window_surface(REAL(eglCreateWindowSurface), d, config, window, attributes);
}

EGLSurface hook_eglCreatePlatformWindowSurface(EGLDisplay d, EGLConfig config, void* window,
                                               const EGLAttrib* attributes) {
  return create_window_surface(REAL(eglCreatePlatformWindowSurface), d, config, window, attributes);
}

EGLSurface hook_eglCreatePlatformWindowSurfaceEXT(EGLDisplay d, EGLConfig config, void* window,
                                                  const EGLint* attributes) {
  return create_window_surface(
      REAL_AS(PFNEGLCREATEPLATFORMWINDOWSURFACEEXTPROC, eglCreatePlatformWindowSurfaceEXT), d,
      config, window, attributes);
}

EGLBoolean hook_eglDestroySurface(EGLDisplay d, EGLSurface surface) {
  {
    const std::lock_guard lock(surfaces_mutex);
    window_surfaces().erase(surface);
  }
  const RealCall real;
  return REAL(eglDestroySurface)(d, surface);
}

EGLBoolean hook_eglMakeCurrent(EGLDisplay d, EGLSurface draw, EGLSurface read, EGLContext context) {
  EGLBoolean ok;
  {
    const RealCall real;
    ok = REAL(eglMakeCurrent)(d, draw, read, context);
  }
  if (!ok || RealCall::active()) return ok;
  ContextRecord* c = context != EGL_NO_CONTEXT ? find_context(context) : nullptr;
  make_current_record(c);
  if (!c || c->pass_through) return ok;
  try {
    bool window = false;
    {
      const std::lock_guard lock(surfaces_mutex);
      const auto it = window_surfaces().find(draw);
      window = it != window_surfaces().end();
      c->format.srgb_surface = window && it->second;
    }
    EglState& e = egl(*c);
    e.display = d;
    e.draw = draw;
    e.read = read;
    on_made_current(*c, window, reinterpret_cast<std::uintptr_t>(draw));
  } catch (...) {
    c->pass_through = true;
  }
  return ok;
}

EGLBoolean hook_eglSwapBuffers(EGLDisplay d, EGLSurface surface) {
  if (swap(d, surface)) return EGL_TRUE;
  const RealCall real;
  return REAL(eglSwapBuffers)(d, surface);
}

EGLBoolean hook_eglSwapBuffersWithDamageEXT(EGLDisplay d, EGLSurface surface, const EGLint* rects,
                                            EGLint n) {
  if (swap(d, surface)) return EGL_TRUE;
  auto real_swap = REAL_AS(PFNEGLSWAPBUFFERSWITHDAMAGEEXTPROC, eglSwapBuffersWithDamageEXT);
  const RealCall real;
  return real_swap ? real_swap(d, surface, rects, n) : EGL_FALSE;
}

EGLBoolean hook_eglSwapBuffersWithDamageKHR(EGLDisplay d, EGLSurface surface, const EGLint* rects,
                                            EGLint n) {
  if (swap(d, surface)) return EGL_TRUE;
  auto real_swap = REAL_AS(PFNEGLSWAPBUFFERSWITHDAMAGEKHRPROC, eglSwapBuffersWithDamageKHR);
  const RealCall real;
  return real_swap ? real_swap(d, surface, rects, n) : EGL_FALSE;
}

__eglMustCastToProperFunctionPointerType hook_eglGetProcAddress(const char* name) {
  return hooked_proc_address(REAL(eglGetProcAddress), name);
}

}  // namespace hdrshim
