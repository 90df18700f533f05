/* A GLX program (3.3 core) that uploads texture_pattern.h's texture and draws it over the
 * whole window (texture coordinate 0,0 at the bottom left) with a shader that writes what it
 * samples, for `frames` frames. How it uploads:
 *   rgba      glTexImage2D, RGBA8, from inside a wider buffer (GL_UNPACK_ROW_LENGTH 20,
 *             GL_UNPACK_SKIP_PIXELS 2, GL_UNPACK_ALIGNMENT 1): what GL reads is the pattern
 *   subimage  glTexImage2D without pixels, then glTexSubImage2D of the whole level
 *   mipmaps   rgba's level 0 and every level below it (its own halvings, to 1x1), sampled
 *             with GL_LINEAR_MIPMAP_LINEAR: a mismatched level would leave it incomplete (black)
 *   dxt1      glCompressedTexImage2D of the pattern's DXT1 blocks
 *   storage   glTexStorage2D of every level (immutable), then glTexSubImage2D of level 0 and
 *             of each level below it (mipmaps' levels), sampled as mipmaps is
 *   dxt1-storage  glTexStorage2D of DXT1 (one level), then glCompressedTexSubImage2D
 *   pbo       rgba's upload from a pixel unpack buffer, at an offset into it
 *   dsa       glCreateTextures, glTextureStorage2D, glTextureSubImage2D (GL 4.5)
 *   textured_quad MODE [frames] */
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

enum { kBufferOffset = 64 }; /* where pbo's rows start in its buffer */

/* The pattern as rgba8 rows inside a buffer 20 texels wide, 2 in; from a pixel unpack buffer
 * holding the same bytes at kBufferOffset when `from_buffer`. */
static void upload_from_wider_buffer(int from_buffer) {
  static unsigned char tight[kPatternSize * kPatternSize * 4];
  static unsigned char wide[kBufferOffset + kPatternSize * 20 * 4];
  pattern_rgba8(tight);
  memset(wide, 0x5A, sizeof wide);
  unsigned char* rows = from_buffer ? wide + kBufferOffset : wide;
  for (int row = 0; row < kPatternSize; ++row)
    memcpy(&rows[(row * 20 + 2) * 4], &tight[row * kPatternSize * 4], kPatternSize * 4);
  GLuint buffer = 0;
  if (from_buffer) {
    glGenBuffers(1, &buffer);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffer);
    glBufferData(GL_PIXEL_UNPACK_BUFFER, sizeof wide, wide, GL_STATIC_DRAW);
  }
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 20);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 2);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kPatternSize, kPatternSize, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               from_buffer ? (const void*)(size_t)kBufferOffset : wide);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (from_buffer) {
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    glDeleteBuffers(1, &buffer);
  }
}

/* Each level below 0: the level above's top-left texel, everywhere (the program's own data),
 * by glTexImage2D or, into allocated storage, glTexSubImage2D. */
static void upload_lower_levels(const unsigned char* tight, int sub_image) {
  static unsigned char level[kPatternSize * kPatternSize * 4];
  for (int l = 1, size = kPatternSize / 2; size >= 1; ++l, size /= 2) {
    for (int i = 0; i < size * size; ++i) memcpy(&level[i * 4], tight, 4);
    if (sub_image)
      glTexSubImage2D(GL_TEXTURE_2D, l, 0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, level);
    else
      glTexImage2D(GL_TEXTURE_2D, l, GL_RGBA8, size, size, 0, GL_RGBA, GL_UNSIGNED_BYTE, level);
  }
}

static int upload(const char* mode) {
  static unsigned char tight[kPatternSize * kPatternSize * 4];
  pattern_rgba8(tight);
  GLint min_filter = GL_LINEAR;
  if (strcmp(mode, "rgba") == 0 || strcmp(mode, "pbo") == 0) {
    upload_from_wider_buffer(strcmp(mode, "pbo") == 0);
  } else if (strcmp(mode, "subimage") == 0) {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kPatternSize, kPatternSize, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, NULL);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kPatternSize, kPatternSize, GL_RGBA, GL_UNSIGNED_BYTE,
                    tight);
  } else if (strcmp(mode, "mipmaps") == 0) {
    upload_from_wider_buffer(0);
    upload_lower_levels(tight, 0);
    min_filter = GL_LINEAR_MIPMAP_LINEAR;
  } else if (strcmp(mode, "storage") == 0) {
    int levels = 1;
    for (int size = kPatternSize; size > 1; size /= 2) ++levels;
    glTexStorage2D(GL_TEXTURE_2D, levels, GL_RGBA8, kPatternSize, kPatternSize);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kPatternSize, kPatternSize, GL_RGBA, GL_UNSIGNED_BYTE,
                    tight);
    upload_lower_levels(tight, 1);
    min_filter = GL_LINEAR_MIPMAP_LINEAR;
  } else if (strcmp(mode, "dxt1-storage") == 0) {
    static unsigned char blocks[kPatternDxt1Bytes];
    pattern_dxt1(blocks);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_COMPRESSED_RGB_S3TC_DXT1_EXT, kPatternSize, kPatternSize);
    glCompressedTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kPatternSize, kPatternSize,
                              GL_COMPRESSED_RGB_S3TC_DXT1_EXT, kPatternDxt1Bytes, blocks);
  } else if (strcmp(mode, "dsa") == 0) {
    /* A texture of its own, never bound to a target by the program: unit 0 samples it. */
    GLuint texture = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &texture);
    glTextureStorage2D(texture, 1, GL_RGBA8, kPatternSize, kPatternSize);
    glTextureSubImage2D(texture, 0, 0, 0, kPatternSize, kPatternSize, GL_RGBA, GL_UNSIGNED_BYTE,
                        tight);
    glBindTextureUnit(0, texture);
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
  if (argc < 2)
    return fail(
        "usage: textured_quad rgba|subimage|mipmaps|dxt1|storage|dxt1-storage|pbo|dsa [frames]");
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
