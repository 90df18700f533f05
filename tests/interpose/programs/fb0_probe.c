/* What a program may ask of its window's framebuffer, asked through the less common paths:
 * direct state access with framebuffer 0, attachment queries on the default attachments,
 * invalidation with GL_COLOR/GL_DEPTH, the attribute stack restoring the draw buffer,
 * deleting the bound framebuffer, and front-buffer rendering ended by glFlush. Every check
 * holds for a real window; under the shim it must hold the same.   fb0_probe */
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/glx.h>
#include <X11/Xlib.h>
#include <stdio.h>
#include <string.h>

#include "glx_window.h"

static int failures = 0;

static void check(int ok, const char* what) {
  if (!ok) {
    fprintf(stderr, "fb0_probe: %s\n", what);
    ++failures;
  }
}

static void no_error(const char* after) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    fprintf(stderr, "fb0_probe: GL error 0x%x after %s\n", e, after);
    ++failures;
  }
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
                            None};
  struct glx_window window;
  if (!glx_window_open(&window, "fb0_probe", attributes, 64, 48, NULL)) return 1;
  Display* d = window.display;
  const Window win = window.window;
  GLXContext ctx = glx_window_context(&window, 4, 5, GLX_CONTEXT_COMPATIBILITY_PROFILE_BIT_ARB);
  if (!ctx || !glXMakeCurrent(d, win, ctx)) return 1;
  GLint v = 0;

  /* Attachment queries on the window's attachments. */
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_BACK_LEFT,
                                        GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &v);
  check(v == GL_FRAMEBUFFER_DEFAULT, "GL_BACK_LEFT is not GL_FRAMEBUFFER_DEFAULT");
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_DEPTH,
                                        GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &v);
  check(v == 24, "GL_DEPTH is not 24 bits");
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_BACK_LEFT,
                                        GL_FRAMEBUFFER_ATTACHMENT_RED_SIZE, &v);
  check(v == 8, "GL_BACK_LEFT red is not 8 bits");
  glGetNamedFramebufferAttachmentParameteriv(0, GL_BACK_LEFT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE,
                                             &v);
  check(v == GL_FRAMEBUFFER_DEFAULT, "named: GL_BACK_LEFT is not GL_FRAMEBUFFER_DEFAULT");
  no_error("attachment queries");

  /* Direct state access with framebuffer 0. */
  check(glCheckNamedFramebufferStatus(0, GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE,
        "framebuffer 0 is not complete");
  glNamedFramebufferDrawBuffer(0, GL_BACK);
  glNamedFramebufferReadBuffer(0, GL_BACK);
  const GLfloat bright[4] = {0.25f, 0.5f, 0.75f, 1.0f};
  glClearNamedFramebufferfv(0, GL_COLOR, 0, bright);
  GLfloat px[4] = {0};
  glReadPixels(3, 3, 1, 1, GL_RGBA, GL_FLOAT, px);
  check(px[1] > 0.49f && px[1] < 0.51f, "glClearNamedFramebufferfv(0) did not clear the window");
  GLuint fbo = 0, rb = 0;
  glCreateFramebuffers(1, &fbo); /* DSA needs the object itself, not just the name */
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 64, 48);
  glNamedFramebufferRenderbuffer(fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  glBlitNamedFramebuffer(0, fbo, 0, 0, 64, 48, 0, 0, 64, 48, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  unsigned char rgba[4] = {0};
  glReadPixels(3, 3, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  check(rgba[1] > 120 && rgba[1] < 135, "blitting framebuffer 0 did not copy the window");
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  no_error("direct state access");

  /* Invalidation names the window's buffers GL_COLOR / GL_DEPTH / GL_STENCIL. */
  const GLenum window_buffers[3] = {GL_COLOR, GL_DEPTH, GL_STENCIL};
  glInvalidateFramebuffer(GL_FRAMEBUFFER, 3, window_buffers);
  glInvalidateSubFramebuffer(GL_DRAW_FRAMEBUFFER, 1, window_buffers, 0, 0, 8, 8);
  glInvalidateNamedFramebufferData(0, 2, window_buffers);
  no_error("invalidation");

  /* The attribute stack puts the draw buffer back. */
  glPushAttrib(GL_COLOR_BUFFER_BIT);
  glDrawBuffer(GL_FRONT);
  glGetIntegerv(GL_DRAW_BUFFER, &v);
  check(v == GL_FRONT, "GL_DRAW_BUFFER is not GL_FRONT after glDrawBuffer(GL_FRONT)");
  glPopAttrib();
  glGetIntegerv(GL_DRAW_BUFFER, &v);
  check(v == GL_BACK, "glPopAttrib did not restore GL_BACK");
  /* A push that overflows the stack, or one compiled into a display list, saves nothing; a
   * pop that underflows restores nothing. */
  GLint max_depth = 0;
  glGetIntegerv(GL_MAX_ATTRIB_STACK_DEPTH, &max_depth);
  for (int i = 0; i < max_depth; ++i) glPushAttrib(GL_COLOR_BUFFER_BIT); /* all GL_BACK */
  glDrawBuffer(GL_FRONT);
  glPushAttrib(GL_COLOR_BUFFER_BIT);
  check(glGetError() == GL_STACK_OVERFLOW, "a push past the stack's depth did not overflow");
  glPopAttrib();
  glGetIntegerv(GL_DRAW_BUFFER, &v);
  check(v == GL_BACK, "the pop after an overflow did not restore GL_BACK");
  for (int i = 1; i < max_depth; ++i) glPopAttrib();
  const GLuint list = glGenLists(1);
  glNewList(list, GL_COMPILE);
  glPushAttrib(GL_COLOR_BUFFER_BIT); /* compiled, not done */
  glEndList();
  glDrawBuffer(GL_FRONT);
  glPopAttrib();
  check(glGetError() == GL_STACK_UNDERFLOW, "a pop of the empty stack did not underflow");
  glGetIntegerv(GL_DRAW_BUFFER, &v);
  check(v == GL_FRONT, "a pop of the empty stack changed the draw buffer");
  glDeleteLists(list, 1);
  glDrawBuffer(GL_BACK);
  no_error("the attribute stack's limits");
  glDrawBuffer(GL_BACK_RIGHT); /* the window has no right buffer */
  check(glGetError() == GL_INVALID_OPERATION, "GL_BACK_RIGHT did not raise GL_INVALID_OPERATION");
  no_error("the attribute stack");

  /* Deleting the bound framebuffer reverts to the window's. */
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glDeleteFramebuffers(1, &fbo);
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &v);
  check(v == 0, "deleting the bound framebuffer did not revert to 0");
  glClearColor(0.25f, 0.5f, 0.75f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glReadPixels(3, 3, 1, 1, GL_RGBA, GL_FLOAT, px);
  check(px[1] > 0.49f && px[1] < 0.51f, "after the delete, drawing did not reach the window");
  no_error("deleting the bound framebuffer");

  /* Binding the same name again, the default one, and a bad target (the shim remembers
   * names it has seen bound instead of asking each time). */
  GLuint again = 0;
  glGenFramebuffers(1, &again);
  for (int i = 0; i < 2; ++i) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, again);
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &v);
    check(v == (GLint)again, "a framebuffer bound again is not what is bound");
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &v);
    check(v == 0, "binding the draw framebuffer changed the read one");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &v);
    check(v == 0, "binding 0 did not bind the window's framebuffer");
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, again);
  glBindFramebuffer(GL_TEXTURE_2D, 0);
  check(glGetError() == GL_INVALID_ENUM, "a bad target did not raise GL_INVALID_ENUM");
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &v);
  check(v == (GLint)again, "a failed bind changed the read framebuffer");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &again);
  no_error("binding again");

  /* Front-buffer rendering, ended by glFlush. */
  glDrawBuffer(GL_FRONT);
  glClearColor(4.0f, 2.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glFlush();
  glDrawBuffer(GL_BACK);
  no_error("front-buffer rendering");

  glXSwapBuffers(d, win);
  no_error("the swap");
  glXMakeCurrent(d, None, NULL);
  glXDestroyContext(d, ctx);
  glx_window_close(&window);
  if (!failures) printf("fb0_probe: every check holds\n");
  return failures ? 1 : 0;
}
