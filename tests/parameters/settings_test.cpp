// The shim's settings parsed from an environment given as a map (no process environment):
// every variable with good values, and bad values that keep the default with one warning
// naming the variable.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "settings.hpp"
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
      << s.statistics_samples << ' ' << static_cast<int>(s.input) << ' ' << s.input_scale << ' '
      << static_cast<int>(s.gamma_ramp) << ' ' << s.toggle_key << '|' << s.cycle_key << ' '
      << s.dither << ' ' << s.capture_dir << '|' << s.capture_frames.contains(0)
      << s.capture_frames.contains(1) << s.capture_frames.contains(1LL << 50) << ' ' << s.stats_path
      << '|' << s.osmesa.finish << s.osmesa.flush << s.osmesa.make_current << ' '
      << static_cast<int>(s.fault) << ' ';
  for (const std::string& e : s.exclude) out << e << ',';
  out << ' ' << s.min_width << 'x' << s.min_height << ' ' << s.window_title << '|'
      << static_cast<int>(s.log_level) << ' ' << s.log_path << ' ' << s.hud.on
      << static_cast<int>(s.hud.corner) << s.hud.operator_line << s.hud.key << s.hud.zones
      << s.hud.luminance << s.hud.plot << s.hud.ms << ' ' << s.hud.scale;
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
      {"HDRSHIM_INPUT", "srgb", [](S s) { return s.input == hdrshim::InputEncoding::Srgb; }},
      {"HDRSHIM_INPUT", "linear", [](S s) { return s.input == hdrshim::InputEncoding::Linear; }},
      {"HDRSHIM_INPUT_SCALE", "250", [](S s) { return s.input_scale == 250; }},
      {"HDRSHIM_GAMMA_RAMP", "ignore",
       [](S s) { return s.gamma_ramp == hdrshim::GammaRampMode::Ignore; }},
      {"HDRSHIM_GAMMA_RAMP", "pass",
       [](S s) { return s.gamma_ramp == hdrshim::GammaRampMode::Pass; }},
      {"HDRSHIM_TOGGLE_KEY", "F10", [](S s) { return s.toggle_key == "F10"; }},
      {"HDRSHIM_CYCLE_KEY", "none", [](S s) { return s.cycle_key == "none"; }},
      {"HDRSHIM_DITHER", "0", [](S s) { return !s.dither; }},
      {"HDRSHIM_CAPTURE_DIR", "/tmp/c d", [](S s) { return s.capture_dir == "/tmp/c d"; }},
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
      {"HDRSHIM_GAMMA_RAMP", "screen"},
      {"HDRSHIM_TOGGLE_KEY", ""},
      {"HDRSHIM_CYCLE_KEY", ""},
      {"HDRSHIM_HUD", "yes please"},
      {"HDRSHIM_HUD_POSITION", "centre"},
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

}  // namespace
