#include "settings.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "tonemap/parameters.hpp"

namespace hdrshim {

namespace {

using tonemap::ParameterId;

// Reads one variable of the table into `settings` with `apply`. A value the table refuses
// leaves what `apply` would have set (the default) or, where the row has one, applies its
// fallback; either way one warning says so.
class Reader {
 public:
  Reader(const Environment& environment, std::vector<std::string>& warnings)
      : environment_(environment), warnings_(warnings) {}

  template <typename Apply>
  void read(ParameterId id, Apply&& apply) {
    const tonemap::Parameter& p = tonemap::parameter(id);
    read(p.variable, p.default_text, p.fallback, apply);
  }

  // An operator's own parameter (HDRSHIM_DRAGO03_BIAS), into `values` under its key.
  void read(const tonemap::OperatorSetting& setting, tonemap::operators::OperatorValues& values) {
    read(setting.variable, tonemap::default_text(setting), {}, [&](const std::string& v) {
      values[std::string(setting.parameter->key)] = tonemap::parse_operator_value(setting, v);
    });
  }

 private:
  template <typename Apply>
  void read(std::string_view variable, std::string_view default_text, std::string_view fallback,
            Apply&& apply) {
    const auto found = environment_.find(variable);
    if (found == environment_.end()) return;
    try {
      apply(found->second);
    } catch (const std::exception& e) {
      // ParameterError: a bad value. Anything else would be our bug: the program runs on all
      // the same, with the default, and the warning says what happened.
      std::string used = "the default " + std::string(default_text);
      if (!fallback.empty()) {
        apply(std::string(fallback));
        used = std::string(fallback) + " instead";
      }
      warnings_.push_back(std::string(variable) + "=" + tonemap::quoted(found->second) +
                          " is invalid (" + e.what() + "); using " + used);
    }
  }

  const Environment& environment_;
  std::vector<std::string>& warnings_;
};

LogLevel level_named(const std::string& level) {
  if (level == "off") return LogLevel::Off;
  if (level == "error") return LogLevel::Error;
  if (level == "info") return LogLevel::Info;
  if (level == "debug") return LogLevel::Debug;
  return LogLevel::Warn;
}

Fault fault_named(const std::string& fault) {
  if (fault == "private-context") return Fault::PrivateContext;
  if (fault == "framebuffer") return Fault::Framebuffer;
  if (fault == "pipeline") return Fault::Pipeline;
  if (fault == "present") return Fault::Present;
  if (fault == "operator") return Fault::Operator;
  return Fault::Off;
}

GammaRampMode gamma_ramp_named(const std::string& mode) {
  if (mode == "ignore") return GammaRampMode::Ignore;
  if (mode == "pass") return GammaRampMode::Pass;
  return GammaRampMode::Input;
}

InputEncoding input_named(const std::string& input) {
  if (input == "linear") return InputEncoding::Linear;
  if (input == "srgb") return InputEncoding::Srgb;
  if (input == "expand") return InputEncoding::Expand;
  return InputEncoding::Auto;
}

HudCorner corner_named(const std::string& corner) {
  if (corner == "top-right") return HudCorner::TopRight;
  if (corner == "bottom-left") return HudCorner::BottomLeft;
  if (corner == "bottom-right") return HudCorner::BottomRight;
  return HudCorner::TopLeft;
}

HudSettings hud_lines(HudSettings hud, const std::vector<std::string>& words) {
  auto named = [&](const char* word) {
    return std::find(words.begin(), words.end(), word) != words.end();
  };
  hud.operator_line = named("operator");
  hud.key = named("key");
  hud.zones = named("zones");
  hud.luminance = named("luminance");
  hud.plot = named("plot");
  hud.ms = named("ms");
  return hud;
}

}  // namespace

Settings parse_settings(const Environment& environment, std::vector<std::string>& warnings) {
  using Id = ParameterId;
  namespace tm = tonemap;
  Settings s;
  Reader r(environment, warnings);
  r.read(Id::Log, [&](const std::string& v) {
    const tm::LogSetting log = tm::parse_log(v);
    s.log_level = level_named(log.level);
    s.log_path = log.file;
  });
  r.read(Id::Enabled, [&](const std::string& v) { s.enabled = tm::parse_switch(Id::Enabled, v); });
  r.read(Id::Key, [&](const std::string& v) { s.params.key = tm::parse_number(Id::Key, v); });
  r.read(Id::Zones, [&](const std::string& v) { s.params.set_zones(v); });
  r.read(Id::ZoneTolerance, [&](const std::string& v) {
    s.params.zone_tolerance = tm::parse_number(Id::ZoneTolerance, v);
  });
  r.read(Id::Epsilon,
         [&](const std::string& v) { s.params.epsilon = tm::parse_number(Id::Epsilon, v); });
  r.read(Id::Phi, [&](const std::string& v) { s.params.phi = tm::parse_number(Id::Phi, v); });
  r.read(Id::Saturation, [&](const std::string& v) {
    s.params.saturation = tm::parse_number(Id::Saturation, v);
    s.saturation_given = true;
  });
  r.read(Id::MaxLift,
         [&](const std::string& v) { s.params.max_lift = tm::parse_number(Id::MaxLift, v); });
  r.read(Id::Gamut, [&](const std::string& v) {
    s.params.gamut = tm::parse_gamut(v);
    s.gamut_given = true;
  });
  r.read(Id::White, [&](const std::string& v) { s.params.white = tm::parse_white(v); });
  r.read(Id::TauUp,
         [&](const std::string& v) { s.adaptation.tau_up = tm::parse_number(Id::TauUp, v); });
  r.read(Id::TauDown,
         [&](const std::string& v) { s.adaptation.tau_down = tm::parse_number(Id::TauDown, v); });
  r.read(Id::DtMax,
         [&](const std::string& v) { s.adaptation.dt_max = tm::parse_number(Id::DtMax, v); });
  r.read(Id::Dt, [&](const std::string& v) { s.fixed_dt = tm::parse_number(Id::Dt, v); });
  r.read(Id::Precision, [&](const std::string& v) {
    s.precision = tm::parse_word(Id::Precision, v) == "fp32" ? tm::gpu::Precision::Fp32
                                                             : tm::gpu::Precision::Fp16;
  });
  r.read(Id::Blur, [&](const std::string& v) {
    s.blur = tm::gpu::blur_method_named(tm::parse_word(Id::Blur, v));
  });
  r.read(Id::Statistics, [&](const std::string& v) {
    s.statistics_samples = tm::gpu::statistics_sampling_named(tm::parse_word(Id::Statistics, v));
  });
  r.read(Id::Operator, [&](const std::string& v) {
    const std::string name = tm::parse_word(Id::Operator, v);
    s.operator_name = name == "reinhard" ? "" : name;
  });
  r.read(Id::Sampling, [&](const std::string& v) {
    s.sampling.strategy = tm::sampling::strategy_named(tm::parse_word(Id::Sampling, v));
  });
  r.read(Id::Samples,
         [&](const std::string& v) { s.sampling.samples = tm::parse_integer(Id::Samples, v); });
  r.read(Id::Segments,
         [&](const std::string& v) { s.segments = tm::parse_integer(Id::Segments, v); });
  r.read(Id::SampleRefresh, [&](const std::string& v) {
    s.sampling.refresh = tm::parse_number(Id::SampleRefresh, v);
  });
  for (const tm::OperatorSetting& setting : tm::operator_settings())
    r.read(setting, s.operator_values);
  r.read(Id::Input,
         [&](const std::string& v) { s.input = input_named(tm::parse_word(Id::Input, v)); });
  r.read(Id::InputScale,
         [&](const std::string& v) { s.input_scale = tm::parse_number(Id::InputScale, v); });
  r.read(Id::ExpandWhite,
         [&](const std::string& v) { s.expansion.white = tm::parse_number(Id::ExpandWhite, v); });
  r.read(Id::ExpandPeak,
         [&](const std::string& v) { s.expansion.peak = tm::parse_number(Id::ExpandPeak, v); });
  r.read(Id::ExpandLift,
         [&](const std::string& v) { s.expand_lift = tm::parse_number(Id::ExpandLift, v); });
  r.read(Id::GammaRamp, [&](const std::string& v) {
    s.gamma_ramp = gamma_ramp_named(tm::parse_word(Id::GammaRamp, v));
  });
  r.read(Id::ToggleKey,
         [&](const std::string& v) { s.toggle_key = tm::parse_text(Id::ToggleKey, v); });
  r.read(Id::CycleKey,
         [&](const std::string& v) { s.cycle_key = tm::parse_text(Id::CycleKey, v); });
  r.read(Id::Dither, [&](const std::string& v) { s.dither = tm::parse_switch(Id::Dither, v); });
  r.read(Id::CaptureDir,
         [&](const std::string& v) { s.capture_dir = tm::parse_text(Id::CaptureDir, v); });
  r.read(Id::CaptureFrames, [&](const std::string& v) { s.capture_frames = tm::parse_frames(v); });
  r.read(Id::Stats, [&](const std::string& v) { s.stats_path = tm::parse_text(Id::Stats, v); });
  r.read(Id::OsmesaFrame, [&](const std::string& v) {
    OsmesaTriggers t{false, false, false};
    for (const std::string& word : tm::parse_words(Id::OsmesaFrame, v)) {
      t.finish = t.finish || word == "finish";
      t.flush = t.flush || word == "flush";
      t.make_current = t.make_current || word == "makecurrent";
    }
    s.osmesa = t;
  });
  r.read(Id::Exclude, [&](const std::string& v) { s.exclude = tm::parse_names(Id::Exclude, v); });
  r.read(Id::MinSize, [&](const std::string& v) {
    const tm::FrameSize size = tm::parse_size(Id::MinSize, v);
    s.min_width = size.width;
    s.min_height = size.height;
  });
  r.read(Id::WindowTitle,
         [&](const std::string& v) { s.window_title = tm::parse_text(Id::WindowTitle, v); });
  r.read(Id::Fault,
         [&](const std::string& v) { s.fault = fault_named(tm::parse_word(Id::Fault, v)); });
  r.read(Id::Hud, [&](const std::string& v) { s.hud.on = tm::parse_switch(Id::Hud, v); });
  r.read(Id::HudPosition, [&](const std::string& v) {
    s.hud.corner = corner_named(tm::parse_word(Id::HudPosition, v));
  });
  r.read(Id::HudContents, [&](const std::string& v) {
    s.hud = hud_lines(s.hud, tm::parse_words(Id::HudContents, v));
  });
  r.read(Id::HudScale,
         [&](const std::string& v) { s.hud.scale = tm::parse_number(Id::HudScale, v); });
  r.read(Id::TextureDump,
         [&](const std::string& v) { s.texture_dump_dir = tm::parse_text(Id::TextureDump, v); });
  r.read(Id::TexturePack,
         [&](const std::string& v) { s.texture_pack_dir = tm::parse_text(Id::TexturePack, v); });
  r.read(Id::TextureStorage, [&](const std::string& v) {
    s.texture_storage_mutable = tm::parse_word(Id::TextureStorage, v) == "mutable";
  });
  return s;
}

InputDecision decide_input(InputEncoding input, bool display_values) {
  switch (input) {
    case InputEncoding::Linear:
      return {};
    case InputEncoding::Srgb:
      return {.srgb = true};
    case InputEncoding::Expand:
      return {.srgb = display_values, .expand = true};
    case InputEncoding::Auto:
      break;
  }
  return {.srgb = display_values, .expand = display_values};
}

tonemap::ToneMapParams params_for(const Settings& settings, const InputDecision& input) {
  tonemap::ToneMapParams params = settings.params;
  if (input.expand) {
    // Reinhard's 0.6 is for radiance; an 8-bit picture loses a third of its chroma to it, and
    // clipping a channel past 1 turns its hue (docs/shim.md "8-bit programs", measured).
    if (!settings.saturation_given) params.saturation = 1.0;
    if (!settings.gamut_given) params.gamut = tonemap::Gamut::Scale;
  }
  return params;
}

bool excluded(const Settings& settings, const std::string& program) {
  for (const std::string& name : settings.exclude) {
    if (program == name.substr(0, 15)) return true;
  }
  return false;
}

}  // namespace hdrshim
