/* Every name libhdrshim.so interposes, with its C signature: one list that the front library
 * (its exports and its dlsym check) and the implementation (its hook table) both expand, so
 * the two can never disagree. HDRSHIM_HOOK(return type, name, parameters, arguments);
 * HDRSHIM_HOOK_VOID for functions without a result. */
#ifndef HDRSHIM_HOOKS_H
#define HDRSHIM_HOOKS_H

/* In the implementation glad's header comes first and stands in for GL/gl.h and GL/glext.h
 * (their include guards then skip them); it does not define GLAPIENTRY, which osmesa.h uses. */
#include <EGL/egl.h>
#include <GL/gl.h>
#include <GL/glext.h>
#ifndef GLAPIENTRY
#define GLAPIENTRY
#endif
#include <GL/glx.h>
#include <GL/osmesa.h>
#include <X11/extensions/Xrandr.h>
#include <X11/extensions/xf86vmode.h>
#include <stdint.h>

#define HDRSHIM_GLX_HOOKS(HOOK, HOOK_VOID)                                                         \
  HOOK(GLXContext, glXCreateContext, (Display * d, XVisualInfo * v, GLXContext s, Bool r),         \
       (d, v, s, r))                                                                               \
  HOOK(GLXContext, glXCreateNewContext, (Display * d, GLXFBConfig c, int t, GLXContext s, Bool r), \
       (d, c, t, s, r))                                                                            \
  HOOK(GLXContext, glXCreateContextAttribsARB,                                                     \
       (Display * d, GLXFBConfig c, GLXContext s, Bool r, const int* a), (d, c, s, r, a))          \
  HOOK_VOID(glXDestroyContext, (Display * d, GLXContext c), (d, c))                                \
  HOOK(Bool, glXMakeCurrent, (Display * d, GLXDrawable w, GLXContext c), (d, w, c))                \
  HOOK(Bool, glXMakeContextCurrent, (Display * d, GLXDrawable w, GLXDrawable r, GLXContext c),     \
       (d, w, r, c))                                                                               \
  HOOK_VOID(glXSwapBuffers, (Display * d, GLXDrawable w), (d, w))                                  \
  HOOK(int64_t, glXSwapBuffersMscOML,                                                              \
       (Display * d, GLXDrawable w, int64_t t, int64_t v, int64_t r), (d, w, t, v, r))             \
  HOOK(GLXWindow, glXCreateWindow, (Display * d, GLXFBConfig c, Window w, const int* a),           \
       (d, c, w, a))                                                                               \
  HOOK_VOID(glXDestroyWindow, (Display * d, GLXWindow w), (d, w))                                  \
  HOOK(__GLXextFuncPtr, glXGetProcAddress, (const GLubyte* n), (n))                                \
  HOOK(__GLXextFuncPtr, glXGetProcAddressARB, (const GLubyte* n), (n))

#define HDRSHIM_EGL_HOOKS(HOOK, HOOK_VOID)                                                       \
  HOOK(EGLContext, eglCreateContext, (EGLDisplay d, EGLConfig c, EGLContext s, const EGLint* a), \
       (d, c, s, a))                                                                             \
  HOOK(EGLBoolean, eglDestroyContext, (EGLDisplay d, EGLContext c), (d, c))                      \
  HOOK(EGLSurface, eglCreateWindowSurface,                                                       \
       (EGLDisplay d, EGLConfig c, EGLNativeWindowType w, const EGLint* a), (d, c, w, a))        \
  HOOK(EGLSurface, eglCreatePlatformWindowSurface,                                               \
       (EGLDisplay d, EGLConfig c, void* w, const EGLAttrib* a), (d, c, w, a))                   \
  HOOK(EGLSurface, eglCreatePlatformWindowSurfaceEXT,                                            \
       (EGLDisplay d, EGLConfig c, void* w, const EGLint* a), (d, c, w, a))                      \
  HOOK(EGLBoolean, eglDestroySurface, (EGLDisplay d, EGLSurface s), (d, s))                      \
  HOOK(EGLBoolean, eglMakeCurrent, (EGLDisplay d, EGLSurface w, EGLSurface r, EGLContext c),     \
       (d, w, r, c))                                                                             \
  HOOK(EGLBoolean, eglSwapBuffers, (EGLDisplay d, EGLSurface s), (d, s))                         \
  HOOK(EGLBoolean, eglSwapBuffersWithDamageEXT,                                                  \
       (EGLDisplay d, EGLSurface s, const EGLint* r, EGLint n), (d, s, r, n))                    \
  HOOK(EGLBoolean, eglSwapBuffersWithDamageKHR,                                                  \
       (EGLDisplay d, EGLSurface s, const EGLint* r, EGLint n), (d, s, r, n))                    \
  HOOK(__eglMustCastToProperFunctionPointerType, eglGetProcAddress, (const char* n), (n))

#define HDRSHIM_OSMESA_HOOKS(HOOK, HOOK_VOID)                                                    \
  HOOK(OSMesaContext, OSMesaCreateContext, (GLenum f, OSMesaContext s), (f, s))                  \
  HOOK(OSMesaContext, OSMesaCreateContextExt,                                                    \
       (GLenum f, GLint d, GLint s, GLint a, OSMesaContext c), (f, d, s, a, c))                  \
  HOOK(OSMesaContext, OSMesaCreateContextAttribs, (const int* a, OSMesaContext s), (a, s))       \
  HOOK_VOID(OSMesaDestroyContext, (OSMesaContext c), (c))                                        \
  HOOK(GLboolean, OSMesaMakeCurrent, (OSMesaContext c, void* b, GLenum t, GLsizei w, GLsizei h), \
       (c, b, t, w, h))                                                                          \
  HOOK(OSMESAproc, OSMesaGetProcAddress, (const char* n), (n))

/* The screen's gamma ramp, as programs set it to brighten their picture (id Tech 3's r_gamma,
 * SDL, GLFW): kept off the screen and applied in the shim's own pass (gamma_ramp.cpp). */
#define HDRSHIM_GAMMA_HOOKS(HOOK, HOOK_VOID)                                                 \
  HOOK(Bool, XF86VidModeSetGammaRamp,                                                        \
       (Display * d, int s, int n, unsigned short* r, unsigned short* g, unsigned short* b), \
       (d, s, n, r, g, b))                                                                   \
  HOOK(Bool, XF86VidModeGetGammaRamp,                                                        \
       (Display * d, int s, int n, unsigned short* r, unsigned short* g, unsigned short* b), \
       (d, s, n, r, g, b))                                                                   \
  HOOK(Bool, XF86VidModeSetGamma, (Display * d, int s, XF86VidModeGamma* g), (d, s, g))      \
  HOOK(Bool, XF86VidModeGetGamma, (Display * d, int s, XF86VidModeGamma* g), (d, s, g))      \
  HOOK_VOID(XRRSetCrtcGamma, (Display * d, RRCrtc c, XRRCrtcGamma * g), (d, c, g))           \
  HOOK(XRRCrtcGamma*, XRRGetCrtcGamma, (Display * d, RRCrtc c), (d, c))

/* The GL calls that could reveal that the default framebuffer is ours, and the frame
 * boundaries of programs without a swap (OSMesa, front-buffer rendering). */
#define HDRSHIM_GL_HOOKS(HOOK, HOOK_VOID)                                                          \
  HOOK_VOID(glBindFramebuffer, (GLenum t, GLuint f), (t, f))                                       \
  HOOK_VOID(glBindFramebufferEXT, (GLenum t, GLuint f), (t, f))                                    \
  HOOK_VOID(glDeleteFramebuffers, (GLsizei n, const GLuint* f), (n, f))                            \
  HOOK_VOID(glDeleteFramebuffersEXT, (GLsizei n, const GLuint* f), (n, f))                         \
  HOOK_VOID(glDrawBuffer, (GLenum b), (b))                                                         \
  HOOK_VOID(glDrawBuffers, (GLsizei n, const GLenum* b), (n, b))                                   \
  HOOK_VOID(glReadBuffer, (GLenum b), (b))                                                         \
  HOOK_VOID(glGetIntegerv, (GLenum p, GLint * v), (p, v))                                          \
  HOOK_VOID(glGetInteger64v, (GLenum p, GLint64 * v), (p, v))                                      \
  HOOK_VOID(glGetBooleanv, (GLenum p, GLboolean * v), (p, v))                                      \
  HOOK_VOID(glGetFloatv, (GLenum p, GLfloat * v), (p, v))                                          \
  HOOK_VOID(glGetDoublev, (GLenum p, GLdouble * v), (p, v))                                        \
  HOOK_VOID(glGetFramebufferAttachmentParameteriv, (GLenum t, GLenum a, GLenum p, GLint * v),      \
            (t, a, p, v))                                                                          \
  HOOK_VOID(glInvalidateFramebuffer, (GLenum t, GLsizei n, const GLenum* a), (t, n, a))            \
  HOOK_VOID(glInvalidateSubFramebuffer,                                                            \
            (GLenum t, GLsizei n, const GLenum* a, GLint x, GLint y, GLsizei w, GLsizei h),        \
            (t, n, a, x, y, w, h))                                                                 \
  HOOK_VOID(glNamedFramebufferDrawBuffer, (GLuint f, GLenum b), (f, b))                            \
  HOOK_VOID(glNamedFramebufferDrawBuffers, (GLuint f, GLsizei n, const GLenum* b), (f, n, b))      \
  HOOK_VOID(glNamedFramebufferReadBuffer, (GLuint f, GLenum b), (f, b))                            \
  HOOK_VOID(glFramebufferDrawBufferEXT, (GLuint f, GLenum b), (f, b))                              \
  HOOK_VOID(glFramebufferDrawBuffersEXT, (GLuint f, GLsizei n, const GLenum* b), (f, n, b))        \
  HOOK_VOID(glFramebufferReadBufferEXT, (GLuint f, GLenum b), (f, b))                              \
  HOOK_VOID(glGetFramebufferParameterivEXT, (GLuint f, GLenum p, GLint * v), (f, p, v))            \
  HOOK_VOID(glGetFramebufferParameteriv, (GLenum t, GLenum p, GLint * v), (t, p, v))               \
  HOOK_VOID(glClampColor, (GLenum t, GLenum c), (t, c))                                            \
  HOOK_VOID(glClampColorARB, (GLenum t, GLenum c), (t, c))                                         \
  HOOK_VOID(glClearNamedFramebufferfv, (GLuint f, GLenum b, GLint i, const GLfloat* v),            \
            (f, b, i, v))                                                                          \
  HOOK_VOID(glClearNamedFramebufferiv, (GLuint f, GLenum b, GLint i, const GLint* v),              \
            (f, b, i, v))                                                                          \
  HOOK_VOID(glClearNamedFramebufferuiv, (GLuint f, GLenum b, GLint i, const GLuint* v),            \
            (f, b, i, v))                                                                          \
  HOOK_VOID(glClearNamedFramebufferfi, (GLuint f, GLenum b, GLint i, GLfloat d, GLint s),          \
            (f, b, i, d, s))                                                                       \
  HOOK(GLenum, glCheckNamedFramebufferStatus, (GLuint f, GLenum t), (f, t))                        \
  HOOK_VOID(glInvalidateNamedFramebufferData, (GLuint f, GLsizei n, const GLenum* a), (f, n, a))   \
  HOOK_VOID(glGetNamedFramebufferAttachmentParameteriv, (GLuint f, GLenum a, GLenum p, GLint * v), \
            (f, a, p, v))                                                                          \
  HOOK_VOID(glPushAttrib, (GLbitfield m), (m))                                                     \
  HOOK_VOID(glPopAttrib, (void), ())                                                               \
  HOOK_VOID(glViewport, (GLint x, GLint y, GLsizei w, GLsizei h), (x, y, w, h))                    \
  HOOK_VOID(glClear, (GLbitfield m), (m))                                                          \
  HOOK_VOID(glClearBufferfv, (GLenum b, GLint i, const GLfloat* v), (b, i, v))                     \
  HOOK_VOID(glClearBufferiv, (GLenum b, GLint i, const GLint* v), (b, i, v))                       \
  HOOK_VOID(glClearBufferuiv, (GLenum b, GLint i, const GLuint* v), (b, i, v))                     \
  HOOK_VOID(glClearBufferfi, (GLenum b, GLint i, GLfloat d, GLint s), (b, i, d, s))                \
  HOOK(GLenum, glGetError, (void), ())                                                             \
  HOOK_VOID(glFinish, (void), ())                                                                  \
  HOOK_VOID(glFlush, (void), ())

/* Reads of the window: pixels read, copied, or copied into textures (core, ARB and EXT direct
 * state access, and EXT_copy_texture's names). x, y, w, h: the region read. */
#define HDRSHIM_WINDOW_READ_HOOKS(HOOK, HOOK_VOID)                                                 \
  HOOK_VOID(glBlitNamedFramebuffer,                                                                \
            (GLuint r, GLuint d, GLint a, GLint b, GLint c, GLint e, GLint f, GLint g, GLint h,    \
             GLint i, GLbitfield m, GLenum l),                                                     \
            (r, d, a, b, c, e, f, g, h, i, m, l))                                                  \
  HOOK_VOID(glBlitFramebuffer,                                                                     \
            (GLint a, GLint b, GLint c, GLint e, GLint f, GLint g, GLint h, GLint i, GLbitfield m, \
             GLenum l),                                                                            \
            (a, b, c, e, f, g, h, i, m, l))                                                        \
  HOOK_VOID(glBlitFramebufferEXT,                                                                  \
            (GLint a, GLint b, GLint c, GLint e, GLint f, GLint g, GLint h, GLint i, GLbitfield m, \
             GLenum l),                                                                            \
            (a, b, c, e, f, g, h, i, m, l))                                                        \
  HOOK_VOID(glReadPixels, (GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, void* p),   \
            (x, y, w, h, f, t, p))                                                                 \
  HOOK_VOID(glReadnPixels,                                                                         \
            (GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, GLsizei n, void* p),      \
            (x, y, w, h, f, t, n, p))                                                              \
  HOOK_VOID(glReadnPixelsARB,                                                                      \
            (GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, GLsizei n, void* p),      \
            (x, y, w, h, f, t, n, p))                                                              \
  HOOK_VOID(glReadnPixelsKHR,                                                                      \
            (GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, GLsizei n, void* p),      \
            (x, y, w, h, f, t, n, p))                                                              \
  HOOK_VOID(glReadnPixelsEXT,                                                                      \
            (GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum t, GLsizei n, void* p),      \
            (x, y, w, h, f, t, n, p))                                                              \
  HOOK_VOID(glCopyPixels, (GLint x, GLint y, GLsizei w, GLsizei h, GLenum type),                   \
            (x, y, w, h, type))                                                                    \
  HOOK_VOID(glCopyTexImage1D, (GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLint b), \
            (t, l, f, x, y, w, b))                                                                 \
  HOOK_VOID(glCopyTexImage2D,                                                                      \
            (GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLsizei h, GLint b),        \
            (t, l, f, x, y, w, h, b))                                                              \
  HOOK_VOID(glCopyTexImage1DEXT,                                                                   \
            (GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLint b),                   \
            (t, l, f, x, y, w, b))                                                                 \
  HOOK_VOID(glCopyTexImage2DEXT,                                                                   \
            (GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLsizei h, GLint b),        \
            (t, l, f, x, y, w, h, b))                                                              \
  HOOK_VOID(glCopyTexSubImage1D, (GLenum t, GLint l, GLint xo, GLint x, GLint y, GLsizei w),       \
            (t, l, xo, x, y, w))                                                                   \
  HOOK_VOID(glCopyTexSubImage2D,                                                                   \
            (GLenum t, GLint l, GLint xo, GLint yo, GLint x, GLint y, GLsizei w, GLsizei h),       \
            (t, l, xo, yo, x, y, w, h))                                                            \
  HOOK_VOID(                                                                                       \
      glCopyTexSubImage3D,                                                                         \
      (GLenum t, GLint l, GLint xo, GLint yo, GLint zo, GLint x, GLint y, GLsizei w, GLsizei h),   \
      (t, l, xo, yo, zo, x, y, w, h))                                                              \
  HOOK_VOID(glCopyTexSubImage1DEXT, (GLenum t, GLint l, GLint xo, GLint x, GLint y, GLsizei w),    \
            (t, l, xo, x, y, w))                                                                   \
  HOOK_VOID(glCopyTexSubImage2DEXT,                                                                \
            (GLenum t, GLint l, GLint xo, GLint yo, GLint x, GLint y, GLsizei w, GLsizei h),       \
            (t, l, xo, yo, x, y, w, h))                                                            \
  HOOK_VOID(                                                                                       \
      glCopyTexSubImage3DEXT,                                                                      \
      (GLenum t, GLint l, GLint xo, GLint yo, GLint zo, GLint x, GLint y, GLsizei w, GLsizei h),   \
      (t, l, xo, yo, zo, x, y, w, h))                                                              \
  HOOK_VOID(glCopyTextureSubImage1D, (GLuint tex, GLint l, GLint xo, GLint x, GLint y, GLsizei w), \
            (tex, l, xo, x, y, w))                                                                 \
  HOOK_VOID(glCopyTextureSubImage2D,                                                               \
            (GLuint tex, GLint l, GLint xo, GLint yo, GLint x, GLint y, GLsizei w, GLsizei h),     \
            (tex, l, xo, yo, x, y, w, h))                                                          \
  HOOK_VOID(                                                                                       \
      glCopyTextureSubImage3D,                                                                     \
      (GLuint tex, GLint l, GLint xo, GLint yo, GLint zo, GLint x, GLint y, GLsizei w, GLsizei h), \
      (tex, l, xo, yo, zo, x, y, w, h))                                                            \
  HOOK_VOID(glCopyTextureImage1DEXT,                                                               \
            (GLuint tex, GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLint b),       \
            (tex, t, l, f, x, y, w, b))                                                            \
  HOOK_VOID(                                                                                       \
      glCopyTextureImage2DEXT,                                                                     \
      (GLuint tex, GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLsizei h, GLint b),  \
      (tex, t, l, f, x, y, w, h, b))                                                               \
  HOOK_VOID(glCopyTextureSubImage1DEXT,                                                            \
            (GLuint tex, GLenum t, GLint l, GLint xo, GLint x, GLint y, GLsizei w),                \
            (tex, t, l, xo, x, y, w))                                                              \
  HOOK_VOID(                                                                                       \
      glCopyTextureSubImage2DEXT,                                                                  \
      (GLuint tex, GLenum t, GLint l, GLint xo, GLint yo, GLint x, GLint y, GLsizei w, GLsizei h), \
      (tex, t, l, xo, yo, x, y, w, h))                                                             \
  HOOK_VOID(glCopyTextureSubImage3DEXT,                                                            \
            (GLuint tex, GLenum t, GLint l, GLint xo, GLint yo, GLint zo, GLint x, GLint y,        \
             GLsizei w, GLsizei h),                                                                \
            (tex, t, l, xo, yo, zo, x, y, w, h))                                                   \
  HOOK_VOID(glCopyMultiTexImage1DEXT,                                                              \
            (GLenum u, GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLint b),         \
            (u, t, l, f, x, y, w, b))                                                              \
  HOOK_VOID(                                                                                       \
      glCopyMultiTexImage2DEXT,                                                                    \
      (GLenum u, GLenum t, GLint l, GLenum f, GLint x, GLint y, GLsizei w, GLsizei h, GLint b),    \
      (u, t, l, f, x, y, w, h, b))                                                                 \
  HOOK_VOID(glCopyMultiTexSubImage1DEXT,                                                           \
            (GLenum u, GLenum t, GLint l, GLint xo, GLint x, GLint y, GLsizei w),                  \
            (u, t, l, xo, x, y, w))                                                                \
  HOOK_VOID(                                                                                       \
      glCopyMultiTexSubImage2DEXT,                                                                 \
      (GLenum u, GLenum t, GLint l, GLint xo, GLint yo, GLint x, GLint y, GLsizei w, GLsizei h),   \
      (u, t, l, xo, yo, x, y, w, h))                                                               \
  HOOK_VOID(glCopyMultiTexSubImage3DEXT,                                                           \
            (GLenum u, GLenum t, GLint l, GLint xo, GLint yo, GLint zo, GLint x, GLint y,          \
             GLsizei w, GLsizei h),                                                                \
            (u, t, l, xo, yo, zo, x, y, w, h))

/* Texture uploads, for texture packs (HDRSHIM_TEXTURE_DUMP, HDRSHIM_TEXTURE_PACK): the
 * implementation hooks them only when one of the two is set, and otherwise they resolve to the
 * real functions at their first call. */
#define HDRSHIM_TEXTURE_HOOKS(HOOK, HOOK_VOID)                                                \
  HOOK_VOID(glTexImage2D,                                                                     \
            (GLenum t, GLint l, GLint i, GLsizei w, GLsizei h, GLint b, GLenum f, GLenum y,   \
             const void* p),                                                                  \
            (t, l, i, w, h, b, f, y, p))                                                      \
  HOOK_VOID(glTexSubImage2D,                                                                  \
            (GLenum t, GLint l, GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum ty,  \
             const void* p),                                                                  \
            (t, l, x, y, w, h, f, ty, p))                                                     \
  HOOK_VOID(                                                                                  \
      glCompressedTexImage2D,                                                                 \
      (GLenum t, GLint l, GLenum i, GLsizei w, GLsizei h, GLint b, GLsizei s, const void* p), \
      (t, l, i, w, h, b, s, p))                                                               \
  HOOK_VOID(                                                                                  \
      glCompressedTexImage2DARB,                                                              \
      (GLenum t, GLint l, GLenum i, GLsizei w, GLsizei h, GLint b, GLsizei s, const void* p), \
      (t, l, i, w, h, b, s, p))                                                               \
  HOOK_VOID(glCompressedTexSubImage2D,                                                        \
            (GLenum t, GLint l, GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLsizei s,  \
             const void* p),                                                                  \
            (t, l, x, y, w, h, f, s, p))                                                      \
  HOOK_VOID(glCompressedTexSubImage2DARB,                                                     \
            (GLenum t, GLint l, GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLsizei s,  \
             const void* p),                                                                  \
            (t, l, x, y, w, h, f, s, p))                                                      \
  HOOK_VOID(glTexStorage2D, (GLenum t, GLsizei l, GLenum i, GLsizei w, GLsizei h),            \
            (t, l, i, w, h))                                                                  \
  HOOK_VOID(glTextureStorage2D, (GLuint t, GLsizei l, GLenum i, GLsizei w, GLsizei h),        \
            (t, l, i, w, h))                                                                  \
  HOOK_VOID(glTextureSubImage2D,                                                              \
            (GLuint t, GLint l, GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLenum ty,  \
             const void* p),                                                                  \
            (t, l, x, y, w, h, f, ty, p))                                                     \
  HOOK_VOID(glCompressedTextureSubImage2D,                                                    \
            (GLuint t, GLint l, GLint x, GLint y, GLsizei w, GLsizei h, GLenum f, GLsizei s,  \
             const void* p),                                                                  \
            (t, l, x, y, w, h, f, s, p))                                                      \
  HOOK_VOID(glDeleteTextures, (GLsizei n, const GLuint* t), (n, t))

#define HDRSHIM_HOOKS(HOOK, HOOK_VOID)       \
  HDRSHIM_GLX_HOOKS(HOOK, HOOK_VOID)         \
  HDRSHIM_EGL_HOOKS(HOOK, HOOK_VOID)         \
  HDRSHIM_OSMESA_HOOKS(HOOK, HOOK_VOID)      \
  HDRSHIM_GL_HOOKS(HOOK, HOOK_VOID)          \
  HDRSHIM_WINDOW_READ_HOOKS(HOOK, HOOK_VOID) \
  HDRSHIM_GAMMA_HOOKS(HOOK, HOOK_VOID)       \
  HDRSHIM_TEXTURE_HOOKS(HOOK, HOOK_VOID)

/* What the front library hands the implementation: how to find the real functions. */
struct hdrshim_front {
  int version; /* HDRSHIM_FRONT_VERSION */
  /* The real function `name` as the process would have bound it without us: a pointer taken
   * from a library the program dlopen()ed, else the next definition after the front library;
   * NULL when the process has none. */
  void* (*real)(const char* name);
  /* Whether `address` lies inside the front library (a lookup that came back to us). */
  int (*is_front)(const void* address);
};
#define HDRSHIM_FRONT_VERSION 1

/* The one symbol the implementation library exports: returns its hook for `name` (NULL for
 * names it does not hook), or NULL from `name == NULL` when it cannot run at all. */
typedef void* (*hdrshim_impl_hook_fn)(const struct hdrshim_front* front, const char* name);
#define HDRSHIM_IMPL_ENTRY "hdrshim_impl_hook"

#endif
