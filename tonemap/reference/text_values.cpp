#include "tonemap/text_values.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace tonemap {

namespace {

[[noreturn]] void fail(const std::string& reason, const std::string& expected) {
  throw ParameterError(reason + "; expected " + expected);
}

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

bool all_digits(std::string_view text) {
  for (char c : text) {
    if (!is_digit(c)) return false;
  }
  return !text.empty();
}

// An empty value, or one with spaces around or inside it, is refused before it is read: an
// environment variable keeps the spaces a shell's quotes put in, a command-line word rarely.
void refuse_blank(std::string_view text, const std::string& expected) {
  if (text.empty()) fail("is empty", expected);
  for (char c : text) {
    if (c == ' ' || (c >= '\t' && c <= '\r')) fail("contains white space", expected);
  }
}

}  // namespace

std::string shortest(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

bool Bounds::contains(double value) const {
  return (lo_open ? value > lo : value >= lo) && (hi_open ? value < hi : value <= hi);
}

std::string Bounds::text() const {
  if (std::isinf(hi)) return (lo_open ? "> " : ">= ") + shortest(lo) + (hi_open ? "" : ", or inf");
  return std::string("in ") + (lo_open ? "(" : "[") + shortest(lo) + ", " + shortest(hi) +
         (hi_open ? ")" : "]");
}

std::string number_problem(double value, const Bounds& bounds) {
  if (std::isnan(value)) return "not a number";
  const bool infinity_allowed = std::isinf(bounds.hi) && !bounds.hi_open;
  if (std::isinf(value) && !(value > 0 && infinity_allowed)) return "must be finite";
  if (!bounds.contains(value)) return "out of range";
  return "";
}

double parse_number(std::string_view text, const Bounds& bounds, const std::string& expected) {
  refuse_blank(text, expected);
  std::string_view body = text;
  const bool negative = body[0] == '-';
  if (body[0] == '+' || body[0] == '-') body.remove_prefix(1);
  double value = 0;
  if (body == "inf" || body == "infinity") {
    value = std::numeric_limits<double>::infinity();
  } else {
    // from_chars alone would take "nan", "INF" and a second sign.
    if (body.empty() || !(is_digit(body[0]) || body[0] == '.')) fail("not a number", expected);
    const auto [end, error] = std::from_chars(body.data(), body.data() + body.size(), value);
    if (error == std::errc::result_out_of_range) fail("out of the range of a double", expected);
    if (error != std::errc() || end != body.data() + body.size()) fail("not a number", expected);
  }
  if (negative) value = -value;
  if (value == 0) value = 0;  // -0 is 0: a sign that would reach 1 / x or pow(x, -y)
  const std::string problem = number_problem(value, bounds);
  if (!problem.empty()) fail(problem, expected);
  return value;
}

long long parse_integer(std::string_view text, long long lo, long long hi,
                        const std::string& expected) {
  refuse_blank(text, expected);
  std::string_view body = text;
  if (body[0] == '+') body.remove_prefix(1);
  std::string_view digits = body;
  if (!digits.empty() && digits[0] == '-') digits.remove_prefix(1);
  if (!all_digits(digits)) {
    // "3.0" or "1e3": a number, but not an integer.
    double unused = 0;
    const auto [end, error] = std::from_chars(body.data(), body.data() + body.size(), unused);
    const bool decimal = !digits.empty() && (is_digit(digits[0]) || digits[0] == '.') &&
                         error == std::errc() && end == body.data() + body.size();
    fail(decimal ? "not an integer" : "not a number", expected);
  }
  long long value = 0;
  const auto [end, error] = std::from_chars(body.data(), body.data() + body.size(), value);
  if (error != std::errc() || value < lo || value > hi) fail("out of range", expected);
  return value;
}

FrameSize parse_frame_size(std::string_view text, int lo, int hi) {
  const std::string expected =
      "WxH with sides from " + std::to_string(lo) + " to " + std::to_string(hi);
  refuse_blank(text, expected);
  const size_t x = text.find('x');
  if (x == std::string_view::npos || !all_digits(text.substr(0, x)) ||
      !all_digits(text.substr(x + 1)))
    fail("not WxH", expected);
  const std::string_view w = text.substr(0, x), h = text.substr(x + 1);
  FrameSize size;
  const auto [w_end, w_error] = std::from_chars(w.data(), w.data() + w.size(), size.width);
  const auto [h_end, h_error] = std::from_chars(h.data(), h.data() + h.size(), size.height);
  if (w_error != std::errc() || h_error != std::errc() || size.width < lo || size.width > hi ||
      size.height < lo || size.height > hi)
    fail("a side out of range", expected);
  return size;
}

std::string quoted(std::string_view text) {
  std::string out = "'";
  for (unsigned char c : text.substr(0, 80)) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* digits = "0123456789abcdef";
      out += "\\x";
      out += digits[c >> 4];
      out += digits[c & 15];
    }
  }
  return out + (text.size() > 80 ? "...'" : "'");
}

}  // namespace tonemap
