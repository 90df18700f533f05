// Generated scenes for zones = auto: low-dynamic-range frames the local operator cannot
// change, and frames it must not leave out.
#pragma once

#include <algorithm>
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
  // A square of +Inf in a 1e-5 room: scaled up past float.
  tonemap::Image infinite(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool inside = std::abs(x - w / 2) < h / 8 && std::abs(y - h / 2) < h / 8;
      for (int c = 0; c < 3; ++c) infinite.at(x, y, c) = inside ? INFINITY : 1e-5f;
    }
  }
  // Half a fine checkerboard, half black: black blocks are settled, the checker finds its
  // zones within a few scales, so auto stops early only if settled pixels are closed.
  tonemap::Image half(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float v = x < w / 2 ? (((x / 2 + y / 2) % 2) ? 100.0f : 0.01f) : 0.0f;
      for (int c = 0; c < 3; ++c) half.at(x, y, c) = v;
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
          {"spike", spike},
          {"infinite", infinite},
          {"half checker", half}};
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

// Pits 64 px apart, each a flat 8x8 floor on a block with walls rising by G per pixel in x
// and in y (G growing by 1.3 from pit to pit): the blur leaves L in both directions at once.
inline tonemap::Image pits(int width, int height) {
  tonemap::Image image(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double g = 0.001 * std::pow(1.3, x / 64 + 16 * (y / 64));
      const double dx = std::max(0.0, std::abs(x % 64 + 0.5 - 36) - 4);  // floor on a block
      const double dy = std::max(0.0, std::abs(y % 64 + 0.5 - 36) - 4);
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = static_cast<float>(1.0 + g * (dx + dy));
    }
  }
  return image;
}

}  // namespace test
