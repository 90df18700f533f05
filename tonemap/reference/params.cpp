#include "tonemap/params.hpp"

#include <sstream>

#include "tonemap/parameters.hpp"

namespace tonemap {

namespace {

// The table's message, named by the parameter: "key: must be finite; expected a number > 0".
void require(ParameterId id, const std::optional<std::string>& problem) {
  if (problem) throw ParameterError(std::string(parameter(id).name) + ": " + *problem);
}

}  // namespace

White White::parse(const std::string& text) {
  return parse_white(text);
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

Gamut parse_gamut(const std::string& text) {
  const std::string word = parse_word(ParameterId::Gamut, text);
  if (word == "scale") return Gamut::Scale;
  if (word == "desaturate") return Gamut::Desaturate;
  return Gamut::Clip;
}

const char* gamut_name(Gamut gamut) {
  switch (gamut) {
    case Gamut::Scale:
      return "scale";
    case Gamut::Desaturate:
      return "desaturate";
    case Gamut::Clip:
      break;
  }
  return "clip";
}

void ToneMapParams::validate() const {
  using Id = ParameterId;
  require(Id::Key, check_number(Id::Key, key));
  require(Id::Zones, check_zones(zones, auto_zones));
  require(Id::ZoneTolerance, check_number(Id::ZoneTolerance, zone_tolerance));
  require(Id::Phi, check_number(Id::Phi, phi));
  require(Id::Epsilon, check_number(Id::Epsilon, epsilon));
  require(Id::Saturation, check_number(Id::Saturation, saturation));
  require(Id::Delta, check_number(Id::Delta, delta));
  require(Id::White, check_white(white));
  require(Id::MaxLift, check_number(Id::MaxLift, max_lift));
}

void ToneMapParams::set_zones(const std::string& text) {
  const ZoneCount count = parse_zones(text);
  zones = count.zones;
  auto_zones = count.automatic;
}

std::string ToneMapParams::zones_text() const {
  return auto_zones ? "auto" : std::to_string(zones);
}

}  // namespace tonemap
