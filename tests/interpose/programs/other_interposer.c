/* Another interposer, as MangoHud or the Steam overlay are: a preloaded library with its own
 * glXSwapBuffers that counts the swaps and forwards them with dlsym(RTLD_NEXT). Preloaded after
 * libhdrshim.so, its RTLD_NEXT lookup must find the real function (the next one after *it*),
 * not ours again; preloaded before, it must reach ours. It says how many swaps it saw at exit. */
#define _GNU_SOURCE
#include <GL/glx.h>
#include <dlfcn.h>
#include <stdio.h>

static int swaps;

/* The swap itself, by a local name: the exported glXSwapBuffers named here would be the first
 * definition in the process (the shim's, when it is preloaded first), not this one. */
static void swap(Display* display, GLXDrawable drawable) {
  static void (*next)(Display*, GLXDrawable);
  if (!next) next = (void (*)(Display*, GLXDrawable))dlsym(RTLD_NEXT, "glXSwapBuffers");
  if (next == swap) {
    fprintf(stderr, "other_interposer: RTLD_NEXT found this library again\n");
    return;
  }
  ++swaps;
  if (next) next(display, drawable);
}

__attribute__((visibility("default"), alias("swap"))) void glXSwapBuffers(Display*, GLXDrawable);

__attribute__((destructor)) static void report(void) {
  fprintf(stderr, "other_interposer: %d swaps\n", swaps);
}
