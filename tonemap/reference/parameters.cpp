#include "tonemap/parameters.hpp"

#include "tonemap/curve.hpp"
#include "tonemap/sampling.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tonemap {

namespace {

using Id = ParameterId;
using Type = ParameterType;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Bounds kPositive{0, kInf, true, true};
constexpr Bounds kNonNegative{0, kInf, false, true};

// In ParameterId's order (a test checks it). The defaults are those of ToneMapParams,
// AdaptationParams and the shim's Settings (a test checks that too).
constexpr std::array kTable = {
    Parameter{.id = Id::Key,
              .name = "key",
              .variable = "HDRSHIM_KEY",
              .launcher = "--key",
              .hdrtm = "--key",
              .setter = "tmSetKey",
              .type = Type::Number,
              .bounds = kPositive,
              .default_text = "0.18",
              .doc = "key value a (Eq. 2): what the scene's log-average maps to"},
    Parameter{.id = Id::Zones,
              .name = "zones",
              .variable = "HDRSHIM_ZONES",
              .launcher = "--zones",
              .hdrtm = "--zones",
              .setter = "tmSetZones",
              .type = Type::Zones,
              .bounds = {0, kMaxZones},
              .default_text = "0",
              .doc = "local operator scales: 0 = the global operator; 1..8; auto = up to 8, only "
                     "those a frame needs, none on frames of low local range (operator.md §6a)"},
    Parameter{.id = Id::ZoneTolerance,
              .name = "zone_tolerance",
              .variable = "HDRSHIM_ZONE_TOLERANCE",
              .launcher = "--zone-tolerance",
              .hdrtm = "--zone-tolerance",
              .type = Type::Number,
              .bounds = {0, 1, true, false},
              .default_text = "1/255",
              .doc = "with zones auto: the display-value change (of 1) below which scales are "
                     "left out"},
    Parameter{.id = Id::Phi,
              .name = "phi",
              .variable = "HDRSHIM_PHI",
              .launcher = "--phi",
              .hdrtm = "--phi",
              .setter = "tmSetPhi",
              .type = Type::Number,
              .bounds = {0, 64},
              .default_text = "8",
              .doc = "sharpening φ of the local operator (Eq. 4)"},
    Parameter{.id = Id::Epsilon,
              .name = "epsilon",
              .variable = "HDRSHIM_EPSILON",
              .launcher = "--epsilon",
              .hdrtm = "--epsilon",
              .setter = "tmSetEpsilon",
              .type = Type::Number,
              .bounds = kPositive,
              .default_text = "0.05",
              .doc = "activity threshold ε of the local operator (Eq. 5)"},
    Parameter{.id = Id::Saturation,
              .name = "saturation",
              .variable = "HDRSHIM_SATURATION",
              .launcher = "--saturation",
              .hdrtm = "--saturation",
              .setter = "tmSetSaturation",
              .type = Type::Number,
              .bounds = {0, 4},
              .default_text = "0.6",
              .doc = "colour saturation α (Eq. 6); 1 keeps the chromaticity"},
    Parameter{.id = Id::Gamut,
              .name = "gamut",
              .variable = "HDRSHIM_GAMUT",
              .launcher = "--gamut",
              .hdrtm = "--gamut",
              .setter = "tmSetGamut",
              .type = Type::Word,
              .words = "clip scale desaturate",
              .default_text = "clip",
              .doc = "a colour with a channel past 1 after colour recovery: clip each channel "
                     "(the hue shifts), scale the three by the largest (hue kept, darker), or "
                     "desaturate at constant luminance (hue kept, paler; docs/shim.md, \"8-bit "
                     "programs\")"},
    Parameter{.id = Id::MaxLift,
              .name = "max_lift",
              .variable = "HDRSHIM_MAX_LIFT",
              .launcher = "--max-lift",
              .hdrtm = "--max-lift",
              .setter = "tmSetMaxLift",
              .type = Type::Number,
              .bounds = {0, kInf, true, false},
              .default_text = "inf",
              .doc = "the most the key scales a frame's luminance up: a / L̄w (Eq. 2) is capped "
                     "at this, so a dark frame is not lifted past it; inf: no cap; under input "
                     "expand, expand_lift sets it (docs/shim.md, \"8-bit programs\")"},
    Parameter{.id = Id::White,
              .name = "white",
              .variable = "HDRSHIM_WHITE",
              .launcher = "--white",
              .hdrtm = "--white",
              .setter = "tmSetWhite",
              .type = Type::White,
              .default_text = "inf",
              .doc = "burn-out white point of the global operator, in scaled luminance (Eq. 4); "
                     "max: the frame's largest"},
    Parameter{.id = Id::Delta,
              .name = "delta",
              .hdrtm = "--delta",
              .type = Type::Number,
              .bounds = kPositive,
              .default_text = "1e-5",
              .doc = "guard δ against log(0) in the log-average (Eq. 1)"},
    Parameter{.id = Id::TauUp,
              .name = "tau_up",
              .variable = "HDRSHIM_TAU_UP",
              .launcher = "--tau-up",
              .hdrtm = "--tau-up",
              .setter = "tmSetTau",
              .type = Type::Seconds,
              .bounds = kNonNegative,
              .default_text = "0.1",
              .doc = "adaptation time constant towards brighter scenes (0: at once)"},
    Parameter{.id = Id::TauDown,
              .name = "tau_down",
              .variable = "HDRSHIM_TAU_DOWN",
              .launcher = "--tau-down",
              .hdrtm = "--tau-down",
              .setter = "tmSetTau",
              .type = Type::Seconds,
              .bounds = kNonNegative,
              .default_text = "0.4",
              .doc = "adaptation time constant towards darker scenes (0: at once)"},
    Parameter{.id = Id::DtMax,
              .name = "dt_max",
              .variable = "HDRSHIM_DT_MAX",
              .launcher = "--dt-max",
              .hdrtm = "--dt-max",
              .type = Type::Seconds,
              .bounds = {0, kInf, true, false},
              .default_text = "0.1",
              .doc = "largest step the adaptation takes: slow frames adapt slower (Goodnight et "
                     "al. §6.2); inf: no cap"},
    Parameter{.id = Id::Dt,
              .name = "dt",
              .variable = "HDRSHIM_DT",
              .launcher = "--dt",
              .hdrtm = "--dt",
              .type = Type::Seconds,
              .bounds = kNonNegative,
              .default_text = "the clock",
              .hdrtm_default = "1/30",
              .doc = "time between frames: the shim's fixed step (for reproducible runs), a "
                     "sequence's in hdrtm; 0 holds the first frame's adaptation"},
    Parameter{.id = Id::Precision,
              .name = "precision",
              .variable = "HDRSHIM_PRECISION",
              .launcher = "--precision",
              .hdrtm = "--precision",
              .setter = "tmSetPrecision",
              .type = Type::Word,
              .words = "fp16 fp32",
              .default_text = "fp16",
              .doc = "storage of the GPU pipeline's buffers (and of the shim's float framebuffer, "
                     "RGBA16F or RGBA32F)"},
    Parameter{.id = Id::Blur,
              .name = "blur",
              .variable = "HDRSHIM_BLUR",
              .launcher = "--blur",
              .hdrtm = "--blur",
              .type = Type::Word,
              .words = "exact pyramid multiscale",
              .default_text = "exact",
              .doc = "the GPU local operator's Gaussians: exact, the large ones at reduced "
                     "resolution, or all scales four to a pass (gpu.md)"},
    Parameter{.id = Id::Statistics,
              .name = "statistics",
              .variable = "HDRSHIM_STATISTICS",
              .launcher = "--statistics",
              .type = Type::Word,
              .words = "all 1 4",
              .default_text = "1",
              .doc = "pixels of each 8x8 block the frame's log-average is taken from: all 64, or "
                     "1 or 4 jittered from frame to frame (white max and zones auto read all; "
                     "gpu.md)"},
    Parameter{.id = Id::Operator,
              .name = "operator",
              .variable = "HDRSHIM_OPERATOR",
              .launcher = "--operator",
              .setter = "tmSetOperator",
              .type = Type::Word,
              // operator_words(): a test checks that these are "reinhard" and operator_list().
              .words = "reinhard reinhard02 drago03 reinhard05 ward97 tumblin99 pattanaik00",
              .default_text = "reinhard",
              .doc = "the tone-mapping operator: reinhard, Reinhard's global or local operator "
                     "as above; or a global operator through the sampled path of Artusi et al. "
                     "2003, its curve fitted to samples of the frame before (operators.md); "
                     "hdrtm map's --operator"},
    Parameter{.id = Id::Sampling,
              .name = "sampling",
              .variable = "HDRSHIM_SAMPLING",
              .launcher = "--sampling",
              .setter = "tmSetSampling",
              .type = Type::Word,
              .words = "halton downsample random",
              .default_text = "halton",
              .doc = "with an operator other than reinhard: how its samples are taken (Halton "
                     "points, box-filtered cells, jittered filtered points; operators.md, "
                     "\"Sampling\"); hdrtm map's --sampling, which also takes exact"},
    Parameter{.id = Id::Samples,
              .name = "samples",
              .variable = "HDRSHIM_SAMPLES",
              .launcher = "--samples",
              .setter = "tmSetSamples",
              .type = Type::Integer,
              .bounds = {sampling::kMinSamples, sampling::kMaxSamples},
              .default_text = "16384",
              .doc = "with an operator other than reinhard: samples N of each frame the "
                     "operator reads; hdrtm map's --samples"},
    Parameter{.id = Id::Segments,
              .name = "segments",
              .variable = "HDRSHIM_SEGMENTS",
              .launcher = "--segments",
              .setter = "tmSetSegments",
              .type = Type::Integer,
              .bounds = {1, kMaxSegments},
              .default_text = "32",
              .doc = "with an operator other than reinhard: segments of its curve, fitted "
                     "piecewise linearly in log luminance; hdrtm map's --segments"},
    Parameter{.id = Id::SampleRefresh,
              .name = "sample_refresh",
              .variable = "HDRSHIM_SAMPLE_REFRESH",
              .launcher = "--sample-refresh",
              .setter = "tmSetSampleRefresh",
              .type = Type::Number,
              .bounds = {0, 1, true, false},
              .default_text = "0.125",
              .doc = "with an operator other than reinhard: the fraction of the samples drawn "
                     "anew each frame, the rest kept from earlier frames; hdrtm map's "
                     "--sample-refresh"},
    Parameter{.id = Id::Enabled,
              .name = "enabled",
              .variable = "HDRSHIM",
              .launcher = "--off",
              .launcher_flag_value = "0",
              .type = Type::Switch,
              .default_text = "1",
              .doc = "0: the shim is loaded but passes everything through"},
    Parameter{.id = Id::Input,
              .name = "input",
              .variable = "HDRSHIM_INPUT",
              .launcher = "--input",
              .type = Type::Word,
              .words = "auto linear srgb expand",
              .default_text = "auto",
              .doc = "what the program writes: linear radiance, or sRGB display values (decoded "
                     "first); auto: linear if it enabled GL_FRAMEBUFFER_SRGB, else 8-bit "
                     "display values, expanded; expand: 8-bit display values (encoded as auto "
                     "decides) expanded to radiance first (expand_white, expand_peak), with "
                     "saturation 1 and gamut scale unless given"},
    Parameter{.id = Id::InputScale,
              .name = "input_scale",
              .variable = "HDRSHIM_INPUT_SCALE",
              .launcher = "--input-scale",
              .type = Type::Number,
              .bounds = kPositive,
              .default_text = "1",
              .doc = "the luminance of the program's value 1, in the pipeline's units (a "
                     "legacy program's 1 is display white): what it writes is read as that "
                     "many times brighter (docs/shim.md, \"Input scale\")"},
    Parameter{.id = Id::ExpandWhite,
              .name = "expand_white",
              .variable = "HDRSHIM_EXPAND_WHITE",
              .launcher = "--expand-white",
              .type = Type::Number,
              .bounds = {1, 1e4},
              .default_text = "8",
              .doc = "with input expand: L_white of the Reinhard curve the expansion inverts "
                     "(Banterle et al. 2006): display white becomes L = this, larger values "
                     "stretch the highlights more; 1: no expansion (docs/shim.md, \"8-bit "
                     "programs\")"},
    Parameter{.id = Id::ExpandPeak,
              .name = "expand_peak",
              .variable = "HDRSHIM_EXPAND_PEAK",
              .launcher = "--expand-peak",
              .type = Type::Number,
              .bounds = {0, 65504, true, false},
              .default_text = "8",
              .doc = "with input expand: L_max, what display white becomes (in the program's "
                     "units; input_scale applies on top); equal to expand_white, dark values "
                     "keep theirs"},
    Parameter{.id = Id::ExpandLift,
              .name = "expand_lift",
              .variable = "HDRSHIM_EXPAND_LIFT",
              .launcher = "--expand-lift",
              .type = Type::Number,
              .bounds = {0, kInf, true, false},
              .default_text = "1",
              .doc = "with input expand: the most the key lifts an expanded frame, as a multiple "
                     "of the scale that gives the program's own picture back (max_lift = this "
                     "times expand_white / expand_peak, if lower): 1 never brightens a dark "
                     "frame past its own look; inf: the key alone (docs/shim.md, \"8-bit "
                     "programs\")"},
    Parameter{.id = Id::GammaRamp,
              .name = "gamma_ramp",
              .variable = "HDRSHIM_GAMMA_RAMP",
              .launcher = "--gamma-ramp",
              .type = Type::Word,
              .words = "input ignore pass",
              .default_text = "input",
              .doc = "a gamma ramp the program sets (XF86VidMode, XRandR): input reads its "
                     "picture through it before tone mapping, ignore drops it, pass sends it "
                     "to the screen; the screen's ramp is untouched but with pass"},
    Parameter{.id = Id::ToggleKey,
              .name = "toggle_key",
              .variable = "HDRSHIM_TOGGLE_KEY",
              .launcher = "--toggle-key",
              .type = Type::Text,
              .what = "an X key name (Home, F10, ...), or none",
              .default_text = "Home",
              .doc = "the key that switches between tone-mapped and pass-through, read from the "
                     "keyboard's state (never from the program's events)"},
    Parameter{.id = Id::CycleKey,
              .name = "cycle_key",
              .variable = "HDRSHIM_CYCLE_KEY",
              .launcher = "--cycle-key",
              .type = Type::Text,
              .what = "an X key name, or none",
              .default_text = "End",
              .doc = "the key that cycles the zones: 0, auto, 8"},
    Parameter{.id = Id::Dither,
              .name = "dither",
              .variable = "HDRSHIM_DITHER",
              .launcher = "--dither",
              .type = Type::Switch,
              .default_text = "1",
              .doc = "dither the 8-bit output (±1 LSB triangular noise)"},
    Parameter{.id = Id::CaptureDir,
              .name = "capture_dir",
              .variable = "HDRSHIM_CAPTURE_DIR",
              .launcher = "--capture-dir",
              .type = Type::Text,
              .what = "a folder (created)",
              .default_text = "none",
              .doc = "write captured frames here: input (EXR), output (PNG), statistics (JSON)"},
    Parameter{.id = Id::CaptureFrames,
              .name = "capture_frames",
              .variable = "HDRSHIM_CAPTURE_FRAMES",
              .launcher = "--capture-frames",
              .type = Type::Frames,
              .default_text = "all",
              .fallback = "0",
              .doc = "which frames are captured, counted per context from 0; a bad value "
                     "captures frame 0 alone"},
    Parameter{.id = Id::Stats,
              .name = "stats",
              .variable = "HDRSHIM_STATS",
              .launcher = "--stats",
              .type = Type::Text,
              .what = "a file",
              .default_text = "none",
              .doc = "write one JSON line of statistics per frame to this file"},
    Parameter{.id = Id::Log,
              .name = "log",
              .variable = "HDRSHIM_LOG",
              .launcher = "--log",
              .type = Type::Log,
              .default_text = "warn",
              .doc = "what the shim says, and where (stderr unless :FILE)"},
    Parameter{.id = Id::Exclude,
              .name = "exclude",
              .variable = "HDRSHIM_EXCLUDE",
              .launcher = "--exclude",
              .type = Type::NameList,
              .what = "program names",
              .default_text = "none",
              .doc = "processes left alone, by name (/proc/self/comm, 15 characters): "
                     "launchers, helpers"},
    Parameter{.id = Id::MinSize,
              .name = "min_size",
              .variable = "HDRSHIM_MIN_SIZE",
              .launcher = "--min-size",
              .type = Type::Size,
              .bounds = {0, 65536},
              .default_text = "0x0",
              .doc = "drawables smaller than this are left alone: splash screens, menus, "
                     "tooltips"},
    Parameter{.id = Id::WindowTitle,
              .name = "window_title",
              .variable = "HDRSHIM_WINDOW_TITLE",
              .launcher = "--window-title",
              .type = Type::Text,
              .what = "a fnmatch pattern (*, ?, [...])",
              .default_text = "*",
              .doc = "only GLX windows whose title matches are tone-mapped"},
    Parameter{.id = Id::OsmesaFrame,
              .name = "osmesa_frame",
              .variable = "HDRSHIM_OSMESA_FRAME",
              .launcher = "--osmesa-frame",
              .type = Type::WordList,
              .words = "finish flush makecurrent",
              .default_text = "finish",
              .doc = "where an OSMesa frame ends (OSMesa has no swap)"},
    Parameter{.id = Id::Fault,
              .name = "fault",
              .variable = "HDRSHIM_FAULT",
              .type = Type::Word,
              .words = "none private-context framebuffer pipeline present operator",
              .default_text = "none",
              .doc = "force one failure class (tests): that context falls back to pass-through; "
                     "operator: the pipeline refuses HDRSHIM_OPERATOR's operator, and Reinhard's "
                     "runs"},
    Parameter{.id = Id::Hud,
              .name = "hud",
              .variable = "HDRSHIM_HUD",
              .launcher = "--hud",
              .launcher_flag_value = "1",
              .type = Type::Switch,
              .default_text = "0",
              .doc = "1: draw the HUD over the tone-mapped picture, in the shim's own pass "
                     "(docs/shim.md, \"HUD\"); 0 makes nothing of it"},
    Parameter{.id = Id::HudPosition,
              .name = "hud_position",
              .variable = "HDRSHIM_HUD_POSITION",
              .launcher = "--hud-position",
              .type = Type::Word,
              .words = "top-left top-right bottom-left bottom-right",
              .default_text = "top-left",
              .doc = "the window's corner the HUD sits in"},
    Parameter{.id = Id::HudContents,
              .name = "hud_contents",
              .variable = "HDRSHIM_HUD_CONTENTS",
              .launcher = "--hud-contents",
              .type = Type::WordList,
              .words = "operator key zones luminance plot ms",
              .default_text = "operator,key,zones,luminance,plot,ms",
              .doc = "which of the HUD's lines show (always in this order): the operator, the "
                     "key, the zones run, the log-average and adapted luminance, a plot of the "
                     "adapted luminance over the last 5 s, the shim's milliseconds a frame"},
    Parameter{.id = Id::HudScale,
              .name = "hud_scale",
              .variable = "HDRSHIM_HUD_SCALE",
              .launcher = "--hud-scale",
              .type = Type::Number,
              .bounds = {0.5, 4},
              .default_text = "1",
              .doc = "the HUD's size: 1 is 16-pixel text"},
    Parameter{.id = Id::TextureDump,
              .name = "texture_dump",
              .variable = "HDRSHIM_TEXTURE_DUMP",
              .launcher = "--texture-dump",
              .type = Type::Text,
              .what = "a folder (created)",
              .default_text = "none",
              .doc = "write each texture the program uploads here once, as <hash>.png "
                     "(docs/shim.md, \"Texture packs\"); read at start only"},
    Parameter{.id = Id::TexturePack,
              .name = "texture_pack",
              .variable = "HDRSHIM_TEXTURE_PACK",
              .launcher = "--texture-pack",
              .type = Type::Text,
              .what = "a folder of <hash>.exr or <hash>.hdr",
              .default_text = "none",
              .doc = "replace each uploaded texture whose hash names an image here by that "
                     "image, as RGBA16F (docs/shim.md, \"Texture packs\"); read at start only"},
    Parameter{.id = Id::TextureStorage,
              .name = "texture_storage",
              .variable = "HDRSHIM_TEXTURE_STORAGE",
              .launcher = "--texture-storage",
              .type = Type::Word,
              .words = "mutable keep",
              .default_text = "mutable",
              .doc = "with texture_pack: mutable allocates the 2-D and cube textures of "
                     "glTexStorage2D level by level so that pack images can replace them (GL "
                     "then calls them mutable: glTextureView refuses them); keep allocates "
                     "them as the program asks, and the pack skips them; read at start only"},
};

[[noreturn]] void fail(const std::string& reason, const Parameter& p) {
  throw ParameterError(reason + "; expected " + expected(p));
}

const Parameter& of_type(Id id, std::initializer_list<Type> types) {
  const Parameter& p = parameter(id);
  for (Type t : types) {
    if (p.type == t) return p;
  }
  throw std::logic_error(std::string(p.name) + " is not a " +
                         std::string(type_name(*types.begin())));
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> items;
  for (size_t start = 0;;) {
    const size_t end = text.find(separator, start);
    items.push_back(text.substr(start, end - start));
    if (end == std::string_view::npos) return items;
    start = end + 1;
  }
}

bool has_white_space(std::string_view text) {
  return text.find_first_of(" \t\n\v\f\r") != std::string_view::npos;
}

// "a, b or c" (joiner "or") or "a, b, c" (joiner ",").
std::string listed(std::string_view words, const std::string& last_joiner) {
  const auto items = split(words, ' ');
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? last_joiner : ", ";
    out += items[i];
  }
  return out;
}

// The comma-separated items of a list, none empty, none with white space around it (names
// may have it inside: Firefox's content processes are "Web Content").
std::vector<std::string_view> list_items(std::string_view text, const Parameter& p) {
  if (text.empty()) fail("is empty", p);
  const auto items = split(text, ',');
  for (std::string_view item : items) {
    if (item.empty()) fail("has an empty item", p);
    if (has_white_space(item.substr(0, 1)) || has_white_space(item.substr(item.size() - 1)))
      fail(quoted(item) + " has white space around it", p);
  }
  return items;
}

bool is_word_of(std::string_view word, std::string_view words) {
  for (std::string_view w : split(words, ' ')) {
    if (w == word) return true;
  }
  return false;
}

}  // namespace

std::span<const Parameter> parameters() {
  return kTable;
}

const Parameter& parameter(ParameterId id) {
  return kTable.at(static_cast<size_t>(id));
}

std::string_view type_name(ParameterType type) {
  switch (type) {
    case Type::Number:
      return "number";
    case Type::Integer:
      return "integer";
    case Type::Seconds:
      return "seconds";
    case Type::Zones:
      return "zones";
    case Type::White:
      return "white";
    case Type::Word:
      return "word";
    case Type::WordList:
      return "words";
    case Type::Switch:
      return "switch";
    case Type::Text:
      return "text";
    case Type::NameList:
      return "names";
    case Type::Frames:
      return "frames";
    case Type::Size:
      return "size";
    case Type::Log:
      return "log";
  }
  return "?";
}

std::string expected(const Parameter& p) {
  switch (p.type) {
    case Type::Number:
      return "a number " + p.bounds.text();
    case Type::Integer:
      return "an integer from " + shortest(p.bounds.lo) + " to " + shortest(p.bounds.hi);
    case Type::Seconds:
      return "seconds " + p.bounds.text();
    case Type::Zones:
      return "0.." + std::to_string(kMaxZones) + " or auto";
    case Type::White:
      return "inf, max or a number " + kPositive.text();
    case Type::Word:
      return listed(p.words, " or ");
    case Type::WordList:
      return "a comma-separated list of " + listed(p.words, " and ");
    case Type::Switch:
      return "0 or 1 (or off/on, no/yes, false/true)";
    case Type::Text:
      return std::string(p.what);
    case Type::NameList:
      return std::string(p.what) + ", comma-separated";
    case Type::Frames:
      return std::string(FrameSet::kSyntax);
    case Type::Size:
      return "WxH with sides from " + std::to_string(static_cast<int>(p.bounds.lo)) + " to " +
             std::to_string(static_cast<int>(p.bounds.hi));
    case Type::Log:
      return "off, error, warn, info or debug, optionally followed by :FILE";
  }
  return "?";
}

std::string range_text(const Parameter& p) {
  switch (p.type) {
    case Type::Number:
    case Type::Seconds: {
      std::string text = p.bounds.text();
      if (text.rfind("in ", 0) == 0) text = text.substr(3);
      if (text.rfind(">=", 0) == 0) text = "≥" + text.substr(2);
      return text;
    }
    case Type::Integer:
      return shortest(p.bounds.lo) + ".." + shortest(p.bounds.hi);
    case Type::Zones:
      return "0.." + std::to_string(kMaxZones) + ", auto";
    case Type::White:
      return "inf, max, > 0";
    case Type::Word:
      return listed(p.words, ", ");
    case Type::WordList:
      return "a list of " + listed(p.words, ", ");
    case Type::Switch:
      return "0, 1";
    case Type::Text:
      return std::string(p.what);
    case Type::NameList:
      return std::string(p.what) + ", comma-separated";
    case Type::Frames:
      return "all, or like 0,5,10-20,100-";
    case Type::Size:
      return "WxH, sides " + std::to_string(static_cast<int>(p.bounds.lo)) + ".." +
             std::to_string(static_cast<int>(p.bounds.hi));
    case Type::Log:
      return "off, error, warn, info, debug, then optionally :FILE";
  }
  return "?";
}

std::string_view hdrtm_default(const Parameter& p) {
  return p.hdrtm_default.empty() ? p.default_text : p.hdrtm_default;
}

std::optional<std::string> check(ParameterId id, std::string_view text) {
  try {
    switch (parameter(id).type) {
      case Type::Number:
      case Type::Seconds:
        parse_number(id, text);
        break;
      case Type::Integer:
        parse_integer(id, text);
        break;
      case Type::Zones:
        parse_zones(text);
        break;
      case Type::White:
        parse_white(text);
        break;
      case Type::Word:
        parse_word(id, text);
        break;
      case Type::WordList:
        parse_words(id, text);
        break;
      case Type::Switch:
        parse_switch(id, text);
        break;
      case Type::Text:
        parse_text(id, text);
        break;
      case Type::NameList:
        parse_names(id, text);
        break;
      case Type::Frames:
        parse_frames(text);
        break;
      case Type::Size:
        parse_size(id, text);
        break;
      case Type::Log:
        parse_log(text);
        break;
    }
  } catch (const ParameterError& e) {
    return e.what();
  }
  return std::nullopt;
}

double parse_number(ParameterId id, std::string_view text) {
  const Parameter& p = of_type(id, {Type::Number, Type::Seconds});
  return parse_number(text, p.bounds, expected(p));
}

int parse_integer(ParameterId id, std::string_view text) {
  const Parameter& p = of_type(id, {Type::Integer});
  return static_cast<int>(tonemap::parse_integer(text, static_cast<long long>(p.bounds.lo),
                                                 static_cast<long long>(p.bounds.hi), expected(p)));
}

ZoneCount parse_zones(std::string_view text) {
  if (text == "auto") return {kMaxZones, true};
  const Parameter& p = parameter(Id::Zones);
  return {static_cast<int>(parse_integer(text, 0, kMaxZones, expected(p))), false};
}

White parse_white(std::string_view text) {
  if (text == "inf" || text == "infinity") return White{};
  if (text == "max") return White{White::Mode::Max, 0.0};
  return White{White::Mode::Value, parse_number(text, kPositive, expected(parameter(Id::White)))};
}

std::string parse_word(ParameterId id, std::string_view text) {
  const Parameter& p = of_type(id, {Type::Word});
  if (text.empty()) fail("is empty", p);
  if (has_white_space(text)) fail("contains white space", p);
  if (!is_word_of(text, p.words)) fail("not one of the choices", p);
  return std::string(text);
}

std::vector<std::string> parse_words(ParameterId id, std::string_view text) {
  const Parameter& p = of_type(id, {Type::WordList});
  std::vector<std::string> words;
  for (std::string_view item : list_items(text, p)) {
    if (!is_word_of(item, p.words)) fail(quoted(item) + " is not one of the choices", p);
    words.emplace_back(item);
  }
  return words;
}

bool parse_switch(ParameterId id, std::string_view text) {
  const Parameter& p = of_type(id, {Type::Switch});
  if (text == "1" || text == "on" || text == "yes" || text == "true") return true;
  if (text == "0" || text == "off" || text == "no" || text == "false") return false;
  fail(text.empty()            ? "is empty"
       : has_white_space(text) ? "contains white space"
                               : "not a switch",
       p);
}

std::string parse_text(ParameterId id, std::string_view text) {
  const Parameter& p = of_type(id, {Type::Text});
  if (text.empty()) fail("is empty", p);
  return std::string(text);
}

std::vector<std::string> parse_names(ParameterId id, std::string_view text) {
  const Parameter& p = of_type(id, {Type::NameList});
  std::vector<std::string> names;
  for (std::string_view item : list_items(text, p)) names.emplace_back(item);
  return names;
}

FrameSet parse_frames(std::string_view text) {
  return FrameSet::parse(text);
}

FrameSize parse_size(ParameterId id, std::string_view text) {
  const Parameter& p = of_type(id, {Type::Size});
  return parse_frame_size(text, static_cast<int>(p.bounds.lo), static_cast<int>(p.bounds.hi));
}

LogSetting parse_log(std::string_view text) {
  const Parameter& p = parameter(Id::Log);
  if (text.empty()) fail("is empty", p);
  const size_t colon = text.find(':');
  std::string level(text.substr(0, colon));
  if (level == "none") level = "off";
  if (level == "warning") level = "warn";
  if (!is_word_of(level, "off error warn info debug"))
    fail(quoted(text.substr(0, colon)) + " is not a level", p);
  if (colon == std::string_view::npos) return {level, ""};
  if (colon + 1 == text.size()) fail("has no file after ':'", p);
  return {level, std::string(text.substr(colon + 1))};
}

std::optional<std::string> check_number(ParameterId id, double value) {
  const Parameter& p = of_type(id, {Type::Number, Type::Seconds});
  const std::string problem = number_problem(value, p.bounds);
  if (problem.empty()) return std::nullopt;
  return problem + "; expected " + expected(p);
}

std::optional<std::string> check_zones(int zones, bool automatic) {
  if (automatic ? zones >= 1 && zones <= kMaxZones : zones >= 0 && zones <= kMaxZones)
    return std::nullopt;
  return "out of range; expected " + expected(parameter(Id::Zones));
}

std::optional<std::string> check_white(const White& white) {
  if (white.mode != White::Mode::Value) return std::nullopt;
  const std::string problem = number_problem(white.value, kPositive);
  if (problem.empty()) return std::nullopt;
  return problem + "; expected " + expected(parameter(Id::White));
}

std::optional<std::string> check_integer(ParameterId id, long long value) {
  const Parameter& p = of_type(id, {Type::Integer});
  if (value >= p.bounds.lo && value <= p.bounds.hi) return std::nullopt;
  return "out of range; expected " + expected(p);
}

namespace {

std::vector<OperatorSetting> make_operator_settings() {
  std::vector<OperatorSetting> settings;
  for (const operators::OperatorInfo& info : operators::operator_list()) {
    for (const operators::OperatorParameter& p : info.parameters) {
      OperatorSetting s{&info, &p, std::string(p.key), "HDRSHIM_", "--" + std::string(p.key)};
      for (char& c : s.name) c = c == '-' ? '_' : c;
      for (char c : s.name) s.variable += static_cast<char>(std::toupper(c));
      settings.push_back(std::move(s));
    }
  }
  return settings;
}

}  // namespace

std::span<const OperatorSetting> operator_settings() {
  static const std::vector<OperatorSetting> settings = make_operator_settings();
  return settings;
}

const OperatorSetting* operator_setting_named(std::string_view name_or_key) {
  for (const OperatorSetting& s : operator_settings()) {
    if (s.name == name_or_key || s.parameter->key == name_or_key) return &s;
  }
  return nullptr;
}

std::string expected(const OperatorSetting& s) {
  return std::string(s.parameter->integer ? "an integer " : "a number ") +
         s.parameter->bounds.text();
}

std::string range_text(const OperatorSetting& s) {
  std::string text = s.parameter->bounds.text();
  if (text.rfind("in ", 0) == 0) text = text.substr(3);
  if (text.rfind(">=", 0) == 0) text = "≥" + text.substr(2);
  return text;
}

std::string default_text(const OperatorSetting& s) {
  return shortest(s.parameter->fallback);
}

double parse_operator_value(const OperatorSetting& s, std::string_view text) {
  const double value = parse_number(text, s.parameter->bounds, expected(s));
  if (s.parameter->integer && value != std::floor(value))
    throw ParameterError("not an integer; expected " + expected(s));
  return value;
}

std::optional<std::string> check_operator_value(const OperatorSetting& s, double value) {
  const std::string problem = number_problem(value, s.parameter->bounds);
  if (!problem.empty()) return problem + "; expected " + expected(s);
  if (s.parameter->integer && value != std::floor(value))
    return "not an integer; expected " + expected(s);
  return std::nullopt;
}

operators::OperatorValues operator_values_for(std::string_view name,
                                              const operators::OperatorValues& all) {
  operators::OperatorValues values;
  for (const operators::OperatorParameter& p : operators::operator_info(name).parameters) {
    if (const auto found = all.find(p.key); found != all.end())
      values[std::string(p.key)] = found->second;
  }
  return values;
}

std::string operator_words() {
  std::string words = "reinhard";
  for (const operators::OperatorInfo& info : operators::operator_list())
    words += " " + std::string(info.name);
  return words;
}

}  // namespace tonemap
