#include <stdexcept>

#include "tonemap/cpu.hpp"

namespace tonemap::cpu {

std::string blur_name(Blur blur) {
  return blur == Blur::Direct ? "direct" : "recursive";
}

Blur blur_named(const std::string& name) {
  if (name == "direct") return Blur::Direct;
  if (name == "recursive") return Blur::Recursive;
  throw std::invalid_argument("unknown CPU blur '" + name + "' (expected direct or recursive)");
}

std::string math_name(Math math) {
  return math == Math::Polynomial ? "polynomial" : "libm";
}

Math math_named(const std::string& name) {
  if (name == "polynomial") return Math::Polynomial;
  if (name == "libm") return Math::Libm;
  throw std::invalid_argument("unknown CPU math '" + name + "' (expected polynomial or libm)");
}

}  // namespace tonemap::cpu
