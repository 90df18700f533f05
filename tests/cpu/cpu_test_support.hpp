// What the fast path's tests share: planes between the reference's doubles and the fast path's
// floats, the real images, and the unit of every bound (float's unit roundoff).
#pragma once

#include <string>
#include <vector>

#include "test_support.hpp"
#include "tonemap/cpu.hpp"
#include "tonemap/io.hpp"

namespace cpu_test {

// Half an ulp of 1 in float: the relative error of one rounding.
inline constexpr double kU = 0x1p-24;

inline const std::vector<std::string>& real_images() {
  static const std::vector<std::string> names = {"city", "forest", "interior", "studio", "sunrise"};
  return names;
}

inline tonemap::Image real_image(const std::string& name) {
  return tonemap::read_image(test::data_path("hdr/" + name + ".exr"));
}

inline tonemap::cpu::FloatPlane to_float_plane(const tonemap::Plane& p) {
  tonemap::cpu::FloatPlane out(p.width, p.height);
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) out.at(x, y) = static_cast<float>(p.at(x, y));
  }
  return out;
}

inline tonemap::Plane to_plane(const tonemap::cpu::FloatPlane& p) {
  tonemap::Plane out(p.width(), p.height(), 1);
  for (int y = 0; y < p.height(); ++y) {
    for (int x = 0; x < p.width(); ++x) out.at(x, y) = p.at(x, y);
  }
  return out;
}

inline tonemap::cpu::Options with_threads(int threads,
                                          tonemap::cpu::Blur blur = tonemap::cpu::Blur::Direct) {
  tonemap::cpu::Options o;
  o.threads = threads;
  o.blur = blur;
  return o;
}

}  // namespace cpu_test
