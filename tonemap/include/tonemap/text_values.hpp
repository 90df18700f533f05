// How every front end (the shim's variables, the launcher, hdrtm) reads a value from text, so
// that one spelling means the same everywhere: the grammar of numbers, integers and sizes, and
// the messages for what is wrong. docs/parameters.md states the rules.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace tonemap {

// A value that does not parse or is out of range. The message says what is wrong and what is
// expected ("must be finite; expected a number > 0"); it names neither the parameter nor the
// value, which each front end names its own way.
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// An interval of the real line; hi = +inf with !hi_open admits infinity itself ("inf").
struct Bounds {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;

  bool contains(double value) const;
  // "> 0", ">= 0", "> 0, or inf", "in [0, 64]", "in (0, 1]".
  std::string text() const;
};

// A decimal number (std::from_chars, so the locale plays no part): an optional sign, digits
// with an optional fraction and exponent; "inf" or "infinity" where `bounds` admit it. Spaces,
// hex, "nan" and values beyond a double are refused. -0 reads as 0. `expected` ends the
// message: "a number > 0".
double parse_number(std::string_view text, const Bounds& bounds, const std::string& expected);

// The reason `value` is outside `bounds` ("must be finite", "out of range"), or "" when inside.
std::string number_problem(double value, const Bounds& bounds);

// A decimal integer: an optional sign and digits, nothing else ("3.0" is not an integer).
long long parse_integer(std::string_view text, long long lo, long long hi,
                        const std::string& expected);

struct FrameSize {
  int width = 0, height = 0;
};

// "WxH", two decimal integers (digits only) from lo to hi.
FrameSize parse_frame_size(std::string_view text, int lo, int hi);

// A number as ranges and defaults show it ("%g": 64, 0.05, 1e-05).
std::string shortest(double value);

// The value as messages show it: in single quotes, bytes outside printable ASCII as \xNN,
// cut after 80 bytes.
std::string quoted(std::string_view text);

}  // namespace tonemap
