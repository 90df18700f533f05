// Every parameter of the tone mapper and of the shim in one table: its name, HDRSHIM_
// variable, launcher option, hdrtm option, tm* setter, type, range, default and one line of
// documentation. The shim's settings, the launcher, hdrtm and the tm* API all read values
// through it, so a value is accepted by all of them or refused by all with the same message.
// docs/parameters.md is the table as `hdrtm parameters --markdown` prints it.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tonemap/frame_set.hpp"
#include "tonemap/operators.hpp"
#include "tonemap/params.hpp"
#include "tonemap/text_values.hpp"

namespace tonemap {

enum class ParameterId {
  Key,
  Zones,
  ZoneTolerance,
  Phi,
  Epsilon,
  Saturation,
  Gamut,
  MaxLift,
  White,
  Delta,
  TauUp,
  TauDown,
  DtMax,
  Dt,
  Precision,
  Blur,
  Statistics,
  Operator,
  Sampling,
  Samples,
  Segments,
  SampleRefresh,
  Enabled,
  Input,
  InputScale,
  ExpandWhite,
  ExpandPeak,
  ExpandLift,
  GammaRamp,
  ToggleKey,
  CycleKey,
  Dither,
  CaptureDir,
  CaptureFrames,
  Stats,
  Log,
  Exclude,
  MinSize,
  WindowTitle,
  OsmesaFrame,
  Fault,
  Hud,
  HudPosition,
  HudContents,
  HudScale,
  TextureDump,
  TexturePack,
  TextureStorage,
};

enum class ParameterType {
  Number,    // a real number within `bounds`
  Integer,   // a decimal integer within `bounds`
  Seconds,   // the same, in seconds
  Zones,     // 0..8 or auto
  White,     // inf, max or a number > 0
  Word,      // one of `words`
  WordList,  // comma-separated `words`, at least one
  Switch,    // 0 or 1 (also off/on, no/yes, false/true)
  Text,      // any non-empty text (a path, a pattern)
  NameList,  // comma-separated names, at least one
  Frames,    // a FrameSet
  Size,      // WxH with sides within `bounds`
  Log,       // a level, optionally :FILE
};

struct Parameter {
  ParameterId id{};
  std::string_view name{};      // snake_case, as JSON reports name it
  std::string_view variable{};  // "HDRSHIM_KEY", or "" when the shim has none
  std::string_view launcher{};  // the launcher's option, or ""
  // When not "": the launcher's option is a flag that sets the variable to this value.
  std::string_view launcher_flag_value{};
  std::string_view hdrtm{};   // hdrtm's option (map, and bench/report/accuracy where they take it)
  std::string_view setter{};  // the tm* C function, or ""
  ParameterType type{};
  Bounds bounds{};           // Number, Seconds, Zones (the count), Size (each side)
  std::string_view words{};  // Word, WordList: separated by spaces
  std::string_view what{};   // Text, NameList: what the value is, "a folder"
  std::string_view default_text{};
  std::string_view hdrtm_default{};  // hdrtm's default where it differs, else ""
  // A bad HDRSHIM_ variable falls back to this value (it must parse), where not the default.
  std::string_view fallback{};
  std::string_view doc{};
};

std::span<const Parameter> parameters();
const Parameter& parameter(ParameterId id);

std::string_view type_name(ParameterType type);
// What a value must be, as messages end: "a number > 0", "0..8 or auto", "fp16 or fp32".
std::string expected(const Parameter& p);
// The range column of the docs: "> 0", "[0, 64]", "0..8, auto", "fp16, fp32".
std::string range_text(const Parameter& p);
std::string_view hdrtm_default(const Parameter& p);

// Whether `text` is a valid value of `id`: nothing, or the message ParameterError would carry.
std::optional<std::string> check(ParameterId id, std::string_view text);

// The parsers, one per type; each throws ParameterError for a value `check` refuses.
double parse_number(ParameterId id, std::string_view text);  // Number, Seconds
int parse_integer(ParameterId id, std::string_view text);    // Integer
struct ZoneCount {
  int zones = 0;
  bool automatic = false;  // "auto": zones = kMaxZones
};
ZoneCount parse_zones(std::string_view text);
White parse_white(std::string_view text);
std::string parse_word(ParameterId id, std::string_view text);                // Word
std::vector<std::string> parse_words(ParameterId id, std::string_view text);  // WordList
bool parse_switch(ParameterId id, std::string_view text);
std::string parse_text(ParameterId id, std::string_view text);                // Text
std::vector<std::string> parse_names(ParameterId id, std::string_view text);  // NameList
FrameSet parse_frames(std::string_view text);
FrameSize parse_size(ParameterId id, std::string_view text);
struct LogSetting {
  std::string level;  // off, error, warn, info, debug ("none" and "warning" read as off, warn)
  std::string file;   // "" for stderr
};
LogSetting parse_log(std::string_view text);

// The ranges of values given as numbers (tm* setters, ToneMapParams::validate()): nothing,
// or the message, as for text.
std::optional<std::string> check_number(ParameterId id, double value);
std::optional<std::string> check_zones(int zones, bool automatic);
std::optional<std::string> check_white(const White& white);
std::optional<std::string> check_integer(ParameterId id, long long value);

// The global operators' own parameters (operators::operator_list(), "drago03-bias") as the
// front ends name them, made from the operators' list rather than written out a second time:
// the shim's variable HDRSHIM_DRAGO03_BIAS, the config files' key drago03_bias, the
// launcher's and hdrtm's option --drago03-bias, the setter tmSetOperatorParameter.
struct OperatorSetting {
  const operators::OperatorInfo* op = nullptr;
  const operators::OperatorParameter* parameter = nullptr;
  std::string name;      // "drago03_bias"
  std::string variable;  // "HDRSHIM_DRAGO03_BIAS"
  std::string option;    // "--drago03-bias"
};
// Every operator's parameters, in operator_list()'s order.
std::span<const OperatorSetting> operator_settings();
// The setting of that config name ("drago03_bias") or key ("drago03-bias"); nullptr if none.
const OperatorSetting* operator_setting_named(std::string_view name_or_key);
// "an integer in [1, 10]", "a number > 0".
std::string expected(const OperatorSetting& s);
// "[1, 10]", "> 0", as range_text.
std::string range_text(const OperatorSetting& s);
// The default as the docs show it ("0.85").
std::string default_text(const OperatorSetting& s);
// The value of `text`; throws ParameterError (what is wrong; expected ...) as the table's
// parsers do.
double parse_operator_value(const OperatorSetting& s, std::string_view text);
// The same for a value given as a number (tmSetOperatorParameter): nothing, or the message.
std::optional<std::string> check_operator_value(const OperatorSetting& s, double value);
// Of `all` (values given for any operator, by key), those that are parameters of the
// operator `name` (which operators::make_operator takes); throws ParameterError for no such
// operator.
operators::OperatorValues operator_values_for(std::string_view name,
                                              const operators::OperatorValues& all);
// The words of HDRSHIM_OPERATOR: "reinhard" (Reinhard's operator as before) and every name of
// operator_list(), separated by spaces.
std::string operator_words();

}  // namespace tonemap
