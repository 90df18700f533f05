/* An SDL2 program: SDL loads libGL itself and looks its entry points up with dlsym. A core
 * 3.3 context, bands of HDR radiance, SDL_GL_SwapWindow each frame.   sdl_scene [frames] */
#include <SDL2/SDL.h>
#include <SDL2/SDL_opengl.h>
#include <stdio.h>
#include <stdlib.h>

static int fail(const char* what) {
  fprintf(stderr, "sdl_scene: %s: %s\n", what, SDL_GetError());
  return 1;
}

int main(int argc, char** argv) {
  const int frames = argc > 1 ? atoi(argv[1]) : 5;
  if (SDL_Init(SDL_INIT_VIDEO) != 0) return fail("SDL_Init");
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  const int w = 88, h = 56;
  SDL_Window* window = SDL_CreateWindow("sdl_scene", 0, 0, w, h, SDL_WINDOW_OPENGL);
  if (!window) return fail("SDL_CreateWindow");
  SDL_GLContext ctx = SDL_GL_CreateContext(window);
  if (!ctx) return fail("SDL_GL_CreateContext");
  void (*clear)(GLbitfield) = SDL_GL_GetProcAddress("glClear");
  void (*clear_color)(GLfloat, GLfloat, GLfloat, GLfloat) = SDL_GL_GetProcAddress("glClearColor");
  void (*scissor)(GLint, GLint, GLsizei, GLsizei) = SDL_GL_GetProcAddress("glScissor");
  void (*enable)(GLenum) = SDL_GL_GetProcAddress("glEnable");
  void (*disable)(GLenum) = SDL_GL_GetProcAddress("glDisable");
  void (*get_integer)(GLenum, GLint*) = SDL_GL_GetProcAddress("glGetIntegerv");
  if (!clear || !clear_color || !scissor || !enable || !disable || !get_integer)
    return fail("SDL_GL_GetProcAddress");
  enable(GL_FRAMEBUFFER_SRGB);
  for (int f = 0; f < frames; ++f) {
    SDL_Event e;
    while (SDL_PollEvent(&e)) {
    }
    GLint binding = -1;
    get_integer(GL_DRAW_FRAMEBUFFER_BINDING, &binding);
    if (binding != 0) return fail("GL_DRAW_FRAMEBUFFER_BINDING is not 0");
    disable(GL_SCISSOR_TEST);
    clear_color(0.001f, 0.001f, 0.001f, 1.0f);
    clear(GL_COLOR_BUFFER_BIT);
    enable(GL_SCISSOR_TEST);
    float v = 1e-3f;
    for (int b = 0; b < 6; ++b, v *= 10.0f) {
      scissor(b * (w / 6), 0, w / 6, h / 2);
      clear_color(v, v * 0.8f, v * 0.6f, 1.0f);
      clear(GL_COLOR_BUFFER_BIT);
    }
    disable(GL_SCISSOR_TEST);
    SDL_GL_SwapWindow(window);
  }
  SDL_GL_DeleteContext(ctx);
  SDL_DestroyWindow(window);
  SDL_Quit();
  return 0;
}
