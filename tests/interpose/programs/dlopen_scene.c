/* A GLX program that does not link libGL: it dlopen()s libGL.so.1 and looks every GLX entry
 * point up with dlsym, GL ones through glXGetProcAddressARB, as id Tech 3 engines and SDL do.
 * It also looks a libc function up with dlsym(RTLD_NEXT) and dlsym(RTLD_DEFAULT), which must
 * keep working. Bands of HDR radiance, swapped each frame.   dlopen_scene [frames] */
#define _GNU_SOURCE
#include <GL/gl.h>
#include <GL/glx.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(const char* what) {
  fprintf(stderr, "dlopen_scene: %s\n", what);
  return 1;
}

/* Pointers named p_<function>, typed as the headers declare the function (typeof does not
 * link against it). */
#define LOOK_UP(name) __typeof__(&name) p_##name = (__typeof__(&name))dlsym(gl, #name)
#define PROC(name) __typeof__(&name) p_##name = (__typeof__(&name))get_proc((const GLubyte*)#name)

int main(int argc, char** argv) {
  const int frames = argc > 1 ? atoi(argv[1]) : 5;
  if (dlsym(RTLD_NEXT, "strlen") != (void*)&strlen && dlsym(RTLD_DEFAULT, "strlen") == NULL)
    return fail("dlsym(RTLD_NEXT/RTLD_DEFAULT) lost libc");
  void* gl = dlopen("libGL.so.1", RTLD_NOW | RTLD_LOCAL);
  if (!gl) return fail("cannot dlopen libGL.so.1");
  LOOK_UP(glXChooseVisual);
  LOOK_UP(glXCreateContext);
  LOOK_UP(glXMakeCurrent);
  LOOK_UP(glXSwapBuffers);
  LOOK_UP(glXDestroyContext);
  LOOK_UP(glXGetProcAddressARB);
  if (!p_glXChooseVisual || !p_glXCreateContext || !p_glXMakeCurrent || !p_glXSwapBuffers ||
      !p_glXGetProcAddressARB)
    return fail("a GLX function is missing");
  if (dlsym(gl, "glXNoSuchFunction") != NULL) return fail("dlsym found a function that is not");
  __typeof__(&glXGetProcAddressARB) get_proc = p_glXGetProcAddressARB;
  PROC(glClear);
  PROC(glClearColor);
  PROC(glScissor);
  PROC(glEnable);
  PROC(glDisable);
  PROC(glGetIntegerv);
  PROC(glGetError);

  Display* d = XOpenDisplay(NULL);
  if (!d) return fail("cannot open the X display");
  int attributes[] = {
      GLX_RGBA, GLX_DOUBLEBUFFER, GLX_RED_SIZE, 8,   GLX_GREEN_SIZE, 8, GLX_BLUE_SIZE,
      8,        GLX_DEPTH_SIZE,   24,           None};
  XVisualInfo* vi = p_glXChooseVisual(d, DefaultScreen(d), attributes);
  if (!vi) return fail("no visual");
  XSetWindowAttributes swa = {0};
  swa.colormap = XCreateColormap(d, RootWindow(d, vi->screen), vi->visual, AllocNone);
  const int w = 72, h = 48;
  Window win = XCreateWindow(d, RootWindow(d, vi->screen), 0, 0, w, h, 0, vi->depth, InputOutput,
                             vi->visual, CWColormap, &swa);
  XMapWindow(d, win);
  XSync(d, False);
  GLXContext ctx = p_glXCreateContext(d, vi, NULL, True);
  if (!ctx || !p_glXMakeCurrent(d, win, ctx)) return fail("cannot make a context current");
  p_glEnable(GL_FRAMEBUFFER_SRGB);
  for (int f = 0; f < frames; ++f) {
    GLint binding = -1;
    p_glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &binding);
    if (binding != 0) return fail("GL_DRAW_FRAMEBUFFER_BINDING is not 0");
    p_glDisable(GL_SCISSOR_TEST);
    p_glClearColor(0.001f, 0.001f, 0.001f, 1.0f);
    p_glClear(GL_COLOR_BUFFER_BIT);
    p_glEnable(GL_SCISSOR_TEST);
    float v = 1e-3f;
    for (int b = 0; b < 6; ++b, v *= 10.0f) {
      p_glScissor(b * (w / 6), 0, w / 6, h / 2);
      p_glClearColor(v, v * 0.8f, v * 0.6f, 1.0f);
      p_glClear(GL_COLOR_BUFFER_BIT);
    }
    p_glDisable(GL_SCISSOR_TEST);
    p_glXSwapBuffers(d, win);
    if (p_glGetError() != GL_NO_ERROR) return fail("a GL error appeared");
  }
  p_glXMakeCurrent(d, None, NULL);
  p_glXDestroyContext(d, ctx);
  XDestroyWindow(d, win);
  XCloseDisplay(d);
  return 0;
}
