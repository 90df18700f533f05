/* frame_loop: the program shim_bench.py times with and without the shim.
 *
 *   frame_loop W H FRAMES [--scene hdr|flat] [--split] [--samples N]
 *
 * A GLX window of W x H with a GL 3.3 core context and a non-sRGB 8-bit default framebuffer.
 * Its frame is what a program that renders radiance does at the end of a frame, and nothing
 * more, so that what the shim adds stands out against a small, constant cost: a clear, one
 * full-screen pass that writes the scene's radiance into the window (a texelFetch of an
 * RGBA16F texture made at start), and a swap. The scene is hdr, the synthetic frame of
 * `hdrtm bench` (six orders of magnitude), or flat (its constant grey), so that the pipeline
 * alone can be timed on the same pixels.
 *
 * The unit is the copy of tonemap/frame_bench.hpp: the same RGBA16F texture drawn by the same
 * pass into an RGBA8 framebuffer (ours, not the window's: under the shim the window's is
 * RGBA16F, and the unit must not change with it). Frames and copies alternate in this one
 * process (copy, frame, copy, frame...), each timed by the wall clock between two glFinish
 * (a deferred renderer runs batched work only when flushed, and drops a pass that a later one
 * covers); a frame also waits for the X server to take the swap (XSync). It prints one JSON
 * line: the medians and every sample, in milliseconds. --split puts a glFinish between the
 * frame's draw and its swap and gives both parts (draw_ms, swap_ms): under the shim, the
 * program's drawing into the shim's RGBA16F framebuffer apart from the frame boundary. */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glx.h>
#include <X11/Xlib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { kWarmUp = 3 }; /* untimed frames: the shim compiles its shaders, auto paths time trials */

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static int by_value(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static double median(const double* v, int n) {
  double* sorted = malloc((size_t)n * sizeof *sorted);
  memcpy(sorted, v, (size_t)n * sizeof *sorted);
  qsort(sorted, (size_t)n, sizeof *sorted, by_value);
  const double m = sorted[n / 2];
  free(sorted);
  return m;
}

/* The scene's radiance, as tools/hdrtm/bench_command.cpp's bench_image makes it (RGBA, A=1). */
static float* scene_pixels(int w, int h, int flat) {
  float* rgba = malloc((size_t)w * (size_t)h * 4 * sizeof *rgba);
  if (!rgba) return NULL;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double u = (double)x / w, v = (double)y / h;
      float* p = rgba + 4 * ((size_t)y * (size_t)w + (size_t)x);
      if (flat) {
        p[0] = (float)(0.7 * 0.5), p[1] = (float)(0.85 * 0.5), p[2] = 0.5f;
      } else {
        const double l = pow(10.0, 6.0 * u - 3.0) * (1.5 + sin(40.0 * v) * cos(23.0 * u));
        p[0] = (float)l, p[1] = (float)(0.7 * l), p[2] = (float)(0.4 * l * (1.0 + v));
      }
      p[3] = 1.0f;
    }
  }
  return rgba;
}

static const char* kVertex =
    "#version 330 core\n"
    "void main() {\n"
    "  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
    "  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);\n"
    "}\n";
/* shaders/copy.frag, the pass FrameBench's unit is. */
static const char* kFragment =
    "#version 330 core\n"
    "uniform sampler2D u_source;\n"
    "layout(location = 0) out vec4 o_color;\n"
    "void main() { o_color = texelFetch(u_source, ivec2(gl_FragCoord.xy), 0); }\n";

static GLuint compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, NULL);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = "";
    glGetShaderInfoLog(shader, sizeof log, NULL, log);
    fprintf(stderr, "frame_loop: shader does not compile: %s\n", log);
    exit(1);
  }
  return shader;
}

static GLuint copy_program(void) {
  const GLuint program = glCreateProgram();
  glAttachShader(program, compile(GL_VERTEX_SHADER, kVertex));
  glAttachShader(program, compile(GL_FRAGMENT_SHADER, kFragment));
  glLinkProgram(program);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    fprintf(stderr, "frame_loop: shaders do not link\n");
    exit(1);
  }
  return program;
}

struct GlWindow {
  Display* display;
  Window window;
  GLXContext context;
};

/* A double-buffered 8-bit window with a depth buffer (and `samples` samples, when above 1) and
 * a GL 3.3 core context current on it. */
static struct GlWindow open_window(int w, int h, int samples) {
  struct GlWindow out = {XOpenDisplay(NULL), 0, NULL};
  if (!out.display) {
    fprintf(stderr, "frame_loop: cannot open the X display (DISPLAY=%s)\n",
            getenv("DISPLAY") ? getenv("DISPLAY") : "");
    exit(1);
  }
  const int screen = DefaultScreen(out.display);
  const int config_attributes[] = {GLX_X_RENDERABLE,
                                   True,
                                   GLX_DRAWABLE_TYPE,
                                   GLX_WINDOW_BIT,
                                   GLX_RENDER_TYPE,
                                   GLX_RGBA_BIT,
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
                                   GLX_SAMPLE_BUFFERS,
                                   samples > 1,
                                   GLX_SAMPLES,
                                   samples > 1 ? samples : 0,
                                   None};
  int count = 0;
  GLXFBConfig* configs = glXChooseFBConfig(out.display, screen, config_attributes, &count);
  PFNGLXCREATECONTEXTATTRIBSARBPROC create =
      (PFNGLXCREATECONTEXTATTRIBSARBPROC)glXGetProcAddressARB(
          (const GLubyte*)"glXCreateContextAttribsARB");
  XVisualInfo* visual = count > 0 ? glXGetVisualFromFBConfig(out.display, configs[0]) : NULL;
  if (!visual || !create) {
    fprintf(stderr,
            "frame_loop: no double-buffered RGB8 GLX visual with depth, or no "
            "glXCreateContextAttribsARB\n");
    exit(1);
  }
  XSetWindowAttributes swa;
  memset(&swa, 0, sizeof swa);
  swa.colormap =
      XCreateColormap(out.display, RootWindow(out.display, screen), visual->visual, AllocNone);
  out.window =
      XCreateWindow(out.display, RootWindow(out.display, screen), 0, 0, (unsigned)w, (unsigned)h, 0,
                    visual->depth, InputOutput, visual->visual, CWColormap, &swa);
  XMapWindow(out.display, out.window);
  XSync(out.display, False);
  const int context_attributes[] = {GLX_CONTEXT_MAJOR_VERSION_ARB,
                                    3,
                                    GLX_CONTEXT_MINOR_VERSION_ARB,
                                    3,
                                    GLX_CONTEXT_PROFILE_MASK_ARB,
                                    GLX_CONTEXT_CORE_PROFILE_BIT_ARB,
                                    None};
  out.context = create(out.display, configs[0], NULL, True, context_attributes);
  if (!out.context || !glXMakeCurrent(out.display, out.window, out.context)) {
    fprintf(stderr, "frame_loop: cannot make a GL 3.3 core context current on the window\n");
    exit(1);
  }
  XFree(visual);
  XFree(configs);
  return out;
}

static void print_samples(const char* name, const double* v, int n) {
  printf(", \"%s\": [", name);
  for (int i = 0; i < n; ++i) printf("%s%.4f", i ? ", " : "", v[i]);
  printf("]");
}

static int usage(const char* why, const char* argument) {
  fprintf(stderr, "frame_loop: %s%s%s\n", why, argument ? ": " : "", argument ? argument : "");
  fputs(
      "usage: frame_loop W H FRAMES [--scene hdr|flat] [--split] [--samples N]\n"
      "  W, H: 1..16384; FRAMES: 1..100000 timed frames (after 3 untimed ones)\n"
      "  --split: a glFinish between each frame's draw and its swap, both parts timed\n"
      "  --samples N: a multisampled window, N 2..16 (the shim resolves it each frame)\n",
      stderr);
  return 2;
}

static int parse_long(const char* text, long low, long high, long* out) {
  char* end = NULL;
  *out = strtol(text, &end, 10);
  return *text && !*end && *out >= low && *out <= high;
}

int main(int argc, char** argv) {
  long size[3] = {0, 0, 0}; /* W, H, FRAMES */
  const long high[3] = {16384, 16384, 100000};
  const char* scene = "hdr";
  int split = 0, positional = 0;
  long samples = 1;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--scene") == 0) {
      scene = i + 1 < argc ? argv[++i] : "";
      if (strcmp(scene, "hdr") != 0 && strcmp(scene, "flat") != 0)
        return usage("--scene takes hdr or flat", scene);
    } else if (strcmp(argv[i], "--samples") == 0) {
      if (i + 1 >= argc || !parse_long(argv[i + 1], 2, 16, &samples))
        return usage("--samples takes a number 2..16", i + 1 < argc ? argv[i + 1] : NULL);
      ++i;
    } else if (strcmp(argv[i], "--split") == 0) {
      split = 1;
    } else if (positional < 3 && parse_long(argv[i], 1, high[positional], &size[positional])) {
      ++positional;
    } else {
      return usage(positional < 3 && argv[i][0] != '-' ? "not a number in range" : "bad argument",
                   argv[i]);
    }
  }
  if (positional != 3) return usage("W, H and FRAMES are needed", NULL);
  const long w = size[0], h = size[1], frames = size[2];
  struct GlWindow win = open_window((int)w, (int)h, (int)samples);

  float* pixels = scene_pixels((int)w, (int)h, strcmp(scene, "flat") == 0);
  if (!pixels) {
    fprintf(stderr, "frame_loop: out of memory for a %ldx%ld scene\n", w, h);
    return 1;
  }
  GLuint vao = 0, source = 0, target = 0, fbo = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenTextures(1, &source);
  glBindTexture(GL_TEXTURE_2D, source);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, (GLsizei)w, (GLsizei)h, 0, GL_RGBA, GL_FLOAT, pixels);
  free(pixels);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glGenTextures(1, &target);
  glBindTexture(GL_TEXTURE_2D, target);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, (GLsizei)w, (GLsizei)h, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               NULL);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    fprintf(stderr, "frame_loop: the RGBA8 framebuffer of the copy is incomplete\n");
    return 1;
  }
  const GLuint program = copy_program();
  glUseProgram(program);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, source);
  glUniform1i(glGetUniformLocation(program, "u_source"), 0);
  glViewport(0, 0, (GLsizei)w, (GLsizei)h);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);

  double* frame_ms = calloc((size_t)frames, sizeof *frame_ms);
  double* copy_ms = calloc((size_t)frames, sizeof *copy_ms);
  double* draw_ms = calloc((size_t)frames, sizeof *draw_ms);
  double* swap_ms = calloc((size_t)frames, sizeof *swap_ms);
  for (long i = -kWarmUp; i < frames; ++i) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFinish();
    double start = now_ms();
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glFinish();
    if (i >= 0) copy_ms[i] = now_ms() - start;

    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    start = now_ms();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    const double drawn = split ? (glFinish(), now_ms()) : start;
    glXSwapBuffers(win.display, win.window);
    glFinish();
    XSync(win.display, False);
    if (i >= 0) {
      frame_ms[i] = now_ms() - start;
      draw_ms[i] = drawn - start;
      swap_ms[i] = frame_ms[i] - draw_ms[i];
    }
  }
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    fprintf(stderr, "frame_loop: GL error 0x%04x\n", error);
    return 1;
  }
  const int n = (int)frames;
  printf(
      "{\"width\": %ld, \"height\": %ld, \"scene\": \"%s\", \"samples\": %ld, \"frames\": %ld, "
      "\"frame_ms\": %.4f, \"copy_ms\": %.4f",
      w, h, scene, samples, frames, median(frame_ms, n), median(copy_ms, n));
  if (split)
    printf(", \"draw_ms\": %.4f, \"swap_ms\": %.4f", median(draw_ms, n), median(swap_ms, n));
  print_samples("frame_samples_ms", frame_ms, n);
  print_samples("copy_samples_ms", copy_ms, n);
  printf("}\n");
  free(frame_ms);
  free(copy_ms);
  free(draw_ms);
  free(swap_ms);
  glXMakeCurrent(win.display, None, NULL);
  glXDestroyContext(win.display, win.context);
  XDestroyWindow(win.display, win.window);
  XCloseDisplay(win.display);
  return 0;
}
