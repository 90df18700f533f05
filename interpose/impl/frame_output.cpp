#include "frame_output.hpp"

#include <cstdio>
#include <filesystem>
#include <mutex>

#include "log.hpp"
#include "settings.hpp"
#include "tonemap/io.hpp"

namespace hdrshim {

namespace {

const char* api_name(Api api) {
  switch (api) {
    case Api::Glx:
      return "glx";
    case Api::Egl:
      return "egl";
    default:
      return "osmesa";
  }
}

// GL rows run bottom-up, image rows top-down.
template <typename T, typename Pixel>
void copy_flipped(const std::vector<Pixel>& rgba, int width, int height, tonemap::Raster<T>& out) {
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Pixel* src = &rgba[(static_cast<size_t>(height - 1 - y) * width + x) * 4];
      T* dst = out.pixel(static_cast<size_t>(y) * width + x);
      for (int k = 0; k < out.channels; ++k) dst[k] = src[k];
    }
  }
}

}  // namespace

nlohmann::json frame_statistics(const ContextRecord& c, double dt, const InputDecision& input) {
  const tonemap::gpu::FrameStatistics s = c.pipeline->last_statistics();
  const double scale = settings().input_scale;  // in the units HDRSHIM_INPUT_SCALE gives
  nlohmann::json j = {
      {"context", c.number},
      {"api", api_name(c.api)},
      {"frame", c.timing.frames},
      {"dt", dt},
      {"width", c.framebuffer.width()},
      {"height", c.framebuffer.height()},
      {"input", input.expand ? "expand"
                : input.srgb ? "srgb"
                             : "linear"},
      {"operator", c.tone_operator},
      {"zones", settings().params.auto_zones ? nlohmann::json("auto")
                                             : nlohmann::json(settings().params.zones)},
      {"zones_run", s.zones_run},
      {"passes", s.passes},
      {"log_average", s.log_average * scale},
      {"adapted_luminance", s.key_luminance * scale},
      {"min_luminance", s.min_luminance * scale},
      {"max_luminance", s.max_luminance * scale},
      {"sanitized",
       {{"nan", s.sanitized.nan},
        {"positive_infinity", s.sanitized.positive_infinity},
        {"negative_infinity", s.sanitized.negative_infinity},
        {"negative", s.sanitized.negative}}}};
  nlohmann::json ms = nlohmann::json::object();
  for (const auto& [stage, value] : c.pipeline->last_stage_ms()) ms[stage] = value;
  j["gpu_ms"] = ms;
  j["cpu_ms"] = {{"switch_to_private", c.timing.switch_to_private_ms},
                 {"switch_back", c.timing.switch_back_ms},
                 {"frame_boundary", c.timing.frame_boundary_ms}};
  if (c.hud && c.hud_frame == c.timing.frames) {  // where this frame's HUD is, rows top-down
    const HudRect& r = c.hud->rect();
    j["hud"] = {{"x", r.x}, {"y", r.y}, {"width", r.width}, {"height", r.height}};
  }
  return j;
}

void write_statistics_line(const nlohmann::json& statistics) {
  static std::mutex mutex;
  static FILE* file = nullptr;
  static bool failed = false;
  const std::string& path = settings().stats_path;
  if (path.empty()) return;
  const std::lock_guard lock(mutex);
  if (failed) return;
  if (!file) {
    file = std::fopen(path.c_str(), "w");
    if (!file) {
      failed = true;
      log(LogLevel::Warn, "HDRSHIM_STATS: cannot write " + path + "; no statistics are kept");
      return;
    }
  }
  const std::string line = statistics.dump() + "\n";
  std::fwrite(line.data(), 1, line.size(), file);
  std::fflush(file);
}

bool capture_wanted(const ContextRecord& c) {
  const Settings& s = settings();
  return !s.capture_dir.empty() && s.capture_frames.contains(c.timing.frames);
}

void capture_frame(ContextRecord& c, const nlohmann::json& statistics, bool front) {
  GladGLContext& gl = c.private_gl;
  const int w = c.framebuffer.width(), h = c.framebuffer.height();
  char name[64];
  std::snprintf(name, sizeof name, "ctx%d-frame%06lld", c.number, c.timing.frames);
  const std::filesystem::path base = std::filesystem::path(settings().capture_dir) / name;
  try {
    std::filesystem::create_directories(settings().capture_dir);
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl.PixelStorei(GL_PACK_ROW_LENGTH, 0);

    c.framebuffer.bind_color_for_reading(gl);
    std::vector<float> hdr(static_cast<size_t>(w) * h * 4);
    gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, hdr.data());
    tonemap::Image input(w, h, 3);
    copy_flipped(hdr, w, h, input);

    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    GLint read_buffer = 0;
    gl.GetIntegerv(GL_READ_BUFFER, &read_buffer);
    if (front) gl.ReadBuffer(GL_FRONT);
    // What the drawable shows: after a resize, the overlap of our frame with it.
    const int sw = c.size_checks.shown_width > 0 ? c.size_checks.shown_width : w,
              sh = c.size_checks.shown_height > 0 ? c.size_checks.shown_height : h;
    std::vector<unsigned char> ldr(static_cast<size_t>(sw) * sh * 4);
    gl.ReadPixels(0, 0, sw, sh, GL_RGBA, GL_UNSIGNED_BYTE, ldr.data());
    if (front) gl.ReadBuffer(static_cast<GLenum>(read_buffer));
    tonemap::Image8 output(sw, sh, 3);
    copy_flipped(ldr, sw, sh, output);

    tonemap::write_exr(base.string() + "-input.exr", input);
    tonemap::write_png(base.string() + "-output.png", output);
    tonemap::write_text_file(base.string() + "-stats.json", statistics.dump(2) + "\n");
  } catch (const std::exception& e) {
    log_once(LogLevel::Warn, "capture",
             std::string("HDRSHIM_CAPTURE_DIR: ") + e.what() + "; frames are not captured");
  }
}

}  // namespace hdrshim
