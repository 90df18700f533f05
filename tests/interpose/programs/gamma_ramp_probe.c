/* A GLX program that brightens its picture with the screen's gamma ramp, as id Tech 3's r_gamma
 * does: it reads the ramp of the screen's first CRTC (XRandR), sets one of gamma 2 (entry i =
 * sqrt(i / (N - 1))) through XRandR or XF86VidMode, checks that reading it back gives what it
 * set, draws `frames` frames of grey bands of display values 0.05 .. 0.95 (no
 * GL_FRAMEBUFFER_SRGB), has another process print the screen's ramp while it runs, and puts
 * the ramp it found back before it exits.
 *   gamma_ramp_probe query            prints the screen's ramp: "ramp N <checksum>"
 *   gamma_ramp_probe randr|vidmode DURING [frames]
 *                                     DURING: where the other process's "query" line goes */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glx.h>
#include <X11/Xlib.h>
#include <X11/extensions/Xrandr.h>
#include <X11/extensions/xf86vmode.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glx_window.h"

static int fail(const char* what) {
  fprintf(stderr, "gamma_ramp_probe: %s\n", what);
  return 1;
}

static RRCrtc first_crtc(Display* d) {
  XRRScreenResources* r = XRRGetScreenResourcesCurrent(d, DefaultRootWindow(d));
  RRCrtc crtc = r && r->ncrtc > 0 ? r->crtcs[0] : 0;
  if (r) XRRFreeScreenResources(r);
  return crtc;
}

static unsigned long checksum(const XRRCrtcGamma* g) {
  unsigned long sum = 0;
  for (int i = 0; i < g->size; ++i) sum = sum * 31 + g->red[i] * 7 + g->green[i] * 3 + g->blue[i];
  return sum;
}

static int query(void) {
  Display* d = XOpenDisplay(NULL);
  if (!d) return fail("cannot open the display");
  const RRCrtc crtc = first_crtc(d);
  XRRCrtcGamma* g = crtc ? XRRGetCrtcGamma(d, crtc) : NULL;
  if (!g) return fail("the screen has no CRTC gamma");
  printf("ramp %d %lu\n", g->size, checksum(g));
  XRRFreeGamma(g);
  XCloseDisplay(d);
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && strcmp(argv[1], "query") == 0) return query();
  if (argc < 3) return fail("usage: gamma_ramp_probe query | randr|vidmode DURING [frames]");
  const int vidmode = strcmp(argv[1], "vidmode") == 0;
  const int frames = argc > 3 ? atoi(argv[3]) : 3;
  /* clang-format off */
  const int attributes[] = {GLX_X_RENDERABLE, True, GLX_DRAWABLE_TYPE, GLX_WINDOW_BIT,
                            GLX_RENDER_TYPE, GLX_RGBA_BIT, GLX_DOUBLEBUFFER, True, None};
  /* clang-format on */
  struct glx_window window;
  if (!glx_window_open(&window, "gamma_ramp_probe", attributes, 128, 32, NULL)) return 1;
  Display* d = window.display;
  const RRCrtc crtc = first_crtc(d);
  XRRCrtcGamma* found = crtc ? XRRGetCrtcGamma(d, crtc) : NULL;
  if (!found) return fail("the screen has no CRTC gamma");

  const int n = vidmode ? 256 : found->size;
  XRRCrtcGamma* ramp = XRRAllocGamma(n);
  for (int i = 0; i < n; ++i)
    ramp->red[i] = ramp->green[i] = ramp->blue[i] =
        (unsigned short)lround(65535.0 * sqrt((double)i / (n - 1)));
  int same = 1;
  if (vidmode) {
    unsigned short r[256], g[256], b[256];
    if (!XF86VidModeSetGammaRamp(d, DefaultScreen(d), n, ramp->red, ramp->green, ramp->blue))
      return fail("XF86VidModeSetGammaRamp failed");
    if (!XF86VidModeGetGammaRamp(d, DefaultScreen(d), n, r, g, b))
      return fail("XF86VidModeGetGammaRamp failed");
    same = memcmp(r, ramp->red, sizeof r) == 0 && memcmp(b, ramp->blue, sizeof b) == 0;
  } else {
    XRRSetCrtcGamma(d, crtc, ramp);
    XRRCrtcGamma* back = XRRGetCrtcGamma(d, crtc);
    same = back && checksum(back) == checksum(ramp);
    if (back) XRRFreeGamma(back);
  }
  if (!same) return fail("reading the ramp back does not give the ramp it set");

  GLXContext ctx = glXCreateContext(d, window.visual, NULL, True);
  if (!ctx || !glXMakeCurrent(d, window.window, ctx)) return fail("cannot make a context");
  glViewport(0, 0, 128, 32);
  for (int f = 0; f < frames; ++f) {
    for (int band = 0; band < 10; ++band) { /* display values, as games write them */
      const float v = 0.05f + 0.1f * band, x0 = -1.0f + 0.2f * band;
      glColor3f(v, v * 0.9f, v * 0.8f);
      glRectf(x0, -1.0f, x0 + 0.2f, 1.0f);
    }
    glXSwapBuffers(d, window.window);
    if (f == 0) { /* another process's view of the screen while the program runs */
      char command[4096];
      snprintf(command, sizeof command, "env -u LD_PRELOAD '%s' query > '%s'", argv[0], argv[2]);
      if (system(command) != 0) return fail("the query while running failed");
    }
  }
  if (glGetError() != GL_NO_ERROR) return fail("a GL error appeared");
  glXMakeCurrent(d, None, NULL);
  glXDestroyContext(d, ctx);

  XRRSetCrtcGamma(d, crtc, found); /* as programs do at exit */
  XRRFreeGamma(found);
  XRRFreeGamma(ramp);
  glx_window_close(&window);
  return 0;
}
