#include "egl_test_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <stdexcept>

namespace terrain_test {

namespace {
std::runtime_error egl_error(const char* what) {
  return std::runtime_error(std::string("EGL: ") + what + " failed (0x" +
                            std::to_string(eglGetError()) + ")");
}
}  // namespace

EglContext::EglContext() {
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) throw std::runtime_error("EGL: no eglGetPlatformDisplayEXT");
  EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr))
    throw egl_error("the surfaceless display");
  display_ = display;
  if (!eglBindAPI(EGL_OPENGL_API)) throw egl_error("eglBindAPI");
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &count) || count == 0)
    throw egl_error("eglChooseConfig");
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                            3,
                            EGL_CONTEXT_MINOR_VERSION,
                            3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_NONE};
  context_ = eglCreateContext(display, config, EGL_NO_CONTEXT, attribs);
  if (context_ == EGL_NO_CONTEXT) throw egl_error("eglCreateContext");
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw egl_error("eglMakeCurrent");
  if (!gladLoadGLContext(&gl_, reinterpret_cast<GLADloadfunc>(eglGetProcAddress)))
    throw std::runtime_error("glad could not load GL 3.3");
}

EglContext::~EglContext() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
}

}  // namespace terrain_test
