/* An OSMesa program that knows nothing of the shim: it clears bands of known HDR radiance
 * (1e-3 .. 1e3) into its default framebuffer, ends each frame with glFinish, and writes its
 * own buffer as a binary PPM (argv[1]) after the last frame. It asserts what a program may
 * assume of its default framebuffer: binding 0 reads back as 0, the draw buffer is the
 * window's, no GL error appears. */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <stdio.h>
#include <stdlib.h>

enum { W = 64, H = 48 };

static int fail(const char* what) {
  fprintf(stderr, "osmesa_scene: %s\n", what);
  return 1;
}

int main(int argc, char** argv) {
  const int frames = argc > 2 ? atoi(argv[2]) : 3;
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
  if (!ctx) return fail("OSMesaCreateContextExt failed");
  static unsigned char buffer[W * H * 4];
  if (!OSMesaMakeCurrent(ctx, buffer, GL_UNSIGNED_BYTE, W, H)) return fail("MakeCurrent failed");
  glEnable(GL_FRAMEBUFFER_SRGB); /* we write linear radiance */
  for (int f = 0; f < frames; ++f) {
    GLint binding = -1, draw_buffer = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &binding);
    glGetIntegerv(GL_DRAW_BUFFER, &draw_buffer);
    if (binding != 0) return fail("GL_DRAW_FRAMEBUFFER_BINDING is not 0");
    if (draw_buffer != GL_FRONT && draw_buffer != GL_BACK) return fail("unexpected GL_DRAW_BUFFER");
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.001f, 0.001f, 0.001f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_SCISSOR_TEST);
    /* Six bands, 1e-3 .. 1e2 in decades, and a small patch of 1e3 with a colour. */
    for (int b = 0; b < 6; ++b) {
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
    glFinish();
    if (glGetError() != GL_NO_ERROR) return fail("a GL error appeared");
  }
  if (argc > 1) {
    FILE* out = fopen(argv[1], "wb");
    if (!out) return fail("cannot write the PPM");
    fprintf(out, "P6\n%d %d\n255\n", W, H);
    for (int y = H - 1; y >= 0; --y) { /* OSMesa rows run bottom-up */
      for (int x = 0; x < W; ++x) fwrite(&buffer[(y * W + x) * 4], 1, 3, out);
    }
    fclose(out);
  }
  OSMesaDestroyContext(ctx);
  return 0;
}
