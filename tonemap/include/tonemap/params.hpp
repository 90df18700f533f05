// Parameters of Reinhard's photographic operator, with the defaults documented in
// docs/operator.md.
#pragma once

#include <string>

namespace tonemap {

inline constexpr int kMaxZones = 8;

// The burn-out white point of the global operator (Reinhard 2002, Eq. 4).
struct White {
  enum class Mode { Infinite, Max, Value };
  Mode mode = Mode::Infinite;
  double value = 0.0;  // in scaled-luminance units, used when mode == Value

  // Parses "inf", "max" or a number > 0 (tonemap::parse_white); throws ParameterError.
  static White parse(const std::string& text);
  std::string to_string() const;
};

struct ToneMapParams {
  double key = 0.18;  // a, Eq. 2
  int zones = 0;      // Z: 0 = global operator, 1..8 = local operator scales
  // zones = auto: up to `zones` scales, only as many as some pixel still needs, none where no
  // choice of scale can move a pixel by `zone_tolerance` of display value (operator.md §6a).
  bool auto_zones = false;
  double zone_tolerance = 1.0 / 255.0;
  double phi = 8.0;         // sharpening, Eq. 4
  double epsilon = 0.05;    // activity threshold, Eq. 5
  double saturation = 0.6;  // alpha, Eq. 6
  White white;              // burn-out, global operator only
  double delta = 1e-5;      // guard against log(0), Eq. 1

  // Throws ParameterError (a std::invalid_argument) naming the first parameter out of its
  // range, with the message of the parameter table (parameters.hpp).
  void validate() const;

  // Sets zones from "auto" (up to 8, adaptive) or 0..8 (tonemap::parse_zones); throws
  // ParameterError.
  void set_zones(const std::string& text);
  // "auto" or the number.
  std::string zones_text() const;
};

}  // namespace tonemap
