// The HUD (HDRSHIM_HUD, docs/shim.md "HUD"): what the tone mapping does, drawn over the
// tone-mapped picture in the private context, after the pipeline's pass and before captures and
// the swap, so that it is in what the window shows and captures, and never in the program's
// framebuffer or state. Off, nothing of it exists: the first frame that asks for it makes it.
// Its GL objects live in the private context and go with it (release_private): the HUD itself
// never deletes them.
#pragma once

#include <glad/gl.h>

#include <deque>
#include <string>
#include <vector>

namespace hdrshim {

struct ContextRecord;
struct HudSettings;
struct Settings;

// Where the HUD went in the frame, in the captures' coordinates: pixels, rows top-down.
struct HudRect {
  int x = 0, y = 0, width = 0, height = 0;
};

// What one frame's HUD says.
struct HudReadings {
  double seconds = 0;  // the frame's time, for the plot
  std::string operator_text;
  double key = 0;
  int zones_run = 0, zones_max = 0;
  double log_average = 0, adapted = 0;  // in HDRSHIM_INPUT_SCALE's units, as the statistics
  double frame_ms = 0;                  // the last frame boundary's wall-clock milliseconds
};

class Hud {
 public:
  // Compiles its program and uploads the font's atlas in the current context; throws
  // tonemap::gpu::GpuError.
  explicit Hud(const GladGLContext& gl);
  Hud(const Hud&) = delete;
  Hud& operator=(const Hud&) = delete;

  // Keeps `r` for the plot, then draws into the current draw framebuffer, a `width` x `height`
  // window, with the GL state it changes restored after. Throws GpuError on a GL error.
  void draw(const GladGLContext& gl, const HudSettings& s, const HudReadings& r, int width,
            int height);
  const HudRect& rect() const { return rect_; }

  struct Sample {
    double seconds;
    double adapted, frame_ms;
  };

 private:
  void text(float x, float y, float scale, const std::string& line);
  void quad(float x0, float y0, float x1, float y1, const float colour[4]);
  void plot(float x0, float y0, float x1, float y1, float scale, double now);

  GLuint program_ = 0, vao_ = 0, vbo_ = 0, texture_ = 0;
  GLint viewport_location_ = -1;
  std::deque<Sample> samples_;
  std::vector<float> vertices_;  // this frame's: x, y, u, v, r, g, b, a
  HudRect rect_;
};

// At the frame boundary in the private context, after the tone map: draws `c`'s HUD if the
// settings ask for it, making it the first time; a failure logs once and leaves this context
// without HUD, its tone mapping running. Returns whether it drew.
bool draw_hud(ContextRecord& c, const Settings& s);

}  // namespace hdrshim
