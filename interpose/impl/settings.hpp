// What the environment asks of the shim (docs/shim.md lists every variable). Read once per
// process; a value that does not parse or is out of range gets one warning naming the
// variable and the default used instead.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tonemap/adaptation.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/params.hpp"

namespace hdrshim {

enum class InputEncoding { Auto, Linear, Srgb };

// Frame numbers as "0,5,10-20,100-": closed and open ranges.
class FrameSet {
 public:
  static std::optional<FrameSet> parse(const std::string& text);
  static FrameSet all() { return FrameSet({{0, -1}}); }
  bool contains(long long frame) const;

 private:
  explicit FrameSet(std::vector<std::pair<long long, long long>> ranges)
      : ranges_(std::move(ranges)) {}
  std::vector<std::pair<long long, long long>> ranges_;  // last = -1: open
};

// Failures the tests can force, one class at a time (HDRSHIM_FAULT).
enum class Fault { Off, PrivateContext, Framebuffer, Pipeline, Present };

// Where an OSMesa frame ends: OSMesa has no swap.
struct OsmesaTriggers {
  bool finish = true;
  bool flush = false;
  bool make_current = false;
};

struct Settings {
  bool enabled = true;
  tonemap::ToneMapParams params;
  tonemap::AdaptationParams adaptation;
  std::optional<double> fixed_dt;  // HDRSHIM_DT
  tonemap::gpu::Precision precision = tonemap::gpu::Precision::Fp16;
  tonemap::gpu::BlurMethod blur = tonemap::gpu::BlurMethod::Exact;
  InputEncoding input = InputEncoding::Auto;
  bool dither = true;
  std::string capture_dir;
  FrameSet capture_frames = FrameSet::all();
  std::string stats_path;
  OsmesaTriggers osmesa;
  Fault fault = Fault::Off;
  // Left alone: processes by name (launchers, helpers), and drawables smaller than this
  // (splash screens, menus, tooltips).
  std::vector<std::string> exclude;
  int min_width = 0, min_height = 0;
  std::string window_title = "*";  // fnmatch(3) pattern: windows whose title matches
};

// The process's settings, parsed from the environment at the first call.
const Settings& settings();

}  // namespace hdrshim
