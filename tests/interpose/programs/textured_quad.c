/* A GLX program (3.3 core) that uploads texture_pattern.h's texture and draws it over the
 * whole window (texture coordinate 0,0 at the bottom left) with a shader that writes what it
 * samples, for `frames` frames. How it uploads:
 *   rgba      glTexImage2D, RGBA8, from inside a wider buffer (GL_UNPACK_ROW_LENGTH 20,
 *             GL_UNPACK_SKIP_PIXELS 2, GL_UNPACK_ALIGNMENT 1): what GL reads is the pattern
 *   subimage  glTexImage2D without pixels, then glTexSubImage2D of the whole level
 *   mipmaps   rgba's level 0 and every level below it (its own halvings, to 1x1), sampled
 *             with GL_LINEAR_MIPMAP_LINEAR: a mismatched level would leave it incomplete (black)
 *   dxt1      glCompressedTexImage2D of the pattern's DXT1 blocks
 *   textured_quad rgba|subimage|mipmaps|dxt1 [frames] */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glx.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glx_window.h"
#include "texture_pattern.h"

static int fail(const char* what) {
  fprintf(stderr, "textured_quad: %s\n", what);
  return 1;
}

static const char* vertex_source =
    "#version 330 core\n"
    "layout(location = 0) in vec2 p;\n"
    "out vec2 uv;\n"
    "void main() { uv = p * 0.5 + 0.5; gl_Position = vec4(p, 0.0, 1.0); }\n";
static const char* fragment_source =
    "#version 330 core\n"
    "uniform sampler2D picture;\n"
    "in vec2 uv;\n"
    "out vec4 o;\n"
    "void main() { o = texture(picture, uv); }\n";

/* The pattern as rgba8 rows inside a buffer 20 texels wide, 2 in. */
static void upload_from_wider_buffer(void) {
  static unsigned char tight[kPatternSize * kPatternSize * 4];
  static unsigned char wide[kPatternSize * 20 * 4];
  pattern_rgba8(tight);
  memset(wide, 0x5A, sizeof wide);
  for (int row = 0; row < kPatternSize; ++row)
    memcpy(&wide[(row * 20 + 2) * 4], &tight[row * kPatternSize * 4], kPatternSize * 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 20);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 2);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kPatternSize, kPatternSize, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               wide);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
}

static int upload(const char* mode) {
  static unsigned char tight[kPatternSize * kPatternSize * 4];
  pattern_rgba8(tight);
  GLint min_filter = GL_LINEAR;
  if (strcmp(mode, "rgba") == 0) {
    upload_from_wider_buffer();
  } else if (strcmp(mode, "subimage") == 0) {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kPatternSize, kPatternSize, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, NULL);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kPatternSize, kPatternSize, GL_RGBA, GL_UNSIGNED_BYTE,
                    tight);
  } else if (strcmp(mode, "mipmaps") == 0) {
    upload_from_wider_buffer();
    /* Each level: the level above's top-left texel, everywhere (the program's own data). */
    static unsigned char level[kPatternSize * kPatternSize * 4];
    for (int l = 1, size = kPatternSize / 2; size >= 1; ++l, size /= 2) {
      for (int i = 0; i < size * size; ++i) memcpy(&level[i * 4], tight, 4);
      glTexImage2D(GL_TEXTURE_2D, l, GL_RGBA8, size, size, 0, GL_RGBA, GL_UNSIGNED_BYTE, level);
    }
    min_filter = GL_LINEAR_MIPMAP_LINEAR;
  } else if (strcmp(mode, "dxt1") == 0) {
    static unsigned char blocks[kPatternDxt1Bytes];
    pattern_dxt1(blocks);
    glCompressedTexImage2D(GL_TEXTURE_2D, 0, GL_COMPRESSED_RGB_S3TC_DXT1_EXT, kPatternSize,
                           kPatternSize, 0, kPatternDxt1Bytes, blocks);
  } else {
    return 0;
  }
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min_filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return glGetError() == GL_NO_ERROR;
}

int main(int argc, char** argv) {
  if (argc < 2) return fail("usage: textured_quad rgba|subimage|mipmaps|dxt1 [frames]");
  const int frames = argc > 2 ? atoi(argv[2]) : 3;
  const int size = 64;
  /* clang-format off */
  const int attributes[] = {
      GLX_X_RENDERABLE, True, GLX_DRAWABLE_TYPE, GLX_WINDOW_BIT, GLX_RENDER_TYPE, GLX_RGBA_BIT,
      GLX_DOUBLEBUFFER, True, GLX_RED_SIZE, 8, GLX_GREEN_SIZE, 8, GLX_BLUE_SIZE, 8, None};
  /* clang-format on */
  struct glx_window window;
  if (!glx_window_open(&window, "textured_quad", attributes, size, size, "textured_quad")) return 1;
  GLXContext ctx = glx_window_context(&window, 3, 3, GLX_CONTEXT_CORE_PROFILE_BIT_ARB);
  if (!ctx) return fail("cannot create the context");
  if (!glXMakeContextCurrent(window.display, window.window, window.window, ctx))
    return fail("MakeCurrent failed");

  GLuint program = glx_window_shader_program(vertex_source, fragment_source);
  glUseProgram(program);
  GLuint vao = 0, vbo = 0, texture = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  static const float quad[] = {-1, -1, 1, -1, -1, 1, 1, 1};
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, 0);
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  if (!upload(argv[1])) return fail("the upload failed (or an unknown mode)");
  glEnable(GL_FRAMEBUFFER_SRGB); /* it writes linear values */
  for (int f = 0; f < frames; ++f) {
    glViewport(0, 0, size, size);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glXSwapBuffers(window.display, window.window);
  }
  if (glGetError() != GL_NO_ERROR) return fail("a GL error");
  glDeleteTextures(1, &texture);
  glXMakeContextCurrent(window.display, None, None, NULL);
  glXDestroyContext(window.display, ctx);
  glx_window_close(&window);
  return 0;
}
