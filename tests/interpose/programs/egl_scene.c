/* An EGL program on the X11 platform (GLES 3, a window under Xvfb) that knows nothing of the
 * shim: bands of known HDR radiance cleared into the window, eglSwapBuffers each frame. It
 * asserts that framebuffer 0 is bound and reads as 0, that GL_READ_BUFFER is GL_BACK, that the
 * window reads and copies as bytes, that a pbuffer surface made current in between still works
 * as a pbuffer, and that no GL or EGL error appears.   egl_scene [frames] */
#include <EGL/egl.h>
#include <GLES3/gl3.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <stdio.h>
#include <stdlib.h>

static int fail(const char* what) {
  fprintf(stderr, "egl_scene: %s (EGL error 0x%x)\n", what, eglGetError());
  return 1;
}

int main(int argc, char** argv) {
  const int frames = argc > 1 ? atoi(argv[1]) : 5;
  const int w = 80, h = 60;
  Display* x = XOpenDisplay(NULL);
  if (!x) return fail("cannot open the X display");
  EGLDisplay d = eglGetDisplay((EGLNativeDisplayType)x);
  if (d == EGL_NO_DISPLAY || !eglInitialize(d, NULL, NULL)) return fail("eglInitialize failed");
  if (!eglBindAPI(EGL_OPENGL_ES_API)) return fail("eglBindAPI failed");
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                      EGL_WINDOW_BIT | EGL_PBUFFER_BIT,
                                      EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_ES3_BIT,
                                      EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_DEPTH_SIZE,
                                      24,
                                      EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(d, config_attributes, &config, 1, &n) || n != 1) return fail("no config");
  EGLint visual_id = 0;
  eglGetConfigAttrib(d, config, EGL_NATIVE_VISUAL_ID, &visual_id);
  XVisualInfo template_info = {0};
  template_info.visualid = (VisualID)visual_id;
  int count = 0;
  XVisualInfo* vi = XGetVisualInfo(x, VisualIDMask, &template_info, &count);
  if (!vi) return fail("no X visual for the config");
  XSetWindowAttributes swa = {0};
  swa.colormap = XCreateColormap(x, RootWindow(x, vi->screen), vi->visual, AllocNone);
  Window win = XCreateWindow(x, RootWindow(x, vi->screen), 0, 0, w, h, 0, vi->depth, InputOutput,
                             vi->visual, CWColormap, &swa);
  XMapWindow(x, win);
  XSync(x, False);
  EGLSurface surface = eglCreateWindowSurface(d, config, (EGLNativeWindowType)win, NULL);
  if (surface == EGL_NO_SURFACE) return fail("eglCreateWindowSurface failed");
  const EGLint pbuffer_attributes[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
  EGLSurface pbuffer = eglCreatePbufferSurface(d, config, pbuffer_attributes);
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_NONE};
  EGLContext ctx = eglCreateContext(d, config, EGL_NO_CONTEXT, context_attributes);
  if (ctx == EGL_NO_CONTEXT) return fail("eglCreateContext failed");
  for (int f = 0; f < frames; ++f) {
    if (!eglMakeCurrent(d, surface, surface, ctx)) return fail("eglMakeCurrent failed");
    GLint value = -1;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &value);
    if (value != 0) return fail("GL_DRAW_FRAMEBUFFER_BINDING is not 0");
    glGetIntegerv(GL_READ_BUFFER, &value);
    if (value != GL_BACK) return fail("GL_READ_BUFFER is not GL_BACK");
    glViewport(0, 0, w, h);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.001f, 0.001f, 0.001f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_SCISSOR_TEST);
    float v = 1e-3f;
    for (int b = 0; b < 6; ++b, v *= 10.0f) {
      glScissor(b * (w / 6), 0, w / 6, h / 2);
      glClearColor(v, v * 0.8f, v * 0.6f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
    }
    glScissor(4, h / 2 + 4, 8, 8);
    glClearColor(1000.0f, 500.0f, 100.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    /* Reading the window as bytes, as an ES program does for a screenshot: band 2 holds 0.1
     * (26 of 255), the 1e3 patch 255. */
    unsigned char px[8] = {0};
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels((int)(w * 2.5 / 6), h / 4, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
    glReadPixels(6, h / 2 + 6, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px + 4);
    if (glGetError() != GL_NO_ERROR || px[0] < 25 || px[0] > 27 || px[4] != 255)
      return fail("the window did not read back as bytes");
    /* Copying the window into a texture, as ES programs do for effects: the 8-bit window
     * copies into RGBA8 (a float buffer could not), band 2 at the copy's (8, 8). */
    if (f == 0) {
      GLuint tex = 0, fbo = 0;
      glGenTextures(1, &tex);
      glBindTexture(GL_TEXTURE_2D, tex);
      glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, 16, 16);
      glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, (int)(w * 2.5 / 6) - 8, h / 4 - 8, 16, 16);
      if (glGetError() != GL_NO_ERROR) return fail("glCopyTexSubImage2D from the window failed");
      glGenFramebuffers(1, &fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, fbo);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
      glReadPixels(8, 8, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glDeleteFramebuffers(1, &fbo);
      glDeleteTextures(1, &tex);
      if (glGetError() != GL_NO_ERROR || px[0] < 25 || px[0] > 27)
        return fail("the window did not copy into a texture");
    }
    if (!eglSwapBuffers(d, surface)) return fail("eglSwapBuffers failed");
    if (glGetError() != GL_NO_ERROR) return fail("a GL error appeared");
    /* A pbuffer is not a window: it must be left alone, readable as 8-bit. */
    if (pbuffer != EGL_NO_SURFACE && f == 1) {
      if (!eglMakeCurrent(d, pbuffer, pbuffer, ctx)) return fail("pbuffer MakeCurrent failed");
      glClearColor(0.5f, 0.25f, 1.0f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      unsigned char px[4] = {0};
      glReadPixels(1, 1, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
      if (glGetError() != GL_NO_ERROR || px[0] < 126 || px[0] > 129 || px[2] != 255)
        return fail("the pbuffer did not read back what was cleared");
    }
  }
  eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(d, ctx);
  eglDestroySurface(d, surface);
  if (pbuffer != EGL_NO_SURFACE) eglDestroySurface(d, pbuffer);
  eglTerminate(d);
  XDestroyWindow(x, win);
  XCloseDisplay(x);
  return 0;
}
