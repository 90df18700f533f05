/* Another interposer, as MangoHud or the Steam overlay are: a preloaded library with its own
 * glXSwapBuffers that counts the swaps and forwards them with dlsym(RTLD_NEXT). Preloaded after
 * libhdrshim.so, its RTLD_NEXT lookup must find the real function (the next one after *it*),
 * not ours again; preloaded before, it must reach ours. It says how many swaps it saw at exit. */
#define _GNU_SOURCE
#include <GL/glx.h>
#include <dlfcn.h>
#include <stdio.h>

static int swaps;

__attribute__((visibility("default"))) void glXSwapBuffers(Display* display, GLXDrawable drawable) {
  static void (*next)(Display*, GLXDrawable);
  if (!next) next = (void (*)(Display*, GLXDrawable))dlsym(RTLD_NEXT, "glXSwapBuffers");
  if (next == glXSwapBuffers) {
    fprintf(stderr, "other_interposer: RTLD_NEXT found this library again\n");
    return;
  }
  ++swaps;
  if (next) next(display, drawable);
}

__attribute__((destructor)) static void report(void) {
  fprintf(stderr, "other_interposer: %d swaps\n", swaps);
}
