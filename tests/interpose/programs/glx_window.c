#define GL_GLEXT_PROTOTYPES
#include "glx_window.h"

#include <GL/glext.h>

#include <stdio.h>
#include <string.h>

int glx_window_open(struct glx_window* w, const char* program, const int* attributes, int width,
                    int height, const char* title) {
  memset(w, 0, sizeof *w);
  w->display = XOpenDisplay(NULL);
  if (!w->display) {
    fprintf(stderr, "%s: cannot open the X display\n", program);
    return 0;
  }
  Display* d = w->display;
  int n = 0;
  GLXFBConfig* configs = glXChooseFBConfig(d, DefaultScreen(d), attributes, &n);
  if (!configs || n == 0) {
    fprintf(stderr, "%s: no FBConfig has the attributes asked for\n", program);
    return 0;
  }
  w->config = configs[0];
  XFree(configs); /* the array, not the configs it names */
  w->visual = glXGetVisualFromFBConfig(d, w->config);
  if (!w->visual) {
    fprintf(stderr, "%s: the FBConfig has no visual\n", program);
    return 0;
  }
  XSetWindowAttributes swa;
  memset(&swa, 0, sizeof swa);
  swa.colormap = XCreateColormap(d, RootWindow(d, w->visual->screen), w->visual->visual, AllocNone);
  w->window =
      XCreateWindow(d, RootWindow(d, w->visual->screen), 0, 0, (unsigned)width, (unsigned)height, 0,
                    w->visual->depth, InputOutput, w->visual->visual, CWColormap, &swa);
  if (title) XStoreName(d, w->window, title);
  XMapWindow(d, w->window);
  XSync(d, False);
  return 1;
}

typedef GLXContext (*CreateContextAttribs)(Display*, GLXFBConfig, GLXContext, Bool, const int*);

GLXContext glx_window_context(const struct glx_window* w, int major, int minor, int profile) {
  CreateContextAttribs create =
      (CreateContextAttribs)glXGetProcAddressARB((const GLubyte*)"glXCreateContextAttribsARB");
  const int attributes[] = {GLX_CONTEXT_MAJOR_VERSION_ARB,
                            major,
                            GLX_CONTEXT_MINOR_VERSION_ARB,
                            minor,
                            GLX_CONTEXT_PROFILE_MASK_ARB,
                            profile,
                            None};
  return create ? create(w->display, w->config, NULL, True, attributes) : NULL;
}

void glx_window_close(struct glx_window* w) {
  if (!w->display) return;
  if (w->window) XDestroyWindow(w->display, w->window);
  if (w->visual) XFree(w->visual);
  XCloseDisplay(w->display);
  memset(w, 0, sizeof *w);
}

static GLuint compile(GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, NULL);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  return ok ? s : 0;
}

GLuint glx_window_shader_program(const char* vertex_source, const char* fragment_source) {
  GLuint program = glCreateProgram();
  glAttachShader(program, compile(GL_VERTEX_SHADER, vertex_source));
  glAttachShader(program, compile(GL_FRAGMENT_SHADER, fragment_source));
  glLinkProgram(program);
  return program;
}
