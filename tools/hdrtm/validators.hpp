// Option checks with short messages; CLI11's own number checks accept NaN and print the
// largest double in full.
#pragma once

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>
#include "tonemap/params.hpp"

namespace hdrtm {

// A number in [lo, hi] (finite unless hi is infinite).
inline CLI::Validator number_in(double lo, double hi, const std::string& description) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || std::isnan(v) || v < lo ||
            v > hi || (std::isinf(v) && !std::isinf(hi))) {
          return "must be " + description + ", got '" + text + "'";
        }
        return {};
      },
      description);
}

// A frame size "WxH", sides 1..16384.
inline CLI::Validator frame_size() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        int w = 0, h = 0;
        char x = 0, rest = 0;
        if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w <= 0 ||
            h <= 0 || w > 16384 || h > 16384)
          return "must be WxH with sides from 1 to 16384, got '" + text + "'";
        return {};
      },
      "WxH");
}

inline CLI::Validator positive_number() {
  return number_in(std::nextafter(0.0, 1.0), HUGE_VAL, "a positive number").name("POSITIVE");
}

inline CLI::Validator non_negative_number() {
  return number_in(0.0, std::numeric_limits<double>::max(), "a number >= 0").name("NON-NEGATIVE");
}

inline CLI::Validator white_point() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          tonemap::White::parse(text);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      "inf|max|V");
}

// A zone count as ToneMapParams::set_zones takes it: 0..8 or auto.
inline CLI::Validator zones_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        tonemap::ToneMapParams p;
        try {
          p.set_zones(text);
        } catch (const std::invalid_argument&) {
          return "expected 'auto' or 0..8, got '" + text + "'";
        }
        return {};
      },
      "0..8|auto");
}

// --zones 0..8|auto and --zone-tolerance, into `params`.
inline void add_zones_options(CLI::App& cmd, tonemap::ToneMapParams& params) {
  cmd.add_option_function<std::string>(
         "--zones", [&params](const std::string& text) { params.set_zones(text); },
         "Local-operator scales: 0 = global operator, 1..8, or auto (up to 8, only those a pixel "
         "needs)")
      ->check(zones_value())
      ->default_str("0");
  cmd.add_option("--zone-tolerance", params.zone_tolerance,
                 "zones auto: display-value change (of 1) below which a scale is not computed")
      ->check(number_in(std::nextafter(0.0, 1.0), 1.0, "in (0, 1]"))
      ->capture_default_str();
}

// "zones" in JSON: the number, or "auto".
inline nlohmann::json zones_json(const tonemap::ToneMapParams& params) {
  return params.auto_zones ? nlohmann::json("auto") : nlohmann::json(params.zones);
}

}  // namespace hdrtm
