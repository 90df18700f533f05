/* Reads of a multisampled window, asked every way a program can: glReadPixels and
 * glReadnPixels of colour and depth, glCopyPixels, copies into textures (core, ARB and EXT
 * direct state access), blits (bound and by name), a copy without a read buffer, EXT direct
 * state access of framebuffer 0's draw and read buffers, default-framebuffer parameters;
 * colour clamping in the program's own float framebuffer while the window is redirected;
 * glXSwapBuffersMscOML. Every check holds for a real window; under the shim it must hold the
 * same.   window_reads_probe */
#define GL_GLEXT_PROTOTYPES
#define GLX_GLXEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glx.h>
#include <GL/glxext.h>
#include <X11/Xlib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "glx_window.h"

enum { kWidth = 64, kHeight = 48 };

static int failures = 0;

/* EXT direct state access: libGL does not export it, programs ask glXGetProcAddress. */
static PFNGLFRAMEBUFFERDRAWBUFFEREXTPROC framebuffer_draw_buffer;
static PFNGLFRAMEBUFFERREADBUFFEREXTPROC framebuffer_read_buffer;
static PFNGLGETFRAMEBUFFERPARAMETERIVEXTPROC get_framebuffer_parameter;
static PFNGLCOPYTEXTURESUBIMAGE2DEXTPROC copy_texture_sub_image_2d;

static void* proc(const char* name) {
  return (void*)glXGetProcAddressARB((const GLubyte*)name);
}

static void check(int ok, const char* what) {
  if (!ok) {
    fprintf(stderr, "window_reads_probe: %s\n", what);
    ++failures;
  }
}

static void no_error(const char* after) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    fprintf(stderr, "window_reads_probe: GL error 0x%x after %s\n", e, after);
    ++failures;
  }
}

static int near(float value, float expected) {
  return fabsf(value - expected) < 0.01f;
}

/* The window: green 0.5 everywhere, depth 0.5, a red 0.75 square at (8, 8)..(24, 24). */
static void draw_window(void) {
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.25f, 0.5f, 0.75f, 1.0f);
  glClearDepth(0.5);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  glScissor(8, 8, 16, 16);
  glClearColor(0.75f, 0.5f, 0.25f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
}

/* The texel at (x, y) of level 0 of the bound 2D texture, as floats. */
static void texel(int x, int y, int width, float rgba[4]) {
  static float image[kWidth * kHeight * 4];
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, image);
  memcpy(rgba, image + (y * width + x) * 4, 4 * sizeof(float));
}

static float depth_texel(int x, int y, int width) {
  static float image[kWidth * kHeight];
  glGetTexImage(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT, GL_FLOAT, image);
  return image[y * width + x];
}

static void check_reads(void) {
  unsigned char px[4] = {0};
  float depth = 0, rgba[4] = {0};
  glReadPixels(16, 16, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
  check(abs(px[0] - 191) <= 1 && abs(px[1] - 128) <= 1 && abs(px[2] - 64) <= 1,
        "glReadPixels: not the square's colour");
  glReadPixels(40, 30, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
  check(near(depth, 0.5f), "glReadPixels: the depth is not 0.5");
  glReadnPixels(40, 30, 1, 1, GL_RGBA, GL_FLOAT, sizeof rgba, rgba);
  check(near(rgba[0], 0.25f) && near(rgba[1], 0.5f), "glReadnPixels: not the clear colour");
  no_error("reading pixels");
}

static void check_copies(void) {
  GLuint tex[2];
  float rgba[4];
  glGenTextures(2, tex);
  glBindTexture(GL_TEXTURE_2D, tex[0]);
  glCopyTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 0, 0, 32, 32, 0);
  texel(16, 16, 32, rgba);
  check(near(rgba[0], 0.75f) && near(rgba[2], 0.25f), "glCopyTexImage2D: not the square");
  texel(2, 2, 32, rgba);
  check(near(rgba[0], 0.25f), "glCopyTexImage2D: not the clear colour");
  glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 40, 30, 4, 4); /* clear colour into the corner */
  texel(17, 17, 32, rgba);
  check(near(rgba[0], 0.75f), "glCopyTexSubImage2D: changed what it did not copy");
  glCopyTextureSubImage2D(tex[0], 0, 16, 16, 40, 30, 8, 8); /* ARB: over the square */
  texel(17, 17, 32, rgba);
  check(near(rgba[0], 0.25f), "glCopyTextureSubImage2D: not the clear colour");
  copy_texture_sub_image_2d(tex[0], GL_TEXTURE_2D, 0, 0, 0, 8, 8, 4, 4); /* EXT: square */
  texel(1, 1, 32, rgba);
  check(near(rgba[0], 0.75f), "glCopyTextureSubImage2DEXT: not the square");
  no_error("copying colour");

  glBindTexture(GL_TEXTURE_2D, tex[1]);
  glCopyTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, 0, 0, 16, 16, 0);
  check(near(depth_texel(4, 4, 16), 0.5f), "glCopyTexImage2D of depth: not 0.5");
  no_error("copying depth");
  glDeleteTextures(2, tex);

  /* glCopyPixels: the square's corner to (40, 30), then read there. */
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, kWidth, 0, kHeight, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glRasterPos2i(40, 30);
  glCopyPixels(8, 8, 4, 4, GL_COLOR);
  glReadPixels(41, 31, 1, 1, GL_RGBA, GL_FLOAT, rgba);
  check(near(rgba[0], 0.75f) && near(rgba[2], 0.25f), "glCopyPixels: did not copy the square");
  no_error("glCopyPixels");

  /* Without a read buffer, copying colour from the window fails. */
  glGenTextures(1, tex);
  glBindTexture(GL_TEXTURE_2D, tex[0]);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 8, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
  glReadBuffer(GL_NONE);
  glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 0, 0, 8, 8);
  check(glGetError() == GL_INVALID_OPERATION, "a copy without a read buffer did not fail");
  glReadBuffer(GL_BACK);
  glDeleteTextures(1, tex);
}

/* Blits from the window into an RGBA8 framebuffer of the program's, bound and by name: the
 * window's multisampled colour resolves into it. */
static void check_blits(void) {
  GLuint fbo = 0, rb = 0;
  unsigned char px[4] = {0};
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, kWidth, kHeight);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  glBlitFramebuffer(0, 0, kWidth, kHeight, 0, 0, kWidth, kHeight, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glReadPixels(16, 16, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
  check(abs(px[0] - 191) <= 1 && abs(px[2] - 64) <= 1, "glBlitFramebuffer: not the square");
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBlitNamedFramebuffer(0, fbo, 0, 0, kWidth, kHeight, 0, 0, kWidth, kHeight, GL_COLOR_BUFFER_BIT,
                         GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glReadPixels(40, 30, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
  check(abs(px[0] - 64) <= 1 && abs(px[1] - 128) <= 1, "glBlitNamedFramebuffer(0): not the clear");
  GLint read = -1;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glBlitNamedFramebuffer(0, fbo, 0, 0, 8, 8, 0, 0, 8, 8, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  check(read == (GLint)fbo, "glBlitNamedFramebuffer changed the read binding");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteRenderbuffers(1, &rb);
  no_error("blits from the window");
}

static void check_direct_state_access(int samples) {
  GLint v = 0;
  framebuffer_draw_buffer(0, GL_FRONT);
  get_framebuffer_parameter(0, GL_DRAW_BUFFER, &v);
  check(v == GL_FRONT, "EXT: framebuffer 0's draw buffer is not GL_FRONT");
  glGetIntegerv(GL_DRAW_BUFFER, &v);
  check(v == GL_FRONT, "EXT: GL_DRAW_BUFFER is not GL_FRONT");
  framebuffer_draw_buffer(0, GL_BACK);
  framebuffer_read_buffer(0, GL_FRONT);
  get_framebuffer_parameter(0, GL_READ_BUFFER, &v);
  check(v == GL_FRONT, "EXT: framebuffer 0's read buffer is not GL_FRONT");
  framebuffer_read_buffer(0, GL_BACK);
  glGetIntegerv(GL_READ_BUFFER, &v);
  check(v == GL_BACK, "EXT: GL_READ_BUFFER is not GL_BACK again");
  no_error("EXT direct state access");

  glGetFramebufferParameteriv(GL_DRAW_FRAMEBUFFER, GL_DOUBLEBUFFER, &v);
  check(v == 1, "the default framebuffer is not double-buffered");
  glGetFramebufferParameteriv(GL_DRAW_FRAMEBUFFER, GL_SAMPLES, &v);
  check(v == samples, "the default framebuffer's GL_SAMPLES is not the config's");
  glGetFramebufferParameteriv(GL_READ_FRAMEBUFFER, GL_SAMPLE_BUFFERS, &v);
  check(v == (samples > 0), "the default framebuffer's GL_SAMPLE_BUFFERS is wrong");
  no_error("default framebuffer parameters");
  glGetFramebufferParameteriv(GL_DRAW_FRAMEBUFFER, GL_FRAMEBUFFER_DEFAULT_WIDTH, &v);
  check(glGetError() == GL_INVALID_OPERATION,
        "GL_FRAMEBUFFER_DEFAULT_WIDTH of the default framebuffer did not fail");
}

/* A quad of vertex colour 2 drawn into an RGBA32F framebuffer of the program's: what reaches it
 * is 1 while vertex colours are clamped, 2 while they are not. */
static float quad_in_float_framebuffer(GLuint fbo) {
  float rgba[4] = {0};
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, 8, 8);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glColor4f(2.0f, 2.0f, 2.0f, 1.0f);
  glBegin(GL_QUADS);
  glVertex2f(-1, -1);
  glVertex2f(1, -1);
  glVertex2f(1, 1);
  glVertex2f(-1, 1);
  glEnd();
  glReadPixels(4, 4, 1, 1, GL_RGBA, GL_FLOAT, rgba);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, kWidth, kHeight);
  return rgba[0];
}

static void check_clamping(void) {
  GLuint fbo = 0, rb = 0;
  GLint v = -1;
  glGenFramebuffers(1, &fbo);
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, 8, 8);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glGetIntegerv(GL_CLAMP_VERTEX_COLOR, &v);
  check(v == GL_TRUE, "GL_CLAMP_VERTEX_COLOR is not GL_TRUE at first");
  check(near(quad_in_float_framebuffer(fbo), 1.0f), "clamped vertex colours reached 2");
  glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE);
  glGetIntegerv(GL_CLAMP_VERTEX_COLOR, &v);
  check(v == GL_FALSE, "GL_CLAMP_VERTEX_COLOR is not GL_FALSE after glClampColor");
  check(near(quad_in_float_framebuffer(fbo), 2.0f), "unclamped vertex colours did not reach 2");
  glPushAttrib(GL_LIGHTING_BIT);
  glClampColor(GL_CLAMP_VERTEX_COLOR, GL_TRUE);
  check(near(quad_in_float_framebuffer(fbo), 1.0f), "glClampColor(GL_TRUE) did not clamp");
  glPopAttrib();
  glGetIntegerv(GL_CLAMP_VERTEX_COLOR, &v);
  check(v == GL_FALSE, "glPopAttrib did not restore GL_CLAMP_VERTEX_COLOR");
  check(near(quad_in_float_framebuffer(fbo), 2.0f), "after glPopAttrib colours are clamped");
  glClampColor(GL_CLAMP_VERTEX_COLOR, GL_TRUE);
  check(near(quad_in_float_framebuffer(fbo), 1.0f), "clamping again did not clamp");
  glDeleteFramebuffers(1, &fbo);
  glDeleteRenderbuffers(1, &rb);
  no_error("colour clamping");
}

int main(void) {
  const int attributes[] = {GLX_DRAWABLE_TYPE,
                            GLX_WINDOW_BIT,
                            GLX_RENDER_TYPE,
                            GLX_RGBA_BIT,
                            GLX_DOUBLEBUFFER,
                            True,
                            GLX_DEPTH_SIZE,
                            24,
                            GLX_STENCIL_SIZE,
                            8,
                            GLX_SAMPLE_BUFFERS,
                            1,
                            GLX_SAMPLES,
                            4,
                            None};
  struct glx_window window;
  if (!glx_window_open(&window, "window_reads_probe", attributes, kWidth, kHeight, NULL)) return 1;
  Display* d = window.display;
  const Window win = window.window;
  int samples = 0;
  glXGetFBConfigAttrib(d, window.config, GLX_SAMPLES, &samples);
  GLXContext ctx = glx_window_context(&window, 4, 5, GLX_CONTEXT_COMPATIBILITY_PROFILE_BIT_ARB);
  if (!ctx || !glXMakeCurrent(d, win, ctx)) return 1;
  PFNGLXSWAPBUFFERSMSCOMLPROC swap_msc =
      (PFNGLXSWAPBUFFERSMSCOMLPROC)glXGetProcAddressARB((const GLubyte*)"glXSwapBuffersMscOML");
  framebuffer_draw_buffer = (PFNGLFRAMEBUFFERDRAWBUFFEREXTPROC)proc("glFramebufferDrawBufferEXT");
  framebuffer_read_buffer = (PFNGLFRAMEBUFFERREADBUFFEREXTPROC)proc("glFramebufferReadBufferEXT");
  get_framebuffer_parameter =
      (PFNGLGETFRAMEBUFFERPARAMETERIVEXTPROC)proc("glGetFramebufferParameterivEXT");
  copy_texture_sub_image_2d = (PFNGLCOPYTEXTURESUBIMAGE2DEXTPROC)proc("glCopyTextureSubImage2DEXT");
  if (!framebuffer_draw_buffer || !framebuffer_read_buffer || !get_framebuffer_parameter ||
      !copy_texture_sub_image_2d)
    return 1;
  glViewport(0, 0, kWidth, kHeight);

  draw_window();
  check_reads();
  check_copies();
  draw_window();
  check_blits();
  check_direct_state_access(samples);
  check_clamping();
  glXSwapBuffers(d, win);
  no_error("the swap");

  draw_window();
  check_reads();
  check(swap_msc && swap_msc(d, win, 0, 0, 0) >= 0, "glXSwapBuffersMscOML failed");
  no_error("the swap at a media stream counter");

  glXMakeCurrent(d, None, NULL);
  glXDestroyContext(d, ctx);
  glx_window_close(&window);
  if (!failures) printf("window_reads_probe: every check holds\n");
  return failures ? 1 : 0;
}
