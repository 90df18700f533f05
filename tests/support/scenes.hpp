// Generated scenes for zones = auto: low-dynamic-range frames the local operator cannot
// change, and frames it must not leave out.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tonemap/raster.hpp"

namespace test {

inline tonemap::Image coloured(int width, int height, double (*luminance)(double u, double v)) {
  tonemap::Image image(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double l = luminance(static_cast<double>(x) / width, static_cast<double>(y) / height);
      const double rgb[3] = {0.7 * l, 0.85 * l, l};
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = static_cast<float>(rgb[c]);
    }
  }
  return image;
}

// A smooth sky over 2.8:1 (settled at 1024 pixels wide or more: narrower, its gradient is
// steeper per pixel), a constant grey, black: every block settled.
inline std::vector<std::pair<std::string, tonemap::Image>> low_range_scenes(int w, int h) {
  return {{"sky", coloured(w, h, [](double u, double v) { return 0.2 * std::exp2(u + 0.5 * v); })},
          {"flat", coloured(w, h, [](double, double) { return 0.5; })},
          {"black", coloured(w, h, [](double, double) { return 0.0; })}};
}

// Fog over fine texture (1 % contrast), soft blobs, a fine checkerboard, hash noise over four
// orders of magnitude, one 1e30 pixel in a dim room: some settle, some must not.
inline std::vector<std::pair<std::string, tonemap::Image>> mixed_scenes(int w, int h) {
  auto hash = [](int x, int y) {
    std::uint32_t v =
        static_cast<std::uint32_t>(x) * 0x9E3779B1u ^ static_cast<std::uint32_t>(y) * 0x85EBCA77u;
    v ^= v >> 15;
    v *= 0x2C1B3C6Du;
    v ^= v >> 12;
    return (v & 0xffffff) / 16777216.0;
  };
  tonemap::Image fog(w, h, 3), noise(w, h, 3), spike(w, h, 3), checker(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double n = hash(x, y);
      for (int c = 0; c < 3; ++c) {
        fog.at(x, y, c) = static_cast<float>(0.3 * (1.0 + 0.01 * n) * (c == 2 ? 1.1 : 1.0));
        noise.at(x, y, c) = static_cast<float>(std::pow(10.0, 4.0 * hash(x + 7 * c, y) - 2.0));
        spike.at(x, y, c) = x == w / 3 && y == h / 2 ? 1e30f : 0.02f;
        checker.at(x, y, c) = ((x / 2 + y / 2) % 2) ? 100.0f : 0.01f;
      }
    }
  }
  return {{"fog", fog},
          {"blobs", coloured(w, h,
                             [](double u, double v) {
                               return 0.3 + 0.3 * std::exp(-20 * ((u - 0.3) * (u - 0.3) +
                                                                  (v - 0.6) * (v - 0.6)));
                             })},
          {"checker", checker},
          {"noise", noise},
          {"spike", spike}};
}

// V-shaped valleys 64 px wide whose slope grows by 1.25 from one to the next (0.3 % to 8 %
// of the floor per pixel): at each kink the blur leaves L by about the slope times the
// kernel's mean offset, so the settled-block bound is nearly tight somewhere along the row.
inline tonemap::Image valleys(int width, int height) {
  tonemap::Image image(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double slope = 0.003 * std::pow(1.25, x / 64);
      const double l = 1.0 + slope * std::abs(x % 64 - 32);
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = static_cast<float>(l);
    }
  }
  return image;
}

}  // namespace test
