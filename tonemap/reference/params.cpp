#include "tonemap/params.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace tonemap {

namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

}  // namespace

White White::parse(const std::string& text) {
  if (text == "inf" || text == "infinity") return White{};
  if (text == "max") return White{Mode::Max, 0.0};
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  require(!text.empty() && end == text.c_str() + text.size() && errno == 0,
          "white: expected 'inf', 'max' or a positive number, got '" + text + "'");
  require(std::isfinite(value) || value > 0, "white: '" + text + "' is not a number");
  if (std::isinf(value)) return White{};
  require(value > 0, "white: must be positive, got '" + text + "'");
  return White{Mode::Value, value};
}

std::string White::to_string() const {
  switch (mode) {
    case Mode::Infinite:
      return "inf";
    case Mode::Max:
      return "max";
    case Mode::Value:
      break;
  }
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

void ToneMapParams::validate() const {
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0; };
  require(finite_positive(key), "key: must be a positive number");
  require(zones >= 0 && zones <= kMaxZones, "zones: must be in 0..8");
  require(!auto_zones || zones >= 1, "zones: auto needs at most 1..8 scales");
  require(std::isfinite(zone_tolerance) && zone_tolerance > 0 && zone_tolerance <= 1,
          "zone tolerance: must be in (0, 1]");
  require(std::isfinite(phi) && phi >= 0 && phi <= 64, "phi: must be in [0, 64]");
  require(finite_positive(epsilon), "epsilon: must be a positive number");
  require(std::isfinite(saturation) && saturation >= 0 && saturation <= 4,
          "saturation: must be in [0, 4]");
  require(finite_positive(delta), "delta: must be a positive number");
  require(white.mode != White::Mode::Value || finite_positive(white.value),
          "white: must be positive");
}

void ToneMapParams::set_zones(const std::string& text) {
  if (text == "auto") {
    zones = kMaxZones;
    auto_zones = true;
    return;
  }
  require(text.size() == 1 && text[0] >= '0' && text[0] <= '0' + kMaxZones,
          "zones: expected 'auto' or 0..8, got '" + text + "'");
  zones = text[0] - '0';
  auto_zones = false;
}

std::string ToneMapParams::zones_text() const {
  return auto_zones ? "auto" : std::to_string(zones);
}

}  // namespace tonemap
