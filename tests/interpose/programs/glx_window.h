/* The GLX window the test programs draw into: the X display, the first FBConfig matching what
 * a program asks for, and a mapped window of that config's visual. Compiled into each program
 * that needs it (C and C++, 64- and 32-bit builds alike). */
#ifndef HDRSHIM_TEST_GLX_WINDOW_H
#define HDRSHIM_TEST_GLX_WINDOW_H

#include <GL/glx.h>
#include <X11/Xlib.h>

#ifdef __cplusplus
extern "C" {
#endif

struct glx_window {
  Display* display;
  GLXFBConfig config;
  XVisualInfo* visual;
  Window window;
};

/* Opens the display and maps a width x height window of the first FBConfig that matches
 * `attributes` (glXChooseFBConfig's None-terminated list), named `title` unless NULL. On
 * failure it says what failed on stderr, prefixed with `program`, and returns 0. */
int glx_window_open(struct glx_window* w, const char* program, const int* attributes, int width,
                    int height, const char* title);

/* An OpenGL major.minor context on the window's FBConfig, made by glXCreateContextAttribsARB
 * with `profile` (GLX_CONTEXT_CORE_PROFILE_BIT_ARB or ..._COMPATIBILITY_...); NULL when the
 * function is missing or the context cannot be made. */
GLXContext glx_window_context(const struct glx_window* w, int major, int minor, int profile);

/* The two shaders' sources compiled, attached and linked into a program of the current
 * context (a shader that does not compile attaches as 0, and the link fails). */
GLuint glx_window_shader_program(const char* vertex_source, const char* fragment_source);

/* Destroys the window and closes the display. */
void glx_window_close(struct glx_window* w);

#ifdef __cplusplus
}
#endif

#endif
