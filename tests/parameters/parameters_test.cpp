// The parameter table and its grammar: what every front end accepts and refuses, and with
// which message. The expected values are written from the grammar's rules
// (docs/parameters.md), not taken from the parser's output.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "tonemap/adaptation.hpp"
#include "tonemap/parameters.hpp"

namespace {

using tonemap::check;
using tonemap::parameter;
using tonemap::ParameterError;
using Id = tonemap::ParameterId;
using Type = tonemap::ParameterType;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The message `check` gives for `text`, or "ok".
std::string verdict(Id id, const std::string& text) {
  const auto problem = check(id, text);
  return problem ? *problem : "ok";
}

TEST(ParameterTable, RowsAreInIdOrderWithDistinctNamesAndOptions) {
  std::set<std::string_view> names, variables, launcher, hdrtm;
  int index = 0;
  for (const tonemap::Parameter& p : tonemap::parameters()) {
    EXPECT_EQ(static_cast<int>(p.id), index++) << p.name;
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
    EXPECT_FALSE(p.default_text.empty()) << p.name;
    if (!p.variable.empty()) {
      EXPECT_TRUE(variables.insert(p.variable).second) << p.variable;
      EXPECT_EQ(p.variable.substr(0, 7), "HDRSHIM") << p.name;
    }
    if (!p.launcher.empty()) {
      EXPECT_FALSE(p.variable.empty()) << p.name << ": a launcher option sets a variable";
      EXPECT_TRUE(launcher.insert(p.launcher).second) << p.launcher;
      EXPECT_EQ(p.launcher.substr(0, 2), "--") << p.name;
    }
    if (!p.hdrtm.empty()) {
      EXPECT_TRUE(hdrtm.insert(p.hdrtm).second) << p.hdrtm;
      EXPECT_EQ(p.hdrtm.substr(0, 2), "--") << p.name;
    }
    if (!p.fallback.empty()) {
      EXPECT_EQ(verdict(p.id, std::string(p.fallback)), "ok") << p.name;
    }
    if (!p.words.empty()) {
      EXPECT_TRUE(p.type == Type::Word || p.type == Type::WordList) << p.name;
    }
  }
  EXPECT_EQ(&parameter(Id::TextureStorage), &tonemap::parameters().back());
  // Only the fault switch (for tests) has no launcher option among the shim's variables.
  for (const tonemap::Parameter& p : tonemap::parameters()) {
    if (!p.variable.empty() && p.launcher.empty()) {
      EXPECT_EQ(p.id, Id::Fault) << p.name;
    }
  }
}

// The defaults the table shows are those of the structs the values land in.
TEST(ParameterTable, DefaultsAreTheStructsDefaults) {
  const tonemap::ToneMapParams params;
  const tonemap::AdaptationParams adaptation;
  auto number = [](Id id) { return tonemap::parse_number(id, parameter(id).default_text); };
  EXPECT_EQ(number(Id::Key), params.key);
  EXPECT_EQ(number(Id::Phi), params.phi);
  EXPECT_EQ(number(Id::Epsilon), params.epsilon);
  EXPECT_EQ(number(Id::Saturation), params.saturation);
  EXPECT_EQ(number(Id::Delta), params.delta);
  EXPECT_EQ(number(Id::TauUp), adaptation.tau_up);
  EXPECT_EQ(number(Id::TauDown), adaptation.tau_down);
  EXPECT_EQ(number(Id::DtMax), adaptation.dt_max);
  EXPECT_EQ(parameter(Id::ZoneTolerance).default_text, "1/255");
  EXPECT_EQ(params.zone_tolerance, 1.0 / 255);
  const tonemap::ZoneCount zones = tonemap::parse_zones(parameter(Id::Zones).default_text);
  EXPECT_EQ(zones.zones, params.zones);
  EXPECT_EQ(zones.automatic, params.auto_zones);
  EXPECT_EQ(tonemap::parse_white(parameter(Id::White).default_text).mode, params.white.mode);
  EXPECT_EQ(number(Id::MaxLift), params.max_lift);
  EXPECT_EQ(tonemap::parse_gamut(std::string(parameter(Id::Gamut).default_text)), params.gamut);
}

TEST(ParameterGrammar, NumbersAreDecimalAndFinite) {
  struct Case {
    std::string text;
    double value;
  } accepted[] = {{"0.5", 0.5},  {"+0.5", 0.5}, {"5e-1", 0.5},      {".5", 0.5},     {"1.", 1.0},
                  {"2E1", 20.0}, {"007", 7.0},  {"5e-324", 5e-324}, {"1e300", 1e300}};
  for (const Case& c : accepted)
    EXPECT_EQ(tonemap::parse_number(Id::Key, c.text), c.value) << c.text;
  const std::string range = "; expected a number > 0";
  const std::pair<std::string, std::string> refused[] = {
      {"", "is empty"},
      {" 1", "contains white space"},
      {"1 ", "contains white space"},
      {"1\t", "contains white space"},
      {"1\n", "contains white space"},
      {"0x1p3", "not a number"},
      {"0x10", "not a number"},
      {"nan", "not a number"},
      {"NaN", "not a number"},
      {"-nan", "not a number"},
      {"Infinity", "not a number"},
      {"INF", "not a number"},
      {"inf", "must be finite"},
      {"infinity", "must be finite"},
      {"-inf", "must be finite"},
      {"1e999", "out of the range of a double"},
      {"-1e999", "out of the range of a double"},
      {"1e-999", "out of the range of a double"},
      {"1,5", "not a number"},
      {"1e", "not a number"},
      {"--1", "not a number"},
      {"+-1", "not a number"},
      {"abc", "not a number"},
      {"0", "out of range"},
      {"-0", "out of range"},
      {"-1", "out of range"},
  };
  for (const auto& [text, reason] : refused)
    EXPECT_EQ(verdict(Id::Key, text), reason + range) << text;
}

TEST(ParameterGrammar, BoundsAreThoseOfTheTable) {
  EXPECT_EQ(verdict(Id::Phi, "0"), "ok");
  EXPECT_EQ(verdict(Id::Phi, "64"), "ok");
  EXPECT_EQ(verdict(Id::Phi, "64.000001"), "out of range; expected a number in [0, 64]");
  EXPECT_EQ(verdict(Id::Phi, "-0.000001"), "out of range; expected a number in [0, 64]");
  // -0 is 0, sign and all (it would otherwise reach pow(x, -0) and 1 / x).
  EXPECT_FALSE(std::signbit(tonemap::parse_number(Id::Phi, "-0")));
  EXPECT_EQ(verdict(Id::Saturation, "4"), "ok");
  EXPECT_EQ(verdict(Id::Saturation, "2"), "ok");
  EXPECT_EQ(verdict(Id::Saturation, "4.5"), "out of range; expected a number in [0, 4]");
  EXPECT_EQ(verdict(Id::ZoneTolerance, "1"), "ok");
  EXPECT_EQ(verdict(Id::ZoneTolerance, "0"), "out of range; expected a number in (0, 1]");
  EXPECT_EQ(verdict(Id::ZoneTolerance, "1.5"), "out of range; expected a number in (0, 1]");
  EXPECT_EQ(verdict(Id::Epsilon, "inf"), "must be finite; expected a number > 0");
  EXPECT_EQ(verdict(Id::Delta, "1e-300"), "ok");
  // Seconds: tau 0 adapts at once; dt_max admits inf, dt and tau do not.
  EXPECT_EQ(verdict(Id::TauUp, "0"), "ok");
  EXPECT_EQ(verdict(Id::TauDown, "-1"), "out of range; expected seconds >= 0");
  EXPECT_EQ(verdict(Id::TauUp, "inf"), "must be finite; expected seconds >= 0");
  EXPECT_EQ(tonemap::parse_number(Id::DtMax, "inf"), kInf);
  EXPECT_EQ(tonemap::parse_number(Id::DtMax, "+infinity"), kInf);
  EXPECT_EQ(verdict(Id::DtMax, "0"), "out of range; expected seconds > 0, or inf");
  EXPECT_EQ(verdict(Id::DtMax, "-inf"), "must be finite; expected seconds > 0, or inf");
  EXPECT_EQ(verdict(Id::Dt, "inf"), "must be finite; expected seconds >= 0");
  EXPECT_EQ(verdict(Id::Dt, "0"), "ok");
}

TEST(ParameterGrammar, ZonesAreAnIntegerOrAuto) {
  const tonemap::ZoneCount automatic = tonemap::parse_zones("auto");
  EXPECT_TRUE(automatic.automatic);
  EXPECT_EQ(automatic.zones, tonemap::kMaxZones);
  EXPECT_EQ(tonemap::parse_zones("3").zones, 3);
  EXPECT_EQ(tonemap::parse_zones("+3").zones, 3);
  EXPECT_EQ(tonemap::parse_zones("03").zones, 3);
  EXPECT_FALSE(tonemap::parse_zones("8").automatic);
  const std::string range = "; expected 0..8 or auto";
  const std::pair<std::string, std::string> refused[] = {
      {"", "is empty"},
      {" 3", "contains white space"},
      {"3 ", "contains white space"},
      {"3.0", "not an integer"},
      {"1e0", "not an integer"},
      {"9", "out of range"},
      {"-1", "out of range"},
      {"-0.5", "not an integer"},
      {"99999999999999999999", "out of range"},
      {"-99999999999999999999", "out of range"},
      {"AUTO", "not a number"},
      {"auto8", "not a number"},
      {"0x3", "not a number"},
      {"nan", "not a number"},
  };
  for (const auto& [text, reason] : refused)
    EXPECT_EQ(verdict(Id::Zones, text), reason + range) << text;
}

// HDRSHIM_SAMPLES and HDRSHIM_SEGMENTS: decimal integers in the ranges of
// sampling::SamplingParams and ToneCurve, as hdrtm's --samples and --segments take them.
TEST(ParameterGrammar, IntegersAreDecimalWithinTheirRange) {
  EXPECT_EQ(tonemap::parse_integer(Id::Samples, "256"), 256);
  EXPECT_EQ(tonemap::parse_integer(Id::Samples, "+65536"), 65536);
  EXPECT_EQ(tonemap::parse_integer(Id::Segments, "1"), 1);
  EXPECT_EQ(tonemap::parse_integer(Id::Segments, "4096"), 4096);
  const std::string samples = "; expected an integer from 256 to 65536";
  EXPECT_EQ(verdict(Id::Samples, "255"), "out of range" + samples);
  EXPECT_EQ(verdict(Id::Samples, "65537"), "out of range" + samples);
  EXPECT_EQ(verdict(Id::Samples, "1e4"), "not an integer" + samples);
  EXPECT_EQ(verdict(Id::Samples, "16384.0"), "not an integer" + samples);
  EXPECT_EQ(verdict(Id::Samples, "many"), "not a number" + samples);
  EXPECT_EQ(verdict(Id::Samples, ""), "is empty" + samples);
  EXPECT_EQ(verdict(Id::Segments, "0"), "out of range; expected an integer from 1 to 4096");
  EXPECT_EQ(tonemap::range_text(parameter(Id::Samples)), "256..65536");
  EXPECT_EQ(tonemap::check_integer(Id::Segments, 4096), std::nullopt);
  EXPECT_EQ(tonemap::check_integer(Id::Segments, 4097),
            "out of range; expected an integer from 1 to 4096");
  EXPECT_THROW(tonemap::parse_integer(Id::Key, "1"), std::logic_error);
}

// HDRSHIM_OPERATOR's words are "reinhard" and the operators' list, in its order; the operators'
// own parameters are named from their keys.
TEST(ParameterTable, OperatorWordsAndSettingsAreTheOperatorsList) {
  EXPECT_EQ(parameter(Id::Operator).words, tonemap::operator_words());
  EXPECT_EQ(tonemap::operator_words().rfind("reinhard reinhard02 drago03", 0), 0u);
  EXPECT_EQ(verdict(Id::Sampling, "exact"),
            "not one of the choices; expected halton, "
            "downsample or random");
  size_t count = 0;
  std::set<std::string> table_names;
  for (const tonemap::Parameter& p : tonemap::parameters()) table_names.insert(std::string(p.name));
  for (const tonemap::operators::OperatorInfo& info : tonemap::operators::operator_list()) {
    for (const tonemap::operators::OperatorParameter& p : info.parameters) {
      const tonemap::OperatorSetting& s = tonemap::operator_settings()[count++];
      EXPECT_EQ(s.parameter, &p);
      EXPECT_EQ(s.op, &info);
      EXPECT_EQ(s.option, "--" + std::string(p.key));
      EXPECT_EQ(s.name.find('-'), std::string::npos) << s.name;
      EXPECT_EQ(s.variable.substr(0, 8), "HDRSHIM_");
      EXPECT_FALSE(table_names.count(s.name)) << s.name << " is a row of the table too";
      EXPECT_EQ(tonemap::operator_setting_named(s.name), &s);
      EXPECT_EQ(tonemap::operator_setting_named(p.key), &s);
    }
  }
  EXPECT_EQ(count, tonemap::operator_settings().size());
  const tonemap::OperatorSetting* bias = tonemap::operator_setting_named("drago03_bias");
  ASSERT_NE(bias, nullptr);
  EXPECT_EQ(bias->variable, "HDRSHIM_DRAGO03_BIAS");
  EXPECT_EQ(bias->option, "--drago03-bias");
  EXPECT_EQ(tonemap::parse_operator_value(*bias, "0.5"), 0.5);
  EXPECT_EQ(tonemap::check_operator_value(*bias, 1.5),
            "out of range; expected a number in [0.5, 1]");
  EXPECT_EQ(tonemap::range_text(*bias), "[0.5, 1]");
  EXPECT_EQ(tonemap::default_text(*bias), "0.85");
  const tonemap::OperatorSetting* bins = tonemap::operator_setting_named("ward97_bins");
  ASSERT_NE(bins, nullptr);
  EXPECT_THROW(tonemap::parse_operator_value(*bins, "50.5"), ParameterError);
  EXPECT_EQ(tonemap::check_operator_value(*bins, 50.5),
            "not an integer; expected an integer in [2, 100000]");
  EXPECT_EQ(tonemap::operator_setting_named("drago03"), nullptr);
}

TEST(ParameterGrammar, WhiteIsInfMaxOrPositive) {
  EXPECT_EQ(tonemap::parse_white("inf").mode, tonemap::White::Mode::Infinite);
  EXPECT_EQ(tonemap::parse_white("infinity").mode, tonemap::White::Mode::Infinite);
  EXPECT_EQ(tonemap::parse_white("max").mode, tonemap::White::Mode::Max);
  const tonemap::White w = tonemap::parse_white("2.5");
  EXPECT_EQ(w.mode, tonemap::White::Mode::Value);
  EXPECT_EQ(w.value, 2.5);
  const std::string range = "; expected inf, max or a number > 0";
  const std::pair<std::string, std::string> refused[] = {
      {"", "is empty"},
      {"0", "out of range"},
      {"-1", "out of range"},
      {"nan", "not a number"},
      {"Max", "not a number"},
      {"-inf", "must be finite"},
      {"1e999", "out of the range of a double"},
      {" max", "contains white space"},
  };
  for (const auto& [text, reason] : refused)
    EXPECT_EQ(verdict(Id::White, text), reason + range) << text;
}

TEST(ParameterGrammar, WordsAndSwitches) {
  EXPECT_EQ(tonemap::parse_word(Id::Precision, "fp32"), "fp32");
  EXPECT_EQ(verdict(Id::Precision, "fp8"), "not one of the choices; expected fp16 or fp32");
  EXPECT_EQ(verdict(Id::Precision, "FP16"), "not one of the choices; expected fp16 or fp32");
  EXPECT_EQ(verdict(Id::Precision, " fp16"), "contains white space; expected fp16 or fp32");
  EXPECT_EQ(verdict(Id::Precision, ""), "is empty; expected fp16 or fp32");
  EXPECT_EQ(verdict(Id::Input, "rgb"),
            "not one of the choices; expected auto, linear, srgb or expand");
  EXPECT_EQ(verdict(Id::Fault, "none"), "ok");
  for (const char* on : {"1", "on", "yes", "true"})
    EXPECT_TRUE(tonemap::parse_switch(Id::Dither, on));
  for (const char* off : {"0", "off", "no", "false"})
    EXPECT_FALSE(tonemap::parse_switch(Id::Enabled, off));
  const std::string range = "; expected 0 or 1 (or off/on, no/yes, false/true)";
  EXPECT_EQ(verdict(Id::Dither, "2"), "not a switch" + range);
  EXPECT_EQ(verdict(Id::Dither, "1 "), "contains white space" + range);
  EXPECT_EQ(verdict(Id::Enabled, ""), "is empty" + range);
  // A parser of another type is a programming error, not a bad value.
  EXPECT_THROW(tonemap::parse_number(Id::Precision, "1"), std::logic_error);
}

TEST(ParameterGrammar, ListsHaveNoEmptyItems) {
  const auto words = tonemap::parse_words(Id::OsmesaFrame, "flush,makecurrent");
  EXPECT_EQ(words, (std::vector<std::string>{"flush", "makecurrent"}));
  const std::string range = "; expected a comma-separated list of finish, flush and makecurrent";
  EXPECT_EQ(verdict(Id::OsmesaFrame, ""), "is empty" + range);
  EXPECT_EQ(verdict(Id::OsmesaFrame, "finish,"), "has an empty item" + range);
  EXPECT_EQ(verdict(Id::OsmesaFrame, ",finish"), "has an empty item" + range);
  EXPECT_EQ(verdict(Id::OsmesaFrame, "finish,swap"), "'swap' is not one of the choices" + range);
  EXPECT_EQ(verdict(Id::OsmesaFrame, "finish, flush"),
            "' flush' has white space around it" + range);
  const auto names = tonemap::parse_names(Id::Exclude, "steam,Web Content");
  EXPECT_EQ(names, (std::vector<std::string>{"steam", "Web Content"}));
  EXPECT_EQ(verdict(Id::Exclude, "a,,b"),
            "has an empty item; expected program names, comma-separated");
  EXPECT_EQ(verdict(Id::Exclude, "a, b"),
            "' b' has white space around it; expected program names, comma-separated");
}

TEST(ParameterGrammar, TextSizeAndLog) {
  EXPECT_EQ(tonemap::parse_text(Id::WindowTitle, " Quake *"), " Quake *");
  EXPECT_EQ(verdict(Id::CaptureDir, ""), "is empty; expected a folder (created)");
  const tonemap::FrameSize size = tonemap::parse_size(Id::MinSize, "640x480");
  EXPECT_EQ(size.width, 640);
  EXPECT_EQ(size.height, 480);
  EXPECT_EQ(verdict(Id::MinSize, "0x65536"), "ok");
  const std::string range = "; expected WxH with sides from 0 to 65536";
  for (const char* bad : {"64", "64x", "x64", "64x64x", "+64x64", "64X64", "-1x5", "6.4x5"})
    EXPECT_EQ(verdict(Id::MinSize, bad), "not WxH" + range) << bad;
  EXPECT_EQ(verdict(Id::MinSize, " 64x64"), "contains white space" + range);
  EXPECT_EQ(verdict(Id::MinSize, "65537x1"), "a side out of range" + range);
  EXPECT_EQ(verdict(Id::MinSize, "99999999999x1"), "a side out of range" + range);
  const tonemap::LogSetting log = tonemap::parse_log("warning:/tmp/shim.log");
  EXPECT_EQ(log.level, "warn");
  EXPECT_EQ(log.file, "/tmp/shim.log");
  EXPECT_EQ(tonemap::parse_log("none").level, "off");
  const std::string levels =
      "; expected off, error, warn, info or debug, optionally followed by :FILE";
  EXPECT_EQ(verdict(Id::Log, "loud"), "'loud' is not a level" + levels);
  EXPECT_EQ(verdict(Id::Log, "debug:"), "has no file after ':'" + levels);
  EXPECT_EQ(verdict(Id::Log, ""), "is empty" + levels);
}

TEST(FrameSet, RangesOpenAndClosed) {
  const tonemap::FrameSet set = tonemap::FrameSet::parse("0,5,10-20,100-");
  for (long long f : {0LL, 5LL, 10LL, 15LL, 20LL, 100LL, 1LL << 40})
    EXPECT_TRUE(set.contains(f)) << f;
  for (long long f : {1LL, 4LL, 6LL, 9LL, 21LL, 99LL}) EXPECT_FALSE(set.contains(f)) << f;
  EXPECT_TRUE(tonemap::FrameSet::parse("all").contains(123456789));
  EXPECT_TRUE(tonemap::FrameSet::all().contains(0));
  const tonemap::FrameSet single = tonemap::FrameSet::parse("0-0");
  EXPECT_TRUE(single.contains(0));
  EXPECT_FALSE(single.contains(1));
  const tonemap::FrameSet largest = tonemap::FrameSet::parse("9223372036854775807");
  EXPECT_TRUE(largest.contains(std::numeric_limits<long long>::max()));
  EXPECT_FALSE(largest.contains(0));
}

TEST(FrameSet, BadTextIsRefusedWithTheReason) {
  const std::string range = "; expected frame numbers and ranges like 0,5,10-20,100-, or all";
  const std::pair<std::string, std::string> refused[] = {
      {"", "is empty"},
      {"garbage", "'garbage' is not a frame number"},
      {"5-2", "the range '5-2' ends before it starts"},
      {"99999999999999999999", "frame '99999999999999999999' is too large"},
      {"9223372036854775808", "frame '9223372036854775808' is too large"},
      {"0-99999999999999999999", "frame '99999999999999999999' is too large"},
      {"1,,3", "has an empty item"},
      {"1,", "has an empty item"},
      {",1", "has an empty item"},
      {"-5", "'' is not a frame number"},
      {"+3", "'+3' is not a frame number"},
      {"3--5", "'-5' is not a frame number"},
      {"1.5", "'1.5' is not a frame number"},
      {" 3", "contains white space"},
      {"1, 3", "contains white space"},
      {"ALL", "'ALL' is not a frame number"},
  };
  for (const auto& [text, reason] : refused) {
    EXPECT_EQ(verdict(Id::CaptureFrames, text), reason + range) << text;
    EXPECT_THROW(tonemap::FrameSet::parse(text), ParameterError) << text;
  }
}

// Values given as numbers (the tm* setters, the structs' validate()) meet the same ranges.
TEST(ParameterValues, CheckedAgainstTheSameRanges) {
  EXPECT_EQ(tonemap::check_number(Id::Key, NAN), "not a number; expected a number > 0");
  EXPECT_EQ(tonemap::check_number(Id::Key, kInf), "must be finite; expected a number > 0");
  EXPECT_FALSE(tonemap::check_number(Id::Key, 5e-324));
  EXPECT_FALSE(tonemap::check_number(Id::DtMax, kInf));
  EXPECT_EQ(tonemap::check_number(Id::Saturation, 4.0000001),
            "out of range; expected a number in [0, 4]");
  EXPECT_FALSE(tonemap::check_zones(0, false));
  EXPECT_FALSE(tonemap::check_zones(8, true));
  EXPECT_EQ(tonemap::check_zones(0, true), "out of range; expected 0..8 or auto");
  EXPECT_EQ(tonemap::check_zones(9, false), "out of range; expected 0..8 or auto");
  EXPECT_EQ(tonemap::check_white({tonemap::White::Mode::Value, kInf}),
            "must be finite; expected inf, max or a number > 0");
  tonemap::ToneMapParams p;
  p.saturation = 5;
  try {
    p.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "saturation: out of range; expected a number in [0, 4]");
  }
  tonemap::AdaptationParams a;
  a.dt_max = 0;
  try {
    a.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "dt_max: out of range; expected seconds > 0, or inf");
  }
}

TEST(ParameterText, RangesAndQuotes) {
  EXPECT_EQ(tonemap::range_text(parameter(Id::Key)), "> 0");
  EXPECT_EQ(tonemap::range_text(parameter(Id::TauUp)), "≥ 0");
  EXPECT_EQ(tonemap::range_text(parameter(Id::DtMax)), "> 0, or inf");
  EXPECT_EQ(tonemap::range_text(parameter(Id::Phi)), "[0, 64]");
  EXPECT_EQ(tonemap::range_text(parameter(Id::ZoneTolerance)), "(0, 1]");
  EXPECT_EQ(tonemap::range_text(parameter(Id::Zones)), "0..8, auto");
  EXPECT_EQ(tonemap::range_text(parameter(Id::Blur)), "exact, pyramid, multiscale");
  EXPECT_EQ(tonemap::hdrtm_default(parameter(Id::Dt)), "1/30");
  EXPECT_EQ(tonemap::hdrtm_default(parameter(Id::Key)), "0.18");
  EXPECT_EQ(tonemap::quoted("a\x01\xff"), "'a\\x01\\xff'");
  EXPECT_EQ(tonemap::quoted(std::string(100, 'x')), "'" + std::string(80, 'x') + "...'");
}

}  // namespace
