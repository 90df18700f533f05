// Parameters of Reinhard's photographic operator, with the defaults documented in
// docs/operator.md.
#pragma once

#include <algorithm>
#include <limits>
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

// What becomes of a display colour with a channel past 1 after colour recovery (the gamut
// stage): Clip leaves it to the encoding, which clips each channel (the hue shifts towards the
// clipped channel's neighbours); Scale divides the three by the largest (hue and saturation
// kept, darker); Desaturate moves it towards grey of its own luminance until it fits (hue and
// luminance kept, paler).
enum class Gamut { Clip, Scale, Desaturate };

// "clip", "scale" or "desaturate" (the gamut parameter); throws ParameterError.
Gamut parse_gamut(const std::string& text);
const char* gamut_name(Gamut gamut);

struct ToneMapParams {
  double key = 0.18;  // a, Eq. 2
  int zones = 0;      // Z: 0 = global operator, 1..8 = local operator scales
  // zones = auto: up to `zones` scales, only as many as some pixel still needs, none where no
  // choice of scale can move a pixel by `zone_tolerance` of display value (operator.md §6a).
  bool auto_zones = false;
  double zone_tolerance = 1.0 / 255.0;
  double phi = 8.0;           // sharpening, Eq. 4
  double epsilon = 0.05;      // activity threshold, Eq. 5
  double saturation = 0.6;    // alpha, Eq. 6
  White white;                // burn-out, global operator only
  double delta = 1e-5;        // guard against log(0), Eq. 1
  Gamut gamut = Gamut::Clip;  // after colour recovery
  // The largest a / L̄w (Eq. 2): a frame darker than key / max_lift is scaled by max_lift alone.
  double max_lift = std::numeric_limits<double>::infinity();

  // The L̄w Eq. 2 divides by: the key luminance, at least key / max_lift.
  double lifted_key_luminance(double key_luminance) const {
    return std::max(key_luminance, key / max_lift);
  }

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
