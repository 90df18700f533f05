/* An OSMesa program that knows nothing of the shim: it clears bands of known HDR radiance
 * (1e-3 .. 1e3, linear, GL_FRAMEBUFFER_SRGB on) into its default framebuffer, ends each frame
 * with glFinish, and writes its own buffer as a binary PPM after the last frame. It asserts
 * what a program may assume of its default framebuffer: binding 0 reads back as 0, the draw
 * buffer is the window's, its own GL errors come back to it and no others appear.
 *   osmesa_scene OUT.ppm [frames] [single|threads|cycles]
 * threads: two threads with a context each (OUT.ppm and OUT.ppm.1); cycles: five contexts
 * created, used and destroyed in turn. */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { W = 64, H = 48 };

struct job {
  const char* path;
  int frames;
  int status;
};

static int fail(const char* what) {
  fprintf(stderr, "osmesa_scene: %s\n", what);
  return 1;
}

static void draw_frame(void) {
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.001f, 0.001f, 0.001f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  for (int b = 0; b < 6; ++b) { /* 1e-3 .. 1e2 in decades */
    float v = 1e-3f;
    for (int k = 0; k < b; ++k) v *= 10.0f;
    glScissor(b * (W / 6), 0, W / 6, H / 2);
    glClearColor(v, v * 0.8f, v * 0.6f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  glScissor(4, H / 2 + 4, 8, 8);
  glClearColor(1000.0f, 500.0f, 100.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
}

static int write_ppm(const char* path, const unsigned char* buffer) {
  FILE* out = fopen(path, "wb");
  if (!out) return fail("cannot write the PPM");
  fprintf(out, "P6\n%d %d\n255\n", W, H);
  for (int y = H - 1; y >= 0; --y) { /* OSMesa rows run bottom-up */
    for (int x = 0; x < W; ++x) fwrite(&buffer[(y * W + x) * 4], 1, 3, out);
  }
  return fclose(out) == 0 ? 0 : fail("cannot write the PPM");
}

static int render(const char* path, int frames) {
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
  if (!ctx) return fail("OSMesaCreateContextExt failed");
  unsigned char* buffer = calloc(W * H, 4);
  if (!OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, W, H)) return fail("MakeCurrent failed");
  glEnable(GL_FRAMEBUFFER_SRGB);
  for (int f = 0; f < frames; ++f) {
    GLint binding = -1, draw_buffer = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &binding);
    glGetIntegerv(GL_DRAW_BUFFER, &draw_buffer);
    if (binding != 0) return fail("GL_DRAW_FRAMEBUFFER_BINDING is not 0");
    if (draw_buffer != GL_FRONT && draw_buffer != GL_BACK) return fail("unexpected GL_DRAW_BUFFER");
    draw_frame();
    if (f == 1) glEnable(0x1234); /* an error of our own, pending across the frame end */
    glFinish();
    if (f == 1 && glGetError() != GL_INVALID_ENUM) return fail("our GL error was lost");
    if (glGetError() != GL_NO_ERROR) return fail("a GL error appeared");
  }
  const int status = path ? write_ppm(path, buffer) : 0;
  OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
  OSMesaDestroyContext(ctx);
  free(buffer);
  return status;
}

static void* run_job(void* argument) {
  struct job* j = argument;
  j->status = render(j->path, j->frames);
  return NULL;
}

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : NULL;
  const int frames = argc > 2 ? atoi(argv[2]) : 3;
  const char* mode = argc > 3 ? argv[3] : "single";
  if (strcmp(mode, "threads") == 0) {
    char second[4096];
    snprintf(second, sizeof second, "%s.1", path ? path : "scene.ppm");
    struct job jobs[2] = {{path, frames, 1}, {second, frames, 1}};
    pthread_t threads[2];
    for (int i = 0; i < 2; ++i) pthread_create(&threads[i], NULL, run_job, &jobs[i]);
    for (int i = 0; i < 2; ++i) pthread_join(threads[i], NULL);
    return jobs[0].status || jobs[1].status;
  }
  if (strcmp(mode, "cycles") == 0) {
    for (int i = 0; i < 5; ++i) {
      if (render(i == 4 ? path : NULL, frames)) return 1;
    }
    return 0;
  }
  return render(path, frames);
}
