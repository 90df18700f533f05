/* The program shim_bench.py's textures section times: a GLX window (GL 3.3 core) into which it
 * uploads COUNT RGBA8 textures of SIZE x SIZE with glTexImage2D, each into a new texture and
 * bounded by glFinish, timed by the wall clock; every texture's bytes differ from the others'
 * (so that each is hashed and dumped anew), or with --same are the same each time (a pack hit
 * every time). The pixels are made before the clock starts. It prints one JSON line: the
 * upload's megabytes, the median and every sample in ms. With --fresh-copies it uploads nothing
 * and times COUNT copies of a texture's bytes into newly allocated memory instead (kept to the
 * end, as a dump's queue keeps them): what a dump's copy costs before any of its own work.
 * With --pbo each upload reads from a pixel unpack buffer, filled with its bytes before the
 * clock starts (games that stream textures).
 *   upload_loop SIZE COUNT [--same | --fresh-copies | --pbo] */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glx.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef GLXContext (*CreateContextAttribs)(Display*, GLXFBConfig, GLXContext, Bool, const int*);

static int fail(const char* what) {
  fprintf(stderr, "upload_loop: %s\n", what);
  return 1;
}

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int by_value(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

int main(int argc, char** argv) {
  if (argc < 3) return fail("usage: upload_loop SIZE COUNT [--same | --fresh-copies | --pbo]");
  const int size = atoi(argv[1]), count = atoi(argv[2]);
  const int same = argc > 3 && strcmp(argv[3], "--same") == 0;
  const int fresh_copies = argc > 3 && strcmp(argv[3], "--fresh-copies") == 0;
  const int from_buffer = argc > 3 && strcmp(argv[3], "--pbo") == 0;
  if (size < 1 || size > 8192 || count < 1 || count > 10000)
    return fail("SIZE 1..8192, COUNT 1..10000");
  Display* d = XOpenDisplay(NULL);
  if (!d) return fail("cannot open the X display");
  /* clang-format off */
  const int attributes[] = {GLX_X_RENDERABLE, True, GLX_DRAWABLE_TYPE, GLX_WINDOW_BIT,
                            GLX_RENDER_TYPE, GLX_RGBA_BIT, GLX_DOUBLEBUFFER, True,
                            GLX_RED_SIZE, 8, GLX_GREEN_SIZE, 8, GLX_BLUE_SIZE, 8, None};
  const int context_attributes[] = {GLX_CONTEXT_MAJOR_VERSION_ARB, 3, GLX_CONTEXT_MINOR_VERSION_ARB, 3,
                                    GLX_CONTEXT_PROFILE_MASK_ARB, GLX_CONTEXT_CORE_PROFILE_BIT_ARB, None};
  /* clang-format on */
  int n = 0;
  GLXFBConfig* configs = glXChooseFBConfig(d, DefaultScreen(d), attributes, &n);
  if (!configs || n == 0) return fail("no FBConfig");
  XVisualInfo* visual = glXGetVisualFromFBConfig(d, configs[0]);
  if (!visual) return fail("no visual");
  XSetWindowAttributes swa;
  memset(&swa, 0, sizeof swa);
  swa.colormap = XCreateColormap(d, RootWindow(d, visual->screen), visual->visual, AllocNone);
  Window window = XCreateWindow(d, RootWindow(d, visual->screen), 0, 0, 64, 64, 0, visual->depth,
                                InputOutput, visual->visual, CWColormap, &swa);
  XMapWindow(d, window);
  XSync(d, False);
  CreateContextAttribs create =
      (CreateContextAttribs)glXGetProcAddressARB((const GLubyte*)"glXCreateContextAttribsARB");
  GLXContext ctx = create ? create(d, configs[0], NULL, True, context_attributes) : NULL;
  if (!ctx || !glXMakeContextCurrent(d, window, window, ctx)) return fail("no 3.3 core context");

  const size_t bytes = (size_t)size * size * 4;
  unsigned char* pixels = malloc(bytes * (same ? 1 : (size_t)count)); /* made before timing */
  double* samples = malloc(sizeof(double) * (size_t)count);
  if (!pixels || !samples) return fail("out of memory");
  for (int i = 0; i < (same ? 1 : count); ++i) {
    unsigned char* p = pixels + bytes * (size_t)i;
    for (size_t k = 0; k < bytes; ++k) p[k] = (unsigned char)((k * 2654435761u >> 13) + i * 31);
  }
  glClear(GL_COLOR_BUFFER_BIT);
  glXSwapBuffers(d, window);
  for (int i = 0; i < count && fresh_copies; ++i) {
    const double start = now_ms();
    unsigned char* copy = malloc(bytes); /* never freed before the end: fresh each time */
    if (!copy) return fail("out of memory");
    memcpy(copy, pixels + bytes * (size_t)i, bytes);
    samples[i] = now_ms() - start;
    if (copy[bytes / 2] != pixels[bytes * (size_t)i + bytes / 2]) return fail("the copy differs");
  }
  for (int i = 0; i < count && !fresh_copies; ++i) {
    GLuint texture = 0, buffer = 0;
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    const unsigned char* source = pixels + (same ? 0 : bytes * (size_t)i);
    if (from_buffer) {
      glGenBuffers(1, &buffer);
      glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffer);
      glBufferData(GL_PIXEL_UNPACK_BUFFER, (GLsizeiptr)bytes, source, GL_STREAM_DRAW);
      source = NULL; /* offset 0 into it */
    }
    glFinish();
    const double start = now_ms();
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, size, size, 0, GL_RGBA, GL_UNSIGNED_BYTE, source);
    glFinish();
    samples[i] = now_ms() - start;
    if (from_buffer) {
      glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
      glDeleteBuffers(1, &buffer);
    }
    glDeleteTextures(1, &texture);
  }
  if (glGetError() != GL_NO_ERROR) return fail("a GL error");
  printf("{\"size\": %d, \"mb\": %.6f, \"samples_ms\": [", size, bytes / 1048576.0);
  for (int i = 0; i < count; ++i) printf("%s%.4f", i ? ", " : "", samples[i]);
  qsort(samples, (size_t)count, sizeof(double), by_value);
  printf("], \"upload_ms\": %.4f}\n", samples[count / 2]);
  glXMakeContextCurrent(d, None, None, NULL);
  glXDestroyContext(d, ctx);
  XDestroyWindow(d, window);
  XCloseDisplay(d);
  free(pixels);
  free(samples);
  return 0;
}
