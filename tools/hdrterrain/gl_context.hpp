// The two places hdrterrain draws into, each an OpenGL 3.3 core context made current on
// construction: OSMesa's memory (headless) and a GLX window.
#pragma once

#include <X11/Xlib.h>
// X.h names a query class of XQueryBestSize TileShape, which would rename the pager's struct.
#undef TileShape
#include <glad/gl.h>

#include <cstdint>
#include <vector>

struct osmesa_context;   // OSMesaContext
struct __GLXcontextRec;  // GLXContext

namespace hdrterrain {

// An OSMesa context drawing into memory the program owns: its default framebuffer, which the
// shim (if it runs under it) tone-maps at every glFinish.
class OsMesaWindow {
 public:
  OsMesaWindow(int width, int height);
  ~OsMesaWindow();
  OsMesaWindow(const OsMesaWindow&) = delete;
  OsMesaWindow& operator=(const OsMesaWindow&) = delete;
  // A framebuffer of another size, the context's objects kept.
  void resize(int width, int height);
  std::vector<uint8_t> pixels;  // RGBA8, bottom row first

 private:
  osmesa_context* context_ = nullptr;
};

// A GLX window of the picture's size, double-buffered: a frame ends at the swap.
class GlxWindow {
 public:
  GlxWindow(int width, int height);
  ~GlxWindow();
  GlxWindow(const GlxWindow&) = delete;
  GlxWindow& operator=(const GlxWindow&) = delete;
  void swap();
  Display* display = nullptr;
  Window window = 0;

 private:
  __GLXcontextRec* context_ = nullptr;
};

GLADapiproc glx_proc(const char* name);
GLADapiproc osmesa_proc(const char* name);

}  // namespace hdrterrain
