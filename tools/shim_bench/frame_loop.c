/* frame_loop: the program shim_bench.py times with and without the shim. A GLX window of
 * W x H, a cheap frame (a clear and one full-screen triangle of HDR colour), a swap and a
 * glFinish each frame; it prints the median wall-clock ms per frame, and the median ms of one
 * full-screen copy of an RGBA16F texture into the window's framebuffer (a blit), measured in
 * the same run: the unit the shim's cost is reported in.
 *   frame_loop W H frames   ->   {"frame_ms": ..., "copy_ms": ...} */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glx.h>
#include <X11/Xlib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static int by_value(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static double median(double* v, int n) {
  qsort(v, (size_t)n, sizeof *v, by_value);
  return v[n / 2];
}

int main(int argc, char** argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: frame_loop W H frames\n");
    return 2;
  }
  const int w = atoi(argv[1]), h = atoi(argv[2]), frames = atoi(argv[3]);
  if (w <= 0 || h <= 0 || frames < 3) return 2;
  Display* d = XOpenDisplay(NULL);
  if (!d) {
    fprintf(stderr, "frame_loop: no X display\n");
    return 1;
  }
  int attributes[] = {
      GLX_RGBA, GLX_DOUBLEBUFFER, GLX_RED_SIZE, 8,   GLX_GREEN_SIZE, 8, GLX_BLUE_SIZE,
      8,        GLX_DEPTH_SIZE,   24,           None};
  XVisualInfo* vi = glXChooseVisual(d, DefaultScreen(d), attributes);
  XSetWindowAttributes swa;
  memset(&swa, 0, sizeof swa);
  swa.colormap = XCreateColormap(d, RootWindow(d, vi->screen), vi->visual, AllocNone);
  Window win = XCreateWindow(d, RootWindow(d, vi->screen), 0, 0, w, h, 0, vi->depth, InputOutput,
                             vi->visual, CWColormap, &swa);
  XMapWindow(d, win);
  XSync(d, False);
  GLXContext ctx = glXCreateContext(d, vi, NULL, True);
  if (!ctx || !glXMakeCurrent(d, win, ctx)) {
    fprintf(stderr, "frame_loop: no context\n");
    return 1;
  }
  glViewport(0, 0, w, h);

  /* The unit: full-screen copies of an RGBA16F texture into the window's framebuffer. */
  GLuint texture = 0, fbo = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, w, h, 0, GL_RGBA, GL_FLOAT, NULL);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  double copies[11];
  for (int i = 0; i < 11; ++i) {
    glFinish();
    const double start = now_ms();
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glFinish();
    copies[i] = now_ms() - start;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  double* times = calloc((size_t)frames, sizeof *times);
  for (int f = 0; f < frames; ++f) {
    const double start = now_ms();
    glClearColor(0.2f, 0.3f, 0.4f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBegin(GL_TRIANGLES);
    glColor3f(4.0f * (f % 7) / 7.0f, 2.0f, 0.5f);
    glVertex2f(-1, -1);
    glVertex2f(3, -1);
    glVertex2f(-1, 3);
    glEnd();
    glXSwapBuffers(d, win);
    glFinish();
    times[f] = now_ms() - start;
  }
  printf("{\"width\": %d, \"height\": %d, \"frames\": %d, \"frame_ms\": %.4f, \"copy_ms\": %.4f}\n",
         w, h, frames, median(times + 2, frames - 2), median(copies + 1, 10));
  free(times);
  glXMakeCurrent(d, None, NULL);
  glXDestroyContext(d, ctx);
  XDestroyWindow(d, win);
  XCloseDisplay(d);
  return 0;
}
