/* A GLX program that knows nothing of the shim, in a window under Xvfb. Modes:
 *   legacy  glXCreateContext, fixed-function quads of HDR colours (over-bright vertex colours)
 *   msaa    the same on a 4-sample visual
 *   glxwindow  the same through a GLXWindow (glXCreateWindow, as GLFW does)
 *   core    glXCreateContextAttribsARB 3.3 core, a shader writing HDR radiance
 * It draws `frames` frames of bands of known radiance (1e-3 .. 1e3, linear, with
 * GL_FRAMEBUFFER_SRGB on), swaps, and asserts what a program may assume of its window:
 * framebuffer 0 is bound, GL_DRAW_BUFFER is GL_BACK, GL_DOUBLEBUFFER is true, reading the
 * window back gives what was drawn, no GL error appears. Usage:
 *   glx_scene legacy|msaa|glxwindow|core [frames] [resize-every] [contexts] [ms-per-frame]
 * ms-per-frame: a pause after each swap, as a program paced to a frame rate. */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glx.h>
#include <X11/Xlib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "glx_window.h"

static int fail(const char* what) {
  fprintf(stderr, "glx_scene: %s\n", what);
  return 1;
}

/* Band b of 6 across the lower half: radiance 10^(b-3) in (1, 0.8, 0.6); a 1e3 patch above. */
static void band_colour(int b, float rgb[3]) {
  const float v = powf(10.0f, (float)(b - 3));
  rgb[0] = v;
  rgb[1] = v * 0.8f;
  rgb[2] = v * 0.6f;
}

static const char* vertex_source =
    "#version 330 core\n"
    "layout(location = 0) in vec2 p;\n"
    "void main() { gl_Position = vec4(p, 0.0, 1.0); }\n";
static const char* fragment_source =
    "#version 330 core\n"
    "uniform vec3 colour;\n"
    "out vec4 o;\n"
    "void main() { o = vec4(colour, 1.0); }\n";

int main(int argc, char** argv) {
  const int core = argc > 1 && strcmp(argv[1], "core") == 0;
  const int msaa = argc > 1 && strcmp(argv[1], "msaa") == 0;
  const int use_glx_window = argc > 1 && strcmp(argv[1], "glxwindow") == 0; /* as GLFW does */
  const int frames = argc > 2 ? atoi(argv[2]) : 5;
  /* Negative: the viewport is set after the frame's clear, as programs that set it lazily do. */
  const int resize_arg = argc > 3 ? atoi(argv[3]) : 0;
  const int resize_every = abs(resize_arg), viewport_after_clear = resize_arg < 0;
  const int cycles = argc > 4 ? atoi(argv[4]) : 1;
  const int pause_ms = argc > 5 ? atoi(argv[5]) : 0;
  int w = 96, h = 64;
  /* clang-format off */
  const int visual_attributes[] = {
      GLX_X_RENDERABLE, True, GLX_DRAWABLE_TYPE, GLX_WINDOW_BIT,
      GLX_RENDER_TYPE, GLX_RGBA_BIT, GLX_DOUBLEBUFFER, True,
      GLX_RED_SIZE, 8, GLX_GREEN_SIZE, 8, GLX_BLUE_SIZE, 8, GLX_DEPTH_SIZE, 24,
      GLX_SAMPLE_BUFFERS, msaa ? 1 : 0, GLX_SAMPLES, msaa ? 4 : 0,
      None};
  /* clang-format on */
  struct glx_window window;
  if (!glx_window_open(&window, "glx_scene", visual_attributes, w, h, "glx_scene")) return 1;
  Display* d = window.display;
  const Window win = window.window;
  for (int cycle = 0; cycle < cycles; ++cycle) { /* contexts destroyed and recreated */
    GLXContext ctx;
    if (core) {
      ctx = glx_window_context(&window, 3, 3, GLX_CONTEXT_CORE_PROFILE_BIT_ARB);
    } else {
      ctx = glXCreateContext(d, window.visual, NULL, True);
    }
    if (!ctx) return fail("cannot create the context");
    GLXDrawable drawable = win;
    if (use_glx_window) drawable = glXCreateWindow(d, window.config, win, NULL);
    if (!glXMakeContextCurrent(d, drawable, drawable, ctx)) return fail("MakeCurrent failed");

    GLuint program = 0, vao = 0, vbo = 0;
    GLint colour_at = -1;
    if (core) {
      program = glx_window_shader_program(vertex_source, fragment_source);
      colour_at = glGetUniformLocation(program, "colour");
      glGenVertexArrays(1, &vao);
      glBindVertexArray(vao);
      glGenBuffers(1, &vbo);
      glBindBuffer(GL_ARRAY_BUFFER, vbo);
      glEnableVertexAttribArray(0);
      glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, 0);
    }
    glEnable(GL_FRAMEBUFFER_SRGB);
    for (int f = 0; f < frames; ++f) {
      if (resize_every > 0 && f > 0 && f % resize_every == 0) {
        w = w == 96 ? 128 : 96;
        h = h == 64 ? 80 : 64;
        XResizeWindow(d, win, w, h);
        XSync(d, False);
      }
      if (!viewport_after_clear) glViewport(0, 0, w, h);
      GLint value = -1;
      glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &value);
      if (value != 0) return fail("GL_DRAW_FRAMEBUFFER_BINDING is not 0");
      glGetIntegerv(GL_DRAW_BUFFER, &value);
      if (value != GL_BACK) return fail("GL_DRAW_BUFFER is not GL_BACK");
      GLboolean doublebuffer = GL_FALSE;
      glGetBooleanv(GL_DOUBLEBUFFER, &doublebuffer);
      if (!doublebuffer) return fail("GL_DOUBLEBUFFER is false");
      glGetIntegerv(GL_SAMPLES, &value);
      if (msaa && value != 4) return fail("GL_SAMPLES is not the visual's 4");
      glClearColor(0.001f, 0.001f, 0.001f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      if (viewport_after_clear) glViewport(0, 0, w, h);
      for (int b = 0; b < 7; ++b) {
        float rgb[3] = {1000.0f, 500.0f, 100.0f};
        float x0 = -1.0f + b * (2.0f / 6.0f), x1 = x0 + 2.0f / 6.0f, y0 = -1.0f, y1 = 0.0f;
        if (b < 6) {
          band_colour(b, rgb);
        } else {
          x0 = -0.8f, x1 = -0.6f, y0 = 0.3f, y1 = 0.6f;
        }
        if (core) {
          const float quad[12] = {x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1};
          glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STREAM_DRAW);
          glUseProgram(program);
          glUniform3fv(colour_at, 1, rgb);
          glDrawArrays(GL_TRIANGLES, 0, 6);
        } else {
          glColor3fv(rgb); /* over-bright: survives only with vertex colour clamping off */
          glBegin(GL_QUADS);
          glVertex2f(x0, y0);
          glVertex2f(x1, y0);
          glVertex2f(x1, y1);
          glVertex2f(x0, y1);
          glEnd();
        }
      }
      /* Reading "the window" gives what was drawn: the middle of band 2 is 0.1 linear. */
      float px[4] = {0};
      glReadPixels((int)(w * 2.5 / 6), h / 4, 1, 1, GL_RGBA, GL_FLOAT, px);
      if (getenv("HDRSHIM_EXPECT_HDR") && fabsf(px[0] - 0.1f) > 0.001f) {
        fprintf(stderr, "glx_scene: read back %g, drew 0.1\n", px[0]);
        return 1;
      }
      glXSwapBuffers(d, drawable);
      if (glGetError() != GL_NO_ERROR) return fail("a GL error appeared");
      if (pause_ms > 0) usleep((useconds_t)pause_ms * 1000);
    }
    glXMakeCurrent(d, None, NULL);
    if (use_glx_window) glXDestroyWindow(d, drawable);
    glXDestroyContext(d, ctx);
  }
  glx_window_close(&window);
  return 0;
}
