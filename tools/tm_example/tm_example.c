/* A small HDR-aware program using the tm* C API (tonemap/tm.h): it renders a scene whose
 * lights come on (1000-fold brighter) at frame 10 into the library's float buffer and prints
 * how the adapted luminance follows. Headless: EGL surfaceless (Mesa). */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>
#include <stdio.h>

#include "tonemap/tm.h"

static TMproc load(const char* name) {
  return (TMproc)eglGetProcAddress(name);
}

int main(void) {
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
      (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
  EGLDisplay display = get_display
                           ? get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL)
                           : EGL_NO_DISPLAY;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, NULL, NULL) ||
      !eglBindAPI(EGL_OPENGL_ES_API)) {
    fprintf(stderr, "tm_example: no EGL display\n");
    return 1;
  }
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_ES3_BIT, EGL_NONE};
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &count) || count == 0) {
    fprintf(stderr, "tm_example: no OpenGL ES 3 config\n");
    return 1;
  }
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT ||
      !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    fprintf(stderr, "tm_example: no OpenGL ES 3 context\n");
    return 1;
  }

  if (tmInit(load, 320, 240) != TM_OK || tmSetZones(4) != TM_OK) {
    fprintf(stderr, "tm_example: %s\n", tmGetErrorMessage());
    return 1;
  }
  const double dt = 1.0 / 30.0;
  for (int frame = 0; frame < 60; ++frame) {
    const float level = frame < 10 ? 0.01f : 10.0f; /* the lights come on at frame 10 */
    tmEnable();
    glDisable(GL_SCISSOR_TEST);
    glClearColor(level, level, level, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_SCISSOR_TEST); /* a window ten times brighter */
    glScissor(100, 80, 60, 40);
    glClearColor(10.0f * level, 9.0f * level, 8.0f * level, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    tmDisable();
    if (tmCompress(dt) != TM_OK) {
      fprintf(stderr, "tm_example: %s\n", tmGetErrorMessage());
      return 1;
    }
    TMstatistics s;
    tmGetStatistics(&s);
    if (frame % 5 == 0)
      printf("frame %2d: log-average %.4g, adapted %.4g\n", frame, s.log_average, s.key_luminance);
  }
  tmShutdown();
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, context);
  return 0;
}
