// GLX: context creation records the visual or FBConfig, MakeCurrent redirects windows, the
// swap tone-maps. The private context is a GL 3.3 core context on the same FBConfig, sharing
// objects with the program's, made current on the program's window for the tone map only.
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

// A swap asked for with glXSwapBuffersMscOML: the tone-mapped frame is presented the same way,
// at the media stream counter the program asked for, and the program gets the real result.
struct MscSwap {
  int64_t target, divisor, remainder;
  int64_t result = -1;
};
thread_local MscSwap* msc_swap = nullptr;

// X errors from our own requests (a drawable that is not a window, a context the server
// refuses) must not reach the program's handler, which by default exits.
class XErrorTrap {
 public:
  explicit XErrorTrap(Display* display) : display_(display), lock_(mutex()) {
    auto sync = REAL(XSync);
    auto set = REAL(XSetErrorHandler);
    if (!sync || !set) return;
    sync(display_, False);
    failed() = false;
    previous_ = set(&XErrorTrap::handler);
    installed_ = true;
  }
  ~XErrorTrap() {
    if (!installed_) return;
    REAL(XSync)(display_, False);
    REAL(XSetErrorHandler)(previous_);
  }
  bool ok() const { return installed_ && !failed(); }

 private:
  static int handler(Display*, XErrorEvent*) {
    failed() = true;
    return 0;
  }
  static bool& failed() {
    static bool f = false;
    return f;
  }
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  Display* display_;
  std::lock_guard<std::mutex> lock_;
  XErrorHandler previous_ = nullptr;
  bool installed_ = false;
};

tonemap::gpu::ProcAddress glx_loader(const char* name) {
  auto get = REAL(glXGetProcAddressARB);
  return get ? get(reinterpret_cast<const GLubyte*>(name)) : nullptr;
}

// What GLX keeps of a context: its display, its visual or FBConfig, what it is current on.
struct GlxState final : WindowSystemState {
  Display* display = nullptr;
  // Null for a context made from a visual (glXCreateContext) until the private context is
  // made, on the FBConfig of that visual.
  GLXFBConfig config = nullptr;
  unsigned long visual_id = 0;
  int screen = 0;
  GLXDrawable draw = 0, read = 0;
  bool drawable_checked = false;  // whether `draw` is a window, asked once per drawable
  bool drawable_is_window = false;
};

GlxState& glx(ContextRecord& c) {
  return static_cast<GlxState&>(*c.system_state);  // GLX records are made with one
}

Display* display_of(ContextRecord& c) {
  return glx(c).display;
}

GLXFBConfig config_for_visual(Display* d, int screen, unsigned long visual_id) {
  auto get_configs = REAL(glXGetFBConfigs);
  auto get_attrib = REAL(glXGetFBConfigAttrib);
  auto x_free = REAL(XFree);
  if (!get_configs || !get_attrib) return nullptr;
  int n = 0;
  GLXFBConfig* configs = get_configs(d, screen, &n);
  GLXFBConfig found = nullptr;
  for (int i = 0; i < n && !found; ++i) {
    int id = 0;
    if (get_attrib(d, configs[i], GLX_VISUAL_ID, &id) == Success &&
        static_cast<unsigned long>(id) == visual_id)
      found = configs[i];
  }
  if (configs && x_free) x_free(configs);
  return found;
}

FramebufferFormat format_of_config(Display* d, GLXFBConfig config) {
  FramebufferFormat f;
  auto get = REAL(glXGetFBConfigAttrib);
  if (!get || !config) return f;
  int v = 0;
  if (get(d, config, GLX_DOUBLEBUFFER, &v) == Success) f.double_buffered = v != 0;
  if (get(d, config, GLX_RED_SIZE, &v) == Success) f.red = v;
  if (get(d, config, GLX_GREEN_SIZE, &v) == Success) f.green = v;
  if (get(d, config, GLX_BLUE_SIZE, &v) == Success) f.blue = v;
  if (get(d, config, GLX_ALPHA_SIZE, &v) == Success) f.alpha = v;
  if (get(d, config, GLX_DEPTH_SIZE, &v) == Success) f.depth = v;
  if (get(d, config, GLX_STENCIL_SIZE, &v) == Success) f.stencil = v;
  if (get(d, config, GLX_SAMPLES, &v) == Success) f.samples = v;
  return f;
}

// GLXWindows (glXCreateWindow, as GLFW makes them) and the X windows they stand for.
std::mutex glx_windows_mutex;
std::unordered_map<GLXDrawable, Window>& glx_windows() {
  static auto* map = new std::unordered_map<GLXDrawable, Window>();
  return *map;
}

Window x_window_of(GLXDrawable drawable) {
  const std::lock_guard lock(glx_windows_mutex);
  const auto it = glx_windows().find(drawable);
  return it == glx_windows().end() ? drawable : it->second;
}

class GlxSystem final : public WindowSystem {
 public:
  const char* name() const override { return "GLX"; }

  bool create_private(ContextRecord& c) override {
    Display* d = display_of(c);
    auto create = REAL_AS(PFNGLXCREATECONTEXTATTRIBSARBPROC, glXCreateContextAttribsARB);
    GlxState& g = glx(c);
    GLXFBConfig config = g.config;
    if (!config) config = config_for_visual(d, g.screen, g.visual_id);
    if (!create || !config) return false;
    const int attributes[] = {GLX_CONTEXT_MAJOR_VERSION_ARB,
                              3,
                              GLX_CONTEXT_MINOR_VERSION_ARB,
                              3,
                              GLX_CONTEXT_PROFILE_MASK_ARB,
                              GLX_CONTEXT_CORE_PROFILE_BIT_ARB,
                              None};
    XErrorTrap trap(d);
    const RealCall real;
    GLXContext context = create(d, config, static_cast<GLXContext>(c.handle), True, attributes);
    if (!trap.ok() || !context) return false;
    c.private_context = context;
    g.config = config;
    return true;
  }

  bool make_private_current(ContextRecord& c) override {
    const RealCall real;
    return REAL(glXMakeContextCurrent)(display_of(c), glx(c).draw, glx(c).draw,
                                       static_cast<GLXContext>(c.private_context));
  }

  void make_program_current(ContextRecord& c) override {
    const RealCall real;
    REAL(glXMakeContextCurrent)
    (display_of(c), glx(c).draw, glx(c).read, static_cast<GLXContext>(c.handle));
  }

  void destroy_private(ContextRecord& c) override {
    auto destroy = REAL(glXDestroyContext);
    const RealCall real;
    if (destroy) destroy(display_of(c), static_cast<GLXContext>(c.private_context));
  }

  bool drawable_size(ContextRecord& c, int& width, int& height) override {
    auto geometry = REAL(XGetGeometry);
    const GLXDrawable draw = glx(c).draw;
    if (!geometry || !draw) return false;
    Window root;
    int x, y;
    unsigned w = 0, h = 0, border, depth;
    if (!geometry(display_of(c), x_window_of(draw), &root, &x, &y, &w, &h, &border, &depth))
      return false;
    width = static_cast<int>(w);
    height = static_cast<int>(h);
    return true;
  }

  // _NET_WM_NAME (UTF-8, what toolkits set), else WM_NAME.
  std::optional<std::string> window_title(ContextRecord& c) override {
    auto intern = REAL(XInternAtom);
    auto property = REAL(XGetWindowProperty);
    auto fetch_name = REAL(XFetchName);
    auto free = REAL(XFree);
    if (!intern || !property || !fetch_name || !free || !glx(c).draw) return std::nullopt;
    Display* d = display_of(c);
    const Window window = x_window_of(glx(c).draw);
    XErrorTrap trap(d);
    std::optional<std::string> title;
    Atom type = None;
    int format = 0;
    unsigned long items = 0, left = 0;
    unsigned char* data = nullptr;
    if (property(d, window, intern(d, "_NET_WM_NAME", False), 0, 1024, False,
                 intern(d, "UTF8_STRING", False), &type, &format, &items, &left,
                 &data) == Success &&
        data && format == 8 && items > 0)
      title.emplace(reinterpret_cast<const char*>(data), items);
    if (data) free(data);
    char* name = nullptr;
    if (!title && fetch_name(d, window, &name) && name) title.emplace(name);
    if (name) free(name);
    return trap.ok() ? title : std::nullopt;
  }

  void present(ContextRecord& c) override {
    const RealCall real;
    if (msc_swap) {
      msc_swap->result = REAL_AS(PFNGLXSWAPBUFFERSMSCOMLPROC, glXSwapBuffersMscOML)(
          display_of(c), glx(c).draw, msc_swap->target, msc_swap->divisor, msc_swap->remainder);
    } else {
      REAL(glXSwapBuffers)(display_of(c), glx(c).draw);
    }
  }

  tonemap::gpu::ProcLoader loader() const override { return glx_loader; }
};

GlxSystem& glx_system() {
  static auto* system = new GlxSystem();
  return *system;
}

// Windows and GLXWindows are redirected; pixmaps and pbuffers pass through.
bool is_window(Display* d, GLXDrawable drawable) {
  {
    const std::lock_guard lock(glx_windows_mutex);
    if (glx_windows().count(drawable)) return true;
  }
  auto attributes = REAL(XGetWindowAttributes);
  if (!attributes || !drawable) return false;
  XWindowAttributes a;
  XErrorTrap trap(d);
  const Status ok = attributes(d, drawable, &a);
  return trap.ok() && ok;
}

void record_context(GLXContext context, Display* d, GLXFBConfig config, XVisualInfo* visual) {
  if (!context) return;
  ContextRecord& c = add_context(Api::Glx, context);
  c.system = &glx_system();
  auto state = std::make_unique<GlxState>();
  state->display = d;
  state->config = config;
  if (visual) {
    state->visual_id = visual->visualid;
    state->screen = visual->screen;
    auto get = REAL(glXGetConfig);
    FramebufferFormat& f = c.format;
    int v = 0;
    if (get) {
      if (get(d, visual, GLX_DOUBLEBUFFER, &v) == 0) f.double_buffered = v != 0;
      if (get(d, visual, GLX_RED_SIZE, &v) == 0) f.red = v;
      if (get(d, visual, GLX_GREEN_SIZE, &v) == 0) f.green = v;
      if (get(d, visual, GLX_BLUE_SIZE, &v) == 0) f.blue = v;
      if (get(d, visual, GLX_ALPHA_SIZE, &v) == 0) f.alpha = v;
      if (get(d, visual, GLX_DEPTH_SIZE, &v) == 0) f.depth = v;
      if (get(d, visual, GLX_STENCIL_SIZE, &v) == 0) f.stencil = v;
      if (get(d, visual, GLX_SAMPLES, &v) == 0) f.samples = v;
    }
  } else {
    c.format = format_of_config(d, config);
  }
  c.system_state = std::move(state);
  log(LogLevel::Debug, "GLX context " + std::to_string(c.number) + " created");
}

Bool make_current(Display* d, GLXDrawable draw, GLXDrawable read, GLXContext context,
                  bool separate_read) {
  Bool ok;
  {
    const RealCall real;
    ok = separate_read ? REAL(glXMakeContextCurrent)(d, draw, read, context)
                       : REAL(glXMakeCurrent)(d, draw, context);
  }
  if (!ok) return ok;
  ContextRecord* c = context ? find_context(context) : nullptr;
  make_current_record(c);
  if (!c || c->pass_through) return ok;
  try {
    GlxState& g = glx(*c);
    const bool changed = g.draw != draw || !g.drawable_checked;
    g.display = d;
    g.draw = draw;
    g.read = read;
    if (changed) {
      g.drawable_is_window = settings().enabled && is_window(d, draw);
      g.drawable_checked = true;
    }
    on_made_current(*c, g.drawable_is_window, draw);
  } catch (...) {
    c->pass_through = true;
  }
  return ok;
}

}  // namespace

WindowSystem& glx_window_system() {
  return glx_system();
}

GLXContext hook_glXCreateContext(Display* d, XVisualInfo* v, GLXContext share, Bool direct) {
  GLXContext context;
  {
    const RealCall real;
    context = REAL(glXCreateContext)(d, v, share, direct);
  }
  if (!RealCall::active()) record_context(context, d, nullptr, v);
  return context;
}

GLXContext hook_glXCreateNewContext(Display* d, GLXFBConfig config, int type, GLXContext share,
                                    Bool direct) {
  GLXContext context;
  {
    const RealCall real;
    context = REAL(glXCreateNewContext)(d, config, type, share, direct);
  }
  if (!RealCall::active()) record_context(context, d, config, nullptr);
  return context;
}

GLXContext hook_glXCreateContextAttribsARB(Display* d, GLXFBConfig config, GLXContext share,
                                           Bool direct, const int* attributes) {
  auto create = REAL_AS(PFNGLXCREATECONTEXTATTRIBSARBPROC, glXCreateContextAttribsARB);
  if (!create) return nullptr;
  GLXContext context;
  {
    const RealCall real;
    context = create(d, config, share, direct, attributes);
  }
  if (!RealCall::active()) record_context(context, d, config, nullptr);
  return context;
}

void hook_glXDestroyContext(Display* d, GLXContext context) {
  if (!RealCall::active()) {
    forget_context(context);
  }
  const RealCall real;
  REAL(glXDestroyContext)(d, context);
}

Bool hook_glXMakeCurrent(Display* d, GLXDrawable drawable, GLXContext context) {
  if (RealCall::active()) return REAL(glXMakeCurrent)(d, drawable, context);
  return make_current(d, drawable, drawable, context, false);
}

Bool hook_glXMakeContextCurrent(Display* d, GLXDrawable draw, GLXDrawable read,
                                GLXContext context) {
  if (RealCall::active()) return REAL(glXMakeContextCurrent)(d, draw, read, context);
  return make_current(d, draw, read, context, true);
}

namespace {

// The frame boundary of a swap of `drawable`: true when the tone-mapped frame was presented.
bool present_swap(Display* d, GLXDrawable drawable) {
  ContextRecord* c = current_context();
  return c && c->api == Api::Glx && glx(*c).draw == drawable && glx(*c).display == d &&
         present_if_redirected(c);
}

}  // namespace

void hook_glXSwapBuffers(Display* d, GLXDrawable drawable) {
  if (present_swap(d, drawable)) return;
  const RealCall real;
  REAL(glXSwapBuffers)(d, drawable);
}

int64_t hook_glXSwapBuffersMscOML(Display* d, GLXDrawable drawable, int64_t target, int64_t divisor,
                                  int64_t remainder) {
  auto swap = REAL_AS(PFNGLXSWAPBUFFERSMSCOMLPROC, glXSwapBuffersMscOML);
  if (!swap) return -1;  // the failure OML_sync_control defines
  MscSwap request{target, divisor, remainder};
  msc_swap = &request;
  const bool presented = present_swap(d, drawable);
  msc_swap = nullptr;
  if (presented) return request.result;
  const RealCall real;
  return swap(d, drawable, target, divisor, remainder);
}

GLXWindow hook_glXCreateWindow(Display* d, GLXFBConfig config, Window window,
                               const int* attributes) {
  auto create = REAL(glXCreateWindow);
  if (!create) return 0;
  GLXWindow drawable;
  {
    const RealCall real;
    drawable = create(d, config, window, attributes);
  }
  if (drawable) {
    const std::lock_guard lock(glx_windows_mutex);
    glx_windows()[drawable] = window;
  }
  return drawable;
}

void hook_glXDestroyWindow(Display* d, GLXWindow drawable) {
  {
    const std::lock_guard lock(glx_windows_mutex);
    glx_windows().erase(drawable);
  }
  const RealCall real;
  if (auto destroy = REAL(glXDestroyWindow)) destroy(d, drawable);
}

__GLXextFuncPtr hook_glXGetProcAddress(const GLubyte* name) {
  auto get = REAL(glXGetProcAddress);
  return hooked_proc_address(get ? get : REAL(glXGetProcAddressARB), name);
}

__GLXextFuncPtr hook_glXGetProcAddressARB(const GLubyte* name) {
  return hooked_proc_address(REAL(glXGetProcAddressARB), name);
}

}  // namespace hdrshim
