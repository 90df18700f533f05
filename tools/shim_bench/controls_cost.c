/* What the shim's keys and live reload cost a frame at most, by the primitives they run
 * (interpose/impl/keys.cpp, live_settings.cpp), each timed over many calls:
 * - the keys: one XQueryKeymap round trip on a connection of its own, at most every 10 ms;
 * - live reload: one read() of a non-blocking inotify descriptor that watches a folder,
 *   every frame (it finds nothing: the common case).
 * Prints {"keymap_us": ..., "inotify_us": ..., "calls": N} as one JSON line.
 *   controls_cost [CALLS] (DISPLAY must name an X server) */
#define _GNU_SOURCE
#include <X11/Xlib.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/inotify.h>
#include <time.h>
#include <unistd.h>

static double now_us(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec * 1e6 + (double)t.tv_nsec / 1e3;
}

int main(int argc, char** argv) {
  const long calls = argc > 1 ? strtol(argv[1], NULL, 10) : 20000;
  if (calls < 1) {
    fprintf(stderr, "controls_cost: CALLS must be a positive number\n");
    return 2;
  }
  Display* display = XOpenDisplay(NULL);
  if (!display) {
    fprintf(stderr, "controls_cost: cannot open the X display\n");
    return 1;
  }
  char folder[] = "/tmp/controls_cost.XXXXXX";
  if (!mkdtemp(folder)) {
    perror("controls_cost: mkdtemp");
    return 1;
  }
  const int inotify = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (inotify < 0 ||
      inotify_add_watch(inotify, folder,
                        IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE | IN_DELETE | IN_MOVED_FROM) < 0) {
    perror("controls_cost: inotify");
    return 1;
  }
  char map[32];
  double start = now_us();
  for (long i = 0; i < calls; ++i) XQueryKeymap(display, map);
  const double keymap = (now_us() - start) / (double)calls;
  _Alignas(struct inotify_event) char buffer[4096];
  start = now_us();
  for (long i = 0; i < calls; ++i) {
    if (read(inotify, buffer, sizeof buffer) >= 0 || errno != EAGAIN) {
      fprintf(stderr, "controls_cost: the inotify descriptor was not empty\n");
      return 1;
    }
  }
  const double inotify_us = (now_us() - start) / (double)calls;
  close(inotify);
  rmdir(folder);
  XCloseDisplay(display);
  printf("{\"keymap_us\": %.3f, \"inotify_us\": %.3f, \"calls\": %ld}\n", keymap, inotify_us,
         calls);
  return 0;
}
