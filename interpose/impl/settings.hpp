// What the environment asks of the shim (docs/shim.md lists every variable; the parameter
// table, tonemap/parameters.hpp, parses them). Read once per process; a value that does not
// parse or is out of range gets one warning naming the variable and the default used instead
// (for HDRSHIM_CAPTURE_FRAMES, the cheap choice: frame 0 alone).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "log.hpp"
#include "tonemap/adaptation.hpp"
#include "tonemap/expand.hpp"
#include "tonemap/frame_set.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/params.hpp"

namespace hdrshim {

// Auto: linear where the program enabled GL_FRAMEBUFFER_SRGB (GLES: an sRGB surface), else
// 8-bit display values in sRGB, expanded. Expand: display values (encoded as Auto decides),
// expanded to radiance first. Srgb: display values decoded and tone-mapped as radiance.
enum class InputEncoding { Auto, Linear, Srgb, Expand };

// What a context's frame is, decided at each frame boundary.
struct InputDecision {
  bool srgb = false;    // sRGB-encoded: decoded first
  bool expand = false;  // 8-bit display values: expanded to radiance (tonemap/expand.hpp)
  bool operator==(const InputDecision&) const = default;
};
// `display_values`: the program did not ask for linear output (no GL_FRAMEBUFFER_SRGB).
InputDecision decide_input(InputEncoding input, bool display_values);

// What becomes of a gamma ramp the program sets (gamma_ramp.cpp).
enum class GammaRampMode { Input, Ignore, Pass };

// Frame numbers as "0,5,10-20,100-": closed and open ranges (HDRSHIM_CAPTURE_FRAMES).
using FrameSet = tonemap::FrameSet;

// Failures the tests can force, one class at a time (HDRSHIM_FAULT).
enum class Fault { Off, PrivateContext, Framebuffer, Pipeline, Present, Operator };

// Where an OSMesa frame ends: OSMesa has no swap.
struct OsmesaTriggers {
  bool finish = true;
  bool flush = false;
  bool make_current = false;
};

// The HUD (hud.hpp): off unless asked, in a corner, with the lines HDRSHIM_HUD_CONTENTS names.
enum class HudCorner { TopLeft, TopRight, BottomLeft, BottomRight };
struct HudSettings {
  bool on = false;
  HudCorner corner = HudCorner::TopLeft;
  bool operator_line = true, key = true, zones = true, luminance = true, plot = true, ms = true;
  double scale = 1.0;
};

struct Settings {
  bool enabled = true;
  tonemap::ToneMapParams params;
  tonemap::AdaptationParams adaptation;
  std::optional<double> fixed_dt;  // HDRSHIM_DT
  tonemap::gpu::Precision precision = tonemap::gpu::Precision::Fp16;
  tonemap::gpu::BlurMethod blur = tonemap::gpu::BlurMethod::Exact;
  int statistics_samples = 1;  // pixels a side of each 8x8 block, 0: all (HDRSHIM_STATISTICS)
  // HDRSHIM_OPERATOR: "" for Reinhard's operator (the word "reinhard"), else a name of
  // operators::operator_list(), with its sampled path and every operator's parameters given
  // (HDRSHIM_DRAGO03_BIAS, ...; the chosen operator reads its own).
  std::string operator_name;
  tonemap::sampling::SamplingParams sampling;  // HDRSHIM_SAMPLING, _SAMPLES, _SAMPLE_REFRESH
  int segments = 32;                           // HDRSHIM_SEGMENTS
  tonemap::operators::OperatorValues operator_values;
  InputEncoding input = InputEncoding::Auto;
  double input_scale = 1.0;      // the luminance of the program's 1 (HDRSHIM_INPUT_SCALE)
  tonemap::Expansion expansion;  // with input = Expand (HDRSHIM_EXPAND_WHITE, _PEAK)
  double expand_lift = 1.0;      // HDRSHIM_EXPAND_LIFT
  // Whether HDRSHIM_SATURATION and HDRSHIM_GAMUT were given (a valid value, in the
  // environment or a config file): expanded frames have defaults of their own (params_for).
  bool saturation_given = false, gamut_given = false;
  GammaRampMode gamma_ramp = GammaRampMode::Input;
  // X key names (XStringToKeysym), "none" for no key (keys.cpp).
  std::string toggle_key = "Home", cycle_key = "End";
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
  LogLevel log_level = LogLevel::Warn;
  std::string log_path;  // "": stderr
  HudSettings hud;
  // Texture packs (texture_packs.hpp): "" for off. Start-time only: the hooks are chosen once.
  std::string texture_dump_dir, texture_pack_dir;
  bool texture_storage_mutable = true;  // texture_storage.hpp
};

// The variables, by name (only HDRSHIM_* ones matter).
using Environment = std::map<std::string, std::string, std::less<>>;

// The settings `environment` asks for. Each bad value keeps its default (or its fallback)
// and adds one line to `warnings`, naming the variable, the value, what is wrong and what is
// used instead.
Settings parse_settings(const Environment& environment, std::vector<std::string>& warnings);

// The tone-mapping parameters a frame runs on: `settings.params`, and for an expanded frame
// the 8-bit defaults where a parameter was not given: saturation 1 and gamut scale, so that a
// frame with nothing bright in it keeps the program's own look (docs/shim.md "8-bit programs").
tonemap::ToneMapParams params_for(const Settings& settings, const InputDecision& input);

// Whether HDRSHIM_EXCLUDE names `program` (a /proc/self/comm name: at most 15 characters, to
// which longer names in the list are cut).
bool excluded(const Settings& settings, const std::string& program);

// The process's settings, parsed from the environment and the config files
// (config_files.hpp) at the first call, which logs the warnings (where HDRSHIM_LOG says).
// The reference stays valid for the life of the process, also across reloads.
const Settings& settings();

// Live reload (live_settings.cpp): when a config file changed since the last call, reads them
// again and makes the tone-mapping parameters of the new reading current (the rest needs a
// restart); never blocks. settings_generation() changes with every reload that took effect.
void reload_settings_if_changed();
std::uint64_t settings_generation();
// The cycle key: the zones go 0 -> auto -> 8 -> 0 (from any other value: 0), as a reload.
void cycle_zones();

}  // namespace hdrshim
