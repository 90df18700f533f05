/* A legacy GLX program lit by fixed-function lighting (lit_sphere.h): glXCreateContext, an
 * orthographic pixel grid, GL_LIGHTING with two lights whose colours sum far above 1. It draws
 * `frames` frames, swaps, and writes what it read back of its window in the last one to
 * OUT.pfm (a real window holds the lighting clamped at 1; under the shim, HDR).
 * It also checks what it may assume of its own RGBA32F framebuffer whatever is in front of it:
 * with vertex colours clamped (GL's default) lighting reaches it clamped at 1, and once it
 * turns clamping off itself, unclamped.   lit_sphere OUT.pfm [frames] */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glx.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "glx_window.h"
#include "lit_sphere.h"

static int fail(const char* what) {
  fprintf(stderr, "lit_sphere: %s\n", what);
  return 1;
}

static void set_up_lighting(void) {
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, kLitSphereSize, 0, kLitSphereSize, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity(); /* lights and normals are given in eye space */
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, kSceneAmbient);
  glMaterialfv(GL_FRONT, GL_AMBIENT, kMaterialAmbient);
  glMaterialfv(GL_FRONT, GL_DIFFUSE, kMaterialDiffuse);
  glMaterialfv(GL_FRONT, GL_SPECULAR, kMaterialSpecular);
  glMaterialfv(GL_FRONT, GL_EMISSION, kMaterialEmission);
  glMaterialf(GL_FRONT, GL_SHININESS, kShininess);
  for (int i = 0; i < 2; ++i) {
    glLightfv(GL_LIGHT0 + i, GL_POSITION, kLightPosition[i]);
    glLightfv(GL_LIGHT0 + i, GL_AMBIENT, kLightAmbient[i]);
    glLightfv(GL_LIGHT0 + i, GL_DIFFUSE, kLightDiffuse[i]);
    glLightfv(GL_LIGHT0 + i, GL_SPECULAR, kLightSpecular[i]);
    glEnable(GL_LIGHT0 + i);
  }
  glEnable(GL_LIGHTING);
}

/* One point at each pixel centre inside the sphere's disc, with the sphere's normal there. */
static void draw_sphere(void) {
  const double c = kLitSphereSize / 2.0, r = kLitSphereRadius;
  glBegin(GL_POINTS);
  for (int y = 0; y < kLitSphereSize; ++y) {
    for (int x = 0; x < kLitSphereSize; ++x) {
      const double nx = (x + 0.5 - c) / r, ny = (y + 0.5 - c) / r, rr = nx * nx + ny * ny;
      if (rr >= 1.0) continue;
      glNormal3d(nx, ny, sqrt(1.0 - rr));
      glVertex2d(x + 0.5, y + 0.5);
    }
  }
  glEnd();
}

/* The largest red value the sphere leaves in an RGBA32F framebuffer of the program's. */
static float largest_in_float_framebuffer(void) {
  GLuint fbo = 0, rb = 0;
  glGenFramebuffers(1, &fbo);
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, kLitSphereSize, kLitSphereSize);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  draw_sphere();
  static float rgba[kLitSphereSize * kLitSphereSize * 4];
  glReadPixels(0, 0, kLitSphereSize, kLitSphereSize, GL_RGBA, GL_FLOAT, rgba);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteRenderbuffers(1, &rb);
  float largest = 0;
  for (int i = 0; i < kLitSphereSize * kLitSphereSize; ++i)
    largest = rgba[4 * i] > largest ? rgba[4 * i] : largest;
  return largest;
}

static int write_pfm(const char* path, const float* rgb) {
  FILE* f = fopen(path, "wb");
  if (!f) return 0;
  fprintf(f, "PF\n%d %d\n-1.0\n", kLitSphereSize, kLitSphereSize); /* little-endian, bottom-up */
  const size_t n = (size_t)kLitSphereSize * kLitSphereSize * 3;
  const int ok = fwrite(rgb, sizeof(float), n, f) == n;
  return fclose(f) == 0 && ok;
}

int main(int argc, char** argv) {
  if (argc < 2) return fail("usage: lit_sphere OUT.pfm [frames]");
  const int frames = argc > 2 ? atoi(argv[2]) : 3;
  /* clang-format off */
  const int attributes[] = {
      GLX_X_RENDERABLE, True, GLX_DRAWABLE_TYPE, GLX_WINDOW_BIT, GLX_RENDER_TYPE, GLX_RGBA_BIT,
      GLX_DOUBLEBUFFER, True, GLX_RED_SIZE, 8, GLX_GREEN_SIZE, 8, GLX_BLUE_SIZE, 8, None};
  /* clang-format on */
  struct glx_window window;
  if (!glx_window_open(&window, "lit_sphere", attributes, kLitSphereSize, kLitSphereSize,
                       "lit_sphere"))
    return 1;
  GLXContext ctx = glXCreateContext(window.display, window.visual, NULL, True);
  if (!ctx) return fail("cannot create the context");
  if (!glXMakeCurrent(window.display, window.window, ctx)) return fail("MakeCurrent failed");
  set_up_lighting();

  /* Its own framebuffer: clamped by default, unclamped once it says so, clamped again. */
  if (fabsf(largest_in_float_framebuffer() - 1.0f) > 1e-6f)
    return fail("clamped lighting did not reach its own float framebuffer at 1");
  glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE);
  if (largest_in_float_framebuffer() < 10.0f)
    return fail("with vertex clamping off, lighting reached its own float framebuffer clamped");
  glClampColor(GL_CLAMP_VERTEX_COLOR, GL_TRUE);
  GLint clamp = -1;
  glGetIntegerv(GL_CLAMP_VERTEX_COLOR, &clamp);
  if (clamp != GL_TRUE) return fail("GL_CLAMP_VERTEX_COLOR is not the GL_TRUE it set");

  static float rgba[kLitSphereSize * kLitSphereSize * 4], rgb[kLitSphereSize * kLitSphereSize * 3];
  glViewport(0, 0, kLitSphereSize, kLitSphereSize);
  for (int f = 0; f < frames; ++f) {
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    draw_sphere();
    if (f == frames - 1)
      glReadPixels(0, 0, kLitSphereSize, kLitSphereSize, GL_RGBA, GL_FLOAT, rgba);
    glXSwapBuffers(window.display, window.window);
  }
  if (glGetError() != GL_NO_ERROR) return fail("a GL error appeared");
  for (int i = 0; i < kLitSphereSize * kLitSphereSize; ++i)
    for (int k = 0; k < 3; ++k) rgb[3 * i + k] = rgba[4 * i + k];
  if (!write_pfm(argv[1], rgb)) return fail("cannot write the read-back");
  glXMakeCurrent(window.display, None, NULL);
  glXDestroyContext(window.display, ctx);
  glx_window_close(&window);
  return 0;
}
