// The shim's settings parsed from an environment given as a map (no process environment):
// every variable with good values, and bad values that keep the default with one warning
// naming the variable.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "settings.hpp"
#include "tonemap/operator_frame.hpp"
#include "tonemap/parameters.hpp"

namespace {

using hdrshim::Environment;
using hdrshim::parse_settings;
using hdrshim::Settings;

struct Parsed {
  Settings settings;
  std::vector<std::string> warnings;
};

Parsed parse(const Environment& environment) {
  Parsed p;
  p.settings = parse_settings(environment, p.warnings);
  return p;
}

// Every field, as text, so that two settings compare whole.
std::string describe(const Settings& s) {
  std::ostringstream out;
  out.precision(17);
  const tonemap::ToneMapParams& p = s.params;
  out << s.enabled << ' ' << p.key << ' ' << p.zones << ' ' << p.auto_zones << ' '
      << p.zone_tolerance << ' ' << p.phi << ' ' << p.epsilon << ' ' << p.saturation << ' '
      << p.white.to_string() << ' ' << p.delta << ' ' << s.adaptation.tau_up << ' '
      << s.adaptation.tau_down << ' ' << s.adaptation.dt_max << ' '
      << (s.fixed_dt ? std::to_string(*s.fixed_dt) : "clock") << ' '
      << static_cast<int>(s.precision) << ' ' << static_cast<int>(s.blur) << ' '
      << s.statistics_samples << ' ' << s.operator_name << '|'
      << static_cast<int>(s.sampling.strategy) << ' ' << s.sampling.samples << ' '
      << s.sampling.refresh << ' ' << s.segments << ' ';
  for (const auto& [key, value] : s.operator_values) out << key << '=' << value << ',';
  out << ' ' << static_cast<int>(s.input) << ' ' << s.input_scale << ' ' << s.expansion.white << ' '
      << s.expansion.peak << ' ' << s.expand_lift << ' ' << static_cast<int>(p.gamut) << ' '
      << p.max_lift << ' ' << static_cast<int>(s.gamma_ramp) << ' ' << s.toggle_key << '|'
      << s.cycle_key << ' ' << s.dither << ' ' << s.capture_dir << '|'
      << s.capture_frames.contains(0) << s.capture_frames.contains(1)
      << s.capture_frames.contains(1LL << 50) << ' ' << s.stats_path << '|' << s.osmesa.finish
      << s.osmesa.flush << s.osmesa.make_current << ' ' << static_cast<int>(s.fault) << ' ';
  for (const std::string& e : s.exclude) out << e << ',';
  out << ' ' << s.min_width << 'x' << s.min_height << ' ' << s.window_title << '|'
      << static_cast<int>(s.log_level) << ' ' << s.log_path << ' ' << s.hud.on
      << static_cast<int>(s.hud.corner) << s.hud.operator_line << s.hud.key << s.hud.zones
      << s.hud.luminance << s.hud.plot << s.hud.ms << ' ' << s.hud.scale << ' '
      << s.texture_dump_dir << '|' << s.texture_pack_dir << ' ' << s.texture_storage_mutable;
  return out.str();
}

const std::string kDefaults = describe(Settings{});

TEST(Settings, NoVariablesAreTheDefaults) {
  const Parsed p = parse({});
  EXPECT_TRUE(p.warnings.empty());
  EXPECT_EQ(describe(p.settings), kDefaults);
  // The defaults the table documents are the ones Settings has.
  const Settings& s = p.settings;
  EXPECT_TRUE(s.enabled);
  EXPECT_TRUE(s.dither);
  EXPECT_EQ(s.precision, tonemap::gpu::Precision::Fp16);
  EXPECT_EQ(s.blur, tonemap::gpu::BlurMethod::Exact);
  EXPECT_EQ(s.statistics_samples, 1);
  EXPECT_EQ(s.input, hdrshim::InputEncoding::Auto);
  EXPECT_EQ(s.input_scale, 1.0);
  EXPECT_EQ(
      s.expansion.white,
      tonemap::parse_number(tonemap::ParameterId::ExpandWhite,
                            tonemap::parameter(tonemap::ParameterId::ExpandWhite).default_text));
  EXPECT_EQ(
      s.expansion.peak,
      tonemap::parse_number(tonemap::ParameterId::ExpandPeak,
                            tonemap::parameter(tonemap::ParameterId::ExpandPeak).default_text));
  EXPECT_EQ(s.expand_lift, 1.0);
  EXPECT_EQ(tonemap::parameter(tonemap::ParameterId::ExpandLift).default_text, "1");
  EXPECT_EQ(tonemap::gamut_name(s.params.gamut),
            tonemap::parameter(tonemap::ParameterId::Gamut).default_text);
  EXPECT_EQ(s.gamma_ramp, hdrshim::GammaRampMode::Input);
  EXPECT_EQ(s.toggle_key, "Home");
  EXPECT_EQ(s.cycle_key, "End");
  EXPECT_EQ(s.log_level, hdrshim::LogLevel::Warn);
  EXPECT_FALSE(s.fixed_dt);
  EXPECT_TRUE(s.capture_frames.contains(0) && s.capture_frames.contains(1LL << 50));
  EXPECT_EQ(s.window_title, "*");
  EXPECT_TRUE(s.osmesa.finish && !s.osmesa.flush && !s.osmesa.make_current);
  EXPECT_EQ(s.fault, hdrshim::Fault::Off);
  EXPECT_EQ(s.min_width, 0);
  EXPECT_EQ(s.min_height, 0);
  EXPECT_EQ(s.operator_name, "");  // "reinhard"
  EXPECT_EQ(tonemap::parameter(tonemap::ParameterId::Operator).default_text, "reinhard");
  const tonemap::sampling::SamplingParams sampling;
  EXPECT_EQ(s.sampling.strategy, sampling.strategy);
  EXPECT_EQ(tonemap::sampling::strategy_name(s.sampling.strategy),
            tonemap::parameter(tonemap::ParameterId::Sampling).default_text);
  EXPECT_EQ(s.sampling.samples, sampling.samples);
  EXPECT_EQ(s.sampling.samples,
            tonemap::parse_integer(tonemap::ParameterId::Samples,
                                   tonemap::parameter(tonemap::ParameterId::Samples).default_text));
  EXPECT_EQ(s.sampling.refresh, sampling.refresh);
  EXPECT_EQ(
      s.sampling.refresh,
      tonemap::parse_number(tonemap::ParameterId::SampleRefresh,
                            tonemap::parameter(tonemap::ParameterId::SampleRefresh).default_text));
  EXPECT_EQ(s.segments, tonemap::gpu::SampledOperator{}.segments);
  EXPECT_EQ(s.segments, tonemap::OperatorFrameOptions{}.segments);
  EXPECT_EQ(s.segments, tonemap::parse_integer(
                            tonemap::ParameterId::Segments,
                            tonemap::parameter(tonemap::ParameterId::Segments).default_text));
  EXPECT_TRUE(s.operator_values.empty());  // each operator's own default
  EXPECT_FALSE(s.hud.on);
  EXPECT_EQ(s.hud.corner, hdrshim::HudCorner::TopLeft);
  EXPECT_TRUE(s.hud.operator_line && s.hud.key && s.hud.zones && s.hud.luminance && s.hud.plot &&
              s.hud.ms);
  EXPECT_EQ(s.hud.scale, 1.0);
}

// Good values of every variable, each alone.
TEST(Settings, EveryVariableTakesItsValues) {
  using S = const Settings&;
  struct Case {
    std::string variable, value;
    std::function<bool(S)> expected;
  } cases[] = {
      {"HDRSHIM", "0", [](S s) { return !s.enabled; }},
      {"HDRSHIM", "off", [](S s) { return !s.enabled; }},
      {"HDRSHIM", "false", [](S s) { return !s.enabled; }},
      {"HDRSHIM_KEY", "0.36", [](S s) { return s.params.key == 0.36; }},
      {"HDRSHIM_KEY", "+2e-1", [](S s) { return s.params.key == 0.2; }},
      {"HDRSHIM_ZONES", "8", [](S s) { return s.params.zones == 8 && !s.params.auto_zones; }},
      {"HDRSHIM_ZONES", "auto", [](S s) { return s.params.zones == 8 && s.params.auto_zones; }},
      {"HDRSHIM_ZONE_TOLERANCE", "1", [](S s) { return s.params.zone_tolerance == 1; }},
      {"HDRSHIM_EPSILON", "0.1", [](S s) { return s.params.epsilon == 0.1; }},
      {"HDRSHIM_PHI", "64", [](S s) { return s.params.phi == 64; }},
      {"HDRSHIM_PHI", "-0", [](S s) { return s.params.phi == 0 && !std::signbit(s.params.phi); }},
      {"HDRSHIM_SATURATION", "2", [](S s) { return s.params.saturation == 2; }},
      {"HDRSHIM_WHITE", "max",
       [](S s) { return s.params.white.mode == tonemap::White::Mode::Max; }},
      {"HDRSHIM_WHITE", "3", [](S s) { return s.params.white.value == 3; }},
      {"HDRSHIM_TAU_UP", "0", [](S s) { return s.adaptation.tau_up == 0; }},
      {"HDRSHIM_TAU_DOWN", "2.5", [](S s) { return s.adaptation.tau_down == 2.5; }},
      {"HDRSHIM_DT_MAX", "inf", [](S s) { return std::isinf(s.adaptation.dt_max); }},
      {"HDRSHIM_DT", "0.016", [](S s) { return s.fixed_dt == 0.016; }},
      {"HDRSHIM_DT", "0", [](S s) { return s.fixed_dt == 0.0; }},
      {"HDRSHIM_PRECISION", "fp32",
       [](S s) { return s.precision == tonemap::gpu::Precision::Fp32; }},
      {"HDRSHIM_BLUR", "pyramid", [](S s) { return s.blur == tonemap::gpu::BlurMethod::Pyramid; }},
      {"HDRSHIM_BLUR", "multiscale",
       [](S s) { return s.blur == tonemap::gpu::BlurMethod::Multiscale; }},
      {"HDRSHIM_STATISTICS", "all", [](S s) { return s.statistics_samples == 0; }},
      {"HDRSHIM_STATISTICS", "4", [](S s) { return s.statistics_samples == 2; }},
      {"HDRSHIM_OPERATOR", "drago03", [](S s) { return s.operator_name == "drago03"; }},
      {"HDRSHIM_OPERATOR", "pattanaik00", [](S s) { return s.operator_name == "pattanaik00"; }},
      {"HDRSHIM_SAMPLING", "random",
       [](S s) { return s.sampling.strategy == tonemap::sampling::Strategy::Random; }},
      {"HDRSHIM_SAMPLING", "downsample",
       [](S s) { return s.sampling.strategy == tonemap::sampling::Strategy::Downsample; }},
      {"HDRSHIM_SAMPLES", "256", [](S s) { return s.sampling.samples == 256; }},
      {"HDRSHIM_SAMPLES", "65536", [](S s) { return s.sampling.samples == 65536; }},
      {"HDRSHIM_SEGMENTS", "4096", [](S s) { return s.segments == 4096; }},
      {"HDRSHIM_SEGMENTS", "1", [](S s) { return s.segments == 1; }},
      {"HDRSHIM_SAMPLE_REFRESH", "1", [](S s) { return s.sampling.refresh == 1; }},
      {"HDRSHIM_DRAGO03_BIAS", "0.7",
       [](S s) { return s.operator_values.at("drago03-bias") == 0.7; }},
      {"HDRSHIM_WARD97_BINS", "50", [](S s) { return s.operator_values.at("ward97-bins") == 50; }},
      {"HDRSHIM_INPUT", "srgb", [](S s) { return s.input == hdrshim::InputEncoding::Srgb; }},
      {"HDRSHIM_INPUT", "linear", [](S s) { return s.input == hdrshim::InputEncoding::Linear; }},
      {"HDRSHIM_INPUT_SCALE", "250", [](S s) { return s.input_scale == 250; }},
      {"HDRSHIM_INPUT", "expand", [](S s) { return s.input == hdrshim::InputEncoding::Expand; }},
      {"HDRSHIM_EXPAND_WHITE", "32", [](S s) { return s.expansion.white == 32; }},
      {"HDRSHIM_EXPAND_WHITE", "1", [](S s) { return s.expansion.white == 1; }},
      {"HDRSHIM_EXPAND_PEAK", "1000", [](S s) { return s.expansion.peak == 1000; }},
      {"HDRSHIM_EXPAND_LIFT", "inf", [](S s) { return std::isinf(s.expand_lift); }},
      {"HDRSHIM_EXPAND_LIFT", "2", [](S s) { return s.expand_lift == 2; }},
      {"HDRSHIM_MAX_LIFT", "1", [](S s) { return s.params.max_lift == 1; }},
      {"HDRSHIM_MAX_LIFT", "1e3", [](S s) { return s.params.max_lift == 1e3; }},
      {"HDRSHIM_GAMUT", "scale", [](S s) { return s.params.gamut == tonemap::Gamut::Scale; }},
      {"HDRSHIM_GAMUT", "desaturate",
       [](S s) { return s.params.gamut == tonemap::Gamut::Desaturate; }},
      {"HDRSHIM_GAMMA_RAMP", "ignore",
       [](S s) { return s.gamma_ramp == hdrshim::GammaRampMode::Ignore; }},
      {"HDRSHIM_GAMMA_RAMP", "pass",
       [](S s) { return s.gamma_ramp == hdrshim::GammaRampMode::Pass; }},
      {"HDRSHIM_TOGGLE_KEY", "F10", [](S s) { return s.toggle_key == "F10"; }},
      {"HDRSHIM_CYCLE_KEY", "none", [](S s) { return s.cycle_key == "none"; }},
      {"HDRSHIM_DITHER", "0", [](S s) { return !s.dither; }},
      {"HDRSHIM_CAPTURE_DIR", "/tmp/c d", [](S s) { return s.capture_dir == "/tmp/c d"; }},
      {"HDRSHIM_TEXTURE_DUMP", "/tmp/d", [](S s) { return s.texture_dump_dir == "/tmp/d"; }},
      {"HDRSHIM_TEXTURE_PACK", "pack", [](S s) { return s.texture_pack_dir == "pack"; }},
      {"HDRSHIM_TEXTURE_STORAGE", "keep", [](S s) { return !s.texture_storage_mutable; }},
      {"HDRSHIM_CAPTURE_FRAMES", "1,3-",
       [](S s) {
         return !s.capture_frames.contains(0) && s.capture_frames.contains(1) &&
                !s.capture_frames.contains(2) && s.capture_frames.contains(3);
       }},
      {"HDRSHIM_STATS", "s.jsonl", [](S s) { return s.stats_path == "s.jsonl"; }},
      {"HDRSHIM_LOG", "debug:/tmp/l",
       [](S s) { return s.log_level == hdrshim::LogLevel::Debug && s.log_path == "/tmp/l"; }},
      {"HDRSHIM_LOG", "off", [](S s) { return s.log_level == hdrshim::LogLevel::Off; }},
      {"HDRSHIM_EXCLUDE", "steam,Web Content",
       [](S s) {
         return s.exclude == std::vector<std::string>{"steam", "Web Content"};
       }},
      {"HDRSHIM_MIN_SIZE", "64x48", [](S s) { return s.min_width == 64 && s.min_height == 48; }},
      {"HDRSHIM_WINDOW_TITLE", "Quake*", [](S s) { return s.window_title == "Quake*"; }},
      {"HDRSHIM_OSMESA_FRAME", "flush,makecurrent",
       [](S s) { return !s.osmesa.finish && s.osmesa.flush && s.osmesa.make_current; }},
      {"HDRSHIM_FAULT", "pipeline", [](S s) { return s.fault == hdrshim::Fault::Pipeline; }},
      {"HDRSHIM_FAULT", "present", [](S s) { return s.fault == hdrshim::Fault::Present; }},
      {"HDRSHIM_FAULT", "operator", [](S s) { return s.fault == hdrshim::Fault::Operator; }},
      {"HDRSHIM_HUD", "1", [](S s) { return s.hud.on; }},
      {"HDRSHIM_HUD", "on", [](S s) { return s.hud.on; }},
      {"HDRSHIM_HUD_POSITION", "bottom-right",
       [](S s) { return s.hud.corner == hdrshim::HudCorner::BottomRight; }},
      {"HDRSHIM_HUD_POSITION", "top-right",
       [](S s) { return s.hud.corner == hdrshim::HudCorner::TopRight; }},
      {"HDRSHIM_HUD_CONTENTS", "plot,key",
       [](S s) {
         return s.hud.plot && s.hud.key && !s.hud.operator_line && !s.hud.zones &&
                !s.hud.luminance && !s.hud.ms;
       }},
      {"HDRSHIM_HUD_CONTENTS", "ms", [](S s) { return s.hud.ms && !s.hud.plot && !s.hud.key; }},
      {"HDRSHIM_HUD_SCALE", "2.5", [](S s) { return s.hud.scale == 2.5; }},
  };
  std::set<std::string> covered;
  for (const Case& c : cases) {
    const Parsed p = parse({{c.variable, c.value}});
    EXPECT_TRUE(p.warnings.empty()) << c.variable << "=" << c.value << ": " << p.warnings[0];
    EXPECT_TRUE(c.expected(p.settings)) << c.variable << "=" << c.value;
    EXPECT_NE(describe(p.settings), kDefaults) << c.variable << "=" << c.value;
    covered.insert(c.variable);
  }
  for (const tonemap::Parameter& row : tonemap::parameters()) {
    if (!row.variable.empty()) {
      EXPECT_TRUE(covered.count(std::string(row.variable))) << row.variable;
    }
  }
}

// Bad values: the default stays, one warning names the variable, the value, the table's
// message and the default.
TEST(Settings, BadValuesKeepTheDefaultWithOneWarning) {
  const std::pair<std::string, std::string> cases[] = {
      {"HDRSHIM", "2"},
      {"HDRSHIM_KEY", "abc"},
      {"HDRSHIM_KEY", "inf"},
      {"HDRSHIM_KEY", "0x1p-2"},
      {"HDRSHIM_ZONES", " 3"},  // the flag refuses it: so does the variable
      {"HDRSHIM_ZONES", "3.0"},
      {"HDRSHIM_ZONES", "99999999999999999999"},
      {"HDRSHIM_ZONE_TOLERANCE", "0"},
      {"HDRSHIM_EPSILON", "nan"},
      {"HDRSHIM_PHI", "65"},
      {"HDRSHIM_SATURATION", "4.5"},
      {"HDRSHIM_WHITE", "1e999"},
      {"HDRSHIM_TAU_UP", "-1"},
      {"HDRSHIM_TAU_DOWN", "inf"},
      {"HDRSHIM_DT_MAX", "0"},
      {"HDRSHIM_DT", "inf"},
      {"HDRSHIM_DT", "-0.1"},
      {"HDRSHIM_PRECISION", "fp8"},
      {"HDRSHIM_BLUR", "box"},
      {"HDRSHIM_STATISTICS", "2"},
      {"HDRSHIM_INPUT", "rgb"},
      {"HDRSHIM_DITHER", "2"},
      {"HDRSHIM_CAPTURE_DIR", ""},
      {"HDRSHIM_TEXTURE_DUMP", ""},
      {"HDRSHIM_TEXTURE_PACK", ""},
      {"HDRSHIM_STATS", ""},
      {"HDRSHIM_LOG", "loud"},
      {"HDRSHIM_EXCLUDE", ","},
      {"HDRSHIM_MIN_SIZE", "64"},
      {"HDRSHIM_MIN_SIZE", "70000x1"},
      {"HDRSHIM_WINDOW_TITLE", ""},
      {"HDRSHIM_OSMESA_FRAME", ""},
      {"HDRSHIM_OSMESA_FRAME", "finish,swap"},
      {"HDRSHIM_FAULT", "gpu"},
      {"HDRSHIM_INPUT_SCALE", "0"},
      {"HDRSHIM_EXPAND_WHITE", "0.5"},
      {"HDRSHIM_EXPAND_WHITE", "1e5"},
      {"HDRSHIM_EXPAND_PEAK", "0"},
      {"HDRSHIM_EXPAND_LIFT", "0"},
      {"HDRSHIM_EXPAND_LIFT", "0"},
      {"HDRSHIM_EXPAND_PEAK", "70000"},
      {"HDRSHIM_GAMUT", "hue"},
      {"HDRSHIM_MAX_LIFT", "0"},
      {"HDRSHIM_GAMMA_RAMP", "screen"},
      {"HDRSHIM_TOGGLE_KEY", ""},
      {"HDRSHIM_CYCLE_KEY", ""},
      {"HDRSHIM_OPERATOR", "Drago03"},
      {"HDRSHIM_OPERATOR", "reinhard "},
      {"HDRSHIM_SAMPLING", "exact"},  // hdrtm's alone: the shim has no pixels but samples
      {"HDRSHIM_SAMPLES", "255"},
      {"HDRSHIM_SAMPLES", "65537"},
      {"HDRSHIM_SAMPLES", "1e4"},
      {"HDRSHIM_SEGMENTS", "0"},
      {"HDRSHIM_SEGMENTS", "4097"},
      {"HDRSHIM_SAMPLE_REFRESH", "0"},
      {"HDRSHIM_SAMPLE_REFRESH", "1.5"},
      {"HDRSHIM_HUD", "yes please"},
      {"HDRSHIM_HUD_POSITION", "centre"},
      {"HDRSHIM_TEXTURE_STORAGE", "immutable"},
      {"HDRSHIM_HUD_CONTENTS", "key,fps"},
      {"HDRSHIM_HUD_CONTENTS", "key,,ms"},
      {"HDRSHIM_HUD_SCALE", "0.25"},
      {"HDRSHIM_HUD_SCALE", "5"},
  };
  std::set<std::string> covered;
  for (const auto& [variable, value] : cases) {
    const Parsed p = parse({{variable, value}});
    ASSERT_EQ(p.warnings.size(), 1u) << variable << "=" << value;
    const tonemap::Parameter* row = nullptr;
    for (const tonemap::Parameter& r : tonemap::parameters()) {
      if (r.variable == variable) row = &r;
    }
    ASSERT_NE(row, nullptr) << variable;
    const std::string expected = variable + "=" + tonemap::quoted(value) + " is invalid (" +
                                 *tonemap::check(row->id, value) + "); using the default " +
                                 std::string(row->default_text);
    EXPECT_EQ(p.warnings[0], expected);
    EXPECT_EQ(describe(p.settings), kDefaults) << variable << "=" << value;
    covered.insert(variable);
  }
  // Every variable but the frame set (the next test) is covered: an empty value too.
  for (const tonemap::Parameter& row : tonemap::parameters()) {
    if (row.variable.empty() || row.id == tonemap::ParameterId::CaptureFrames) continue;
    EXPECT_TRUE(covered.count(std::string(row.variable))) << row.variable;
    const Parsed p = parse({{std::string(row.variable), ""}});
    ASSERT_EQ(p.warnings.size(), 1u) << row.variable;
    EXPECT_NE(p.warnings[0].find(std::string(row.variable) + "='' is invalid (is empty"),
              std::string::npos)
        << p.warnings[0];
    EXPECT_EQ(describe(p.settings), kDefaults) << row.variable;
  }
}

// The operators' own parameters, one variable each (made from operators::operator_list()):
// a good value lands under its key, a bad one keeps the operator's default with one warning
// in the words of the others.
TEST(Settings, EveryOperatorParameterIsAVariable) {
  size_t count = 0;
  for (const tonemap::operators::OperatorInfo& info : tonemap::operators::operator_list()) {
    for (const tonemap::operators::OperatorParameter& p : info.parameters) {
      ++count;
      std::string variable = "HDRSHIM_";
      for (char c : p.key) variable += c == '-' ? '_' : static_cast<char>(std::toupper(c));
      // The bounds' upper end when it is in them and finite, else just inside the lower one.
      const double good = std::isfinite(p.bounds.hi) && !p.bounds.hi_open ? p.bounds.hi
                          : p.integer                                     ? p.bounds.lo + 1
                                                                          : p.bounds.lo + 0.5;
      const Parsed ok = parse({{variable, tonemap::shortest(good)}});
      EXPECT_TRUE(ok.warnings.empty()) << variable << ": " << ok.warnings[0];
      ASSERT_EQ(ok.settings.operator_values.count(std::string(p.key)), 1u) << variable;
      EXPECT_EQ(ok.settings.operator_values.at(std::string(p.key)), good) << variable;
      const std::string bad =
          std::isfinite(p.bounds.hi) ? tonemap::shortest(p.bounds.hi * 2 + 1) : "-1";
      for (const std::string& value : {bad, std::string("nan"), std::string("")}) {
        const Parsed refused = parse({{variable, value}});
        ASSERT_EQ(refused.warnings.size(), 1u) << variable << "=" << value;
        const std::string expected_end = "); using the default " + tonemap::shortest(p.fallback);
        EXPECT_EQ(
            refused.warnings[0].rfind(variable + "=" + tonemap::quoted(value) + " is invalid (", 0),
            0u)
            << refused.warnings[0];
        EXPECT_NE(refused.warnings[0].find(expected_end), std::string::npos) << refused.warnings[0];
        EXPECT_EQ(describe(refused.settings), kDefaults) << variable << "=" << value;
      }
      if (p.integer) {
        const Parsed fraction = parse({{variable, tonemap::shortest(p.bounds.lo + 1.5)}});
        ASSERT_EQ(fraction.warnings.size(), 1u) << variable;
        EXPECT_NE(fraction.warnings[0].find("(not an integer; expected an integer "),
                  std::string::npos)
            << fraction.warnings[0];
      }
    }
  }
  EXPECT_EQ(count, tonemap::operator_settings().size());
  EXPECT_GE(count, 10u);  // drago03, reinhard05, ward97, tumblin99, pattanaik00 have some
}

// A bad frame set falls back to the cheap choice, frame 0 alone, not to capturing every frame.
TEST(Settings, BadCaptureFramesCaptureFrameZeroAlone) {
  for (const std::string value :
       {"garbage", "5-2", "99999999999999999999", "", "1,,2", " 3", "all,1"}) {
    const Parsed p = parse({{"HDRSHIM_CAPTURE_FRAMES", value}});
    ASSERT_EQ(p.warnings.size(), 1u) << value;
    EXPECT_EQ(p.warnings[0], "HDRSHIM_CAPTURE_FRAMES=" + tonemap::quoted(value) + " is invalid (" +
                                 *tonemap::check(tonemap::ParameterId::CaptureFrames, value) +
                                 "); using 0 instead");
    EXPECT_TRUE(p.settings.capture_frames.contains(0)) << value;
    EXPECT_FALSE(p.settings.capture_frames.contains(1)) << value;
    EXPECT_FALSE(p.settings.capture_frames.contains(390)) << value;
  }
}

TEST(Settings, SeveralBadValuesWarnOnceEachAndKeepTheGoodOnes) {
  const Parsed p = parse({{"HDRSHIM_KEY", "abc"},
                          {"HDRSHIM_ZONES", "12"},
                          {"HDRSHIM_PHI", "4"},
                          {"HDRSHIM_PRECISION", "fp8"},
                          {"OTHER", "x"}});
  ASSERT_EQ(p.warnings.size(), 3u);
  EXPECT_EQ(p.warnings[0].rfind("HDRSHIM_KEY='abc' is invalid", 0), 0u) << p.warnings[0];
  EXPECT_EQ(p.warnings[1].rfind("HDRSHIM_ZONES='12' is invalid", 0), 0u) << p.warnings[1];
  EXPECT_EQ(p.warnings[2].rfind("HDRSHIM_PRECISION='fp8' is invalid", 0), 0u) << p.warnings[2];
  EXPECT_EQ(p.settings.params.phi, 4);
  EXPECT_EQ(p.settings.params.key, 0.18);
}

TEST(Settings, ExcludedNamesAreCutAsTheKernelCutsThem) {
  const Settings s =
      parse({{"HDRSHIM_EXCLUDE", "steam,a_very_long_program_name,Web Content"}}).settings;
  EXPECT_TRUE(hdrshim::excluded(s, "steam"));
  EXPECT_TRUE(hdrshim::excluded(s, "Web Content"));
  EXPECT_TRUE(hdrshim::excluded(s, "a_very_long_pro"));  // /proc/self/comm: 15 characters
  EXPECT_FALSE(hdrshim::excluded(s, "stea"));
  EXPECT_FALSE(hdrshim::excluded(Settings{}, "steam"));
}

// HDRSHIM_INPUT against what the program asked for: auto expands display values and leaves
// linear output linear; expand keeps the encoding auto decides; linear and srgb are fixed.
TEST(Settings, InputDecisionsFollowTheProgramUnderAutoAlone) {
  using hdrshim::decide_input;
  using hdrshim::InputDecision;
  using hdrshim::InputEncoding;
  EXPECT_EQ(decide_input(InputEncoding::Auto, true), (InputDecision{true, true}));
  EXPECT_EQ(decide_input(InputEncoding::Auto, false), (InputDecision{false, false}));
  EXPECT_EQ(decide_input(InputEncoding::Expand, true), (InputDecision{true, true}));
  EXPECT_EQ(decide_input(InputEncoding::Expand, false), (InputDecision{false, true}));
  EXPECT_EQ(decide_input(InputEncoding::Srgb, false), (InputDecision{true, false}));
  EXPECT_EQ(decide_input(InputEncoding::Linear, true), (InputDecision{false, false}));
}

// An expanded frame takes saturation 1 and gamut scale unless they were given; a frame of
// radiance keeps the table's defaults; a bad value is not "given".
TEST(Settings, ExpandedFramesHaveTheirOwnDefaultsUnlessGiven) {
  const hdrshim::InputDecision expanded{true, true}, linear{false, false};
  const Settings defaults = parse({}).settings;
  EXPECT_EQ(hdrshim::params_for(defaults, expanded).saturation, 1.0);
  EXPECT_EQ(hdrshim::params_for(defaults, expanded).gamut, tonemap::Gamut::Scale);
  EXPECT_EQ(hdrshim::params_for(defaults, linear).saturation, defaults.params.saturation);
  EXPECT_EQ(hdrshim::params_for(defaults, linear).gamut, tonemap::Gamut::Clip);
  const Settings given = parse({{"HDRSHIM_SATURATION", "0.6"}, {"HDRSHIM_GAMUT", "clip"}}).settings;
  EXPECT_EQ(hdrshim::params_for(given, expanded).saturation, 0.6);
  EXPECT_EQ(hdrshim::params_for(given, expanded).gamut, tonemap::Gamut::Clip);
  const Parsed bad = parse({{"HDRSHIM_SATURATION", "-1"}, {"HDRSHIM_GAMUT", "hue"}});
  EXPECT_EQ(bad.warnings.size(), 2u);
  EXPECT_EQ(hdrshim::params_for(bad.settings, expanded).saturation, 1.0);
  EXPECT_EQ(hdrshim::params_for(bad.settings, expanded).gamut, tonemap::Gamut::Scale);
}

}  // namespace
