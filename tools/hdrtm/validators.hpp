// Options of hdrtm and of the launcher, read through the parameter table and its grammar
// (tonemap/parameters.hpp, tonemap/text_values.hpp): a value either front end refuses is a
// usage error with the table's message, "--key: 'inf' is invalid (must be finite; expected a
// number > 0)", the message the shim gives for the same value of HDRSHIM_KEY. CLI11's own
// conversions are not used: they take spaces, hex and "nan".
#pragma once

#include <CLI/CLI.hpp>
#include <cctype>
#include <functional>
#include <string>

#include "tonemap/parameters.hpp"
#include "tonemap/text_values.hpp"

namespace hdrtm {

// What CLI11 puts after "OPTION: ".
inline std::string refusal(const std::string& text, const std::string& message) {
  return tonemap::quoted(text) + " is invalid (" + message + ")";
}

// A check from a parser that throws tonemap::ParameterError.
inline CLI::Validator check_with(std::function<void(const std::string&)> parse) {
  return CLI::Validator(
      [parse](std::string& text) -> std::string {
        try {
          parse(text);
        } catch (const tonemap::ParameterError& e) {
          return refusal(text, e.what());
        }
        return {};
      },
      "");
}

// The table's check of one parameter.
inline CLI::Validator parameter_check(tonemap::ParameterId id) {
  return check_with([id](const std::string& text) {
    if (const auto problem = tonemap::check(id, text)) throw tonemap::ParameterError(*problem);
  });
}

// CLI11's placeholder for the value in --help: NUMBER, SECONDS, ZONES...
inline std::string value_name(const tonemap::Parameter& p) {
  std::string name(tonemap::type_name(p.type));
  for (char& c : name) c = c == ' ' ? '_' : static_cast<char>(std::toupper(c));
  return name;
}

// "doc (range, default D)".
inline std::string parameter_help(const tonemap::Parameter& p, std::string_view default_text) {
  return std::string(p.doc) + " (" + tonemap::range_text(p) + "; default " +
         std::string(default_text) + ")";
}

// The table's parameter under its hdrtm option; `apply` gets a value the table accepted.
inline CLI::Option* add_parameter_option(CLI::App& command, tonemap::ParameterId id,
                                         std::function<void(const std::string&)> apply) {
  const tonemap::Parameter& p = tonemap::parameter(id);
  return command
      .add_option_function<std::string>(std::string(p.hdrtm), std::move(apply),
                                        parameter_help(p, tonemap::hdrtm_default(p)))
      ->type_name(value_name(p))
      ->check(parameter_check(id));
}

// The same parameter, repeatable, into a list of words (bench's and report's sweeps).
inline CLI::Option* add_parameter_list(CLI::App& command, tonemap::ParameterId id,
                                       std::vector<std::string>& values, const std::string& help) {
  return command.add_option(std::string(tonemap::parameter(id).hdrtm), values, help)
      ->check(parameter_check(id))
      ->capture_default_str();
}

// hdrtm's own options, in the table's grammar.
template <typename Integer>
CLI::Option* add_integer_option(CLI::App& command, const std::string& name, Integer& value,
                                long long lo, long long hi, const std::string& help) {
  const std::string expected =
      "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  auto parse = [lo, hi, expected](const std::string& text) {
    return tonemap::parse_integer(text, lo, hi, expected);
  };
  return command
      .add_option_function<std::string>(
          name, [&value, parse](const std::string& text) { value = parse(text); }, help)
      ->check(check_with(parse))
      ->default_str(std::to_string(value));
}

inline CLI::Option* add_number_option(CLI::App& command, const std::string& name, double& value,
                                      const tonemap::Bounds& bounds, const std::string& help) {
  const std::string expected = "a number " + bounds.text();
  auto parse = [bounds, expected](const std::string& text) {
    return tonemap::parse_number(text, bounds, expected);
  };
  return command
      .add_option_function<std::string>(
          name, [&value, parse](const std::string& text) { value = parse(text); }, help)
      ->check(check_with(parse))
      ->default_str(tonemap::shortest(value));
}

// "WxH" with sides 1..16384 (bench's and report's frame sizes).
inline CLI::Validator frame_size() {
  return check_with([](const std::string& text) { tonemap::parse_frame_size(text, 1, 16384); });
}

// A file or folder name: anything but "".
inline CLI::Validator non_empty_path() {
  return check_with([](const std::string& text) {
    if (text.empty()) throw tonemap::ParameterError("is empty; expected a path");
  });
}

}  // namespace hdrtm
