/* A small HDR-aware program using the tm* C API (tonemap/tm.h): it renders a scene whose
 * lights come on (1000-fold brighter) at frame 10 into the library's float buffer and prints
 * how the adapted luminance follows. With a path it also writes the last frame's
 * tone-mapped result there as a PNG, read back from the texture tmBind binds. Headless: EGL
 * surfaceless (Mesa).   tm_example [RESULT.png]
 * The scene, 320x240: a grey background of radiance `level` (0.01, then 10 from frame 10)
 * and a 60x40 window at (100, 80) (GL's bottom-left origin) of (10, 9, 8) x level. */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>
#include <stb/stb_image_write.h>
#include <stdio.h>
#include <stdlib.h>

#include "tonemap/tm.h"

enum { kWidth = 320, kHeight = 240 };

static TMproc load(const char* name) {
  return (TMproc)eglGetProcAddress(name);
}

/* The result texture (what tmBind binds) as an 8-bit sRGB PNG, rows top-down. */
static int write_result(const char* path, int width, int height) {
  if (tmBind(0) != TM_OK) return 0;
  GLint texture = 0;
  glActiveTexture(GL_TEXTURE0);
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &texture);
  GLuint framebuffer = 0;
  glGenFramebuffers(1, &framebuffer);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, (GLuint)texture,
                         0);
  unsigned char* rgba = malloc((size_t)width * height * 4);
  unsigned char* rows = malloc((size_t)width * height * 4);
  int ok = rgba && rows && glCheckFramebufferStatus(GL_READ_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  if (ok) {
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    for (int y = 0; y < height; ++y) /* GL rows run bottom-up */
      for (int i = 0; i < width * 4; ++i)
        rows[(size_t)y * width * 4 + i] = rgba[(size_t)(height - 1 - y) * width * 4 + i];
    ok = glGetError() == GL_NO_ERROR && stbi_write_png(path, width, height, 4, rows, width * 4);
  }
  free(rgba);
  free(rows);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &framebuffer);
  return ok;
}

int main(int argc, char** argv) {
  if (argc > 2) {
    fprintf(stderr, "usage: tm_example [RESULT.png]\n");
    return 2;
  }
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

  if (tmInit(load, kWidth, kHeight) != TM_OK || tmSetZones(4) != TM_OK) {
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
  if (argc > 1 && !write_result(argv[1], kWidth, kHeight)) {
    fprintf(stderr, "tm_example: cannot write the result to %s\n", argv[1]);
    return 1;
  }
  tmShutdown();
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, context);
  return 0;
}
