#include "gl_context.hpp"

// glad first: OSMesa's header brings GL/gl.h, which glad replaces.
// clang-format off
#include <GL/osmesa.h>
#include <GL/glx.h>
// clang-format on

#include <stdexcept>

namespace hdrterrain {

namespace {
void make_current(OSMesaContext context, std::vector<uint8_t>& pixels, int w, int h) {
  pixels.assign(size_t(w) * h * 4, 0);
  if (!OSMesaMakeCurrent(context, pixels.data(), GL_UNSIGNED_BYTE, w, h)) {
    throw std::runtime_error("cannot make an OSMesa OpenGL 3.3 core context current");
  }
}
}  // namespace

OsMesaWindow::OsMesaWindow(int w, int h) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_) throw std::runtime_error("cannot create an OSMesa OpenGL 3.3 core context");
  make_current(context_, pixels, w, h);
}

OsMesaWindow::~OsMesaWindow() {
  OSMesaDestroyContext(context_);
}

void OsMesaWindow::resize(int w, int h) {
  make_current(context_, pixels, w, h);
}

GlxWindow::GlxWindow(int w, int h) {
  display = XOpenDisplay(nullptr);
  if (!display) throw std::runtime_error("--window: cannot open the X display (DISPLAY)");
  const int config_attributes[] = {GLX_RENDER_TYPE,
                                   GLX_RGBA_BIT,
                                   GLX_DRAWABLE_TYPE,
                                   GLX_WINDOW_BIT,
                                   GLX_DOUBLEBUFFER,
                                   True,
                                   GLX_RED_SIZE,
                                   8,
                                   GLX_GREEN_SIZE,
                                   8,
                                   GLX_BLUE_SIZE,
                                   8,
                                   GLX_DEPTH_SIZE,
                                   24,
                                   None};
  int count = 0;
  GLXFBConfig* configs =
      glXChooseFBConfig(display, DefaultScreen(display), config_attributes, &count);
  if (!configs || count == 0) throw std::runtime_error("--window: no GLX RGBA8 + depth config");
  const GLXFBConfig config = configs[0];
  XFree(configs);
  XVisualInfo* visual = glXGetVisualFromFBConfig(display, config);
  XSetWindowAttributes wa{};
  wa.colormap =
      XCreateColormap(display, RootWindow(display, visual->screen), visual->visual, AllocNone);
  wa.event_mask = StructureNotifyMask;
  window =
      XCreateWindow(display, RootWindow(display, visual->screen), 0, 0, unsigned(w), unsigned(h), 0,
                    visual->depth, InputOutput, visual->visual, CWColormap | CWEventMask, &wa);
  XFree(visual);
  XStoreName(display, window, "hdrterrain");
  XMapWindow(display, window);
  using Create = GLXContext (*)(Display*, GLXFBConfig, GLXContext, Bool, const int*);
  const auto create = reinterpret_cast<Create>(
      glXGetProcAddress(reinterpret_cast<const GLubyte*>("glXCreateContextAttribsARB")));
  const int context_attributes[] = {GLX_CONTEXT_MAJOR_VERSION_ARB,
                                    3,
                                    GLX_CONTEXT_MINOR_VERSION_ARB,
                                    3,
                                    GLX_CONTEXT_PROFILE_MASK_ARB,
                                    GLX_CONTEXT_CORE_PROFILE_BIT_ARB,
                                    None};
  context_ = create ? create(display, config, nullptr, True, context_attributes) : nullptr;
  if (!context_ || !glXMakeCurrent(display, window, context_)) {
    throw std::runtime_error("--window: cannot make a GLX OpenGL 3.3 core context current");
  }
}

GlxWindow::~GlxWindow() {
  glXMakeCurrent(display, None, nullptr);
  if (context_) glXDestroyContext(display, context_);
  XDestroyWindow(display, window);
  XCloseDisplay(display);
}

void GlxWindow::swap() {
  glXSwapBuffers(display, window);
}

GLADapiproc glx_proc(const char* name) {
  return reinterpret_cast<GLADapiproc>(glXGetProcAddress(reinterpret_cast<const GLubyte*>(name)));
}

GLADapiproc osmesa_proc(const char* name) {
  return reinterpret_cast<GLADapiproc>(OSMesaGetProcAddress(name));
}

}  // namespace hdrterrain
