// A gamma ramp as a program sets it for its screen (XF86VidMode, XRandR): per channel, N
// 16-bit entries that the display reads each framebuffer value through. The shim keeps the
// program's ramp off the screen and reads the program's picture through it before tone
// mapping instead (docs/shim.md, "Gamma ramps"); this is that reading, the reference of the
// GPU pipeline's gamma-ramp pass (Pipeline::set_gamma_ramp).
#pragma once

#include <cstdint>
#include <vector>

#include "tonemap/raster.hpp"

namespace tonemap {

struct GammaRamp {
  std::vector<std::uint16_t> red, green, blue;  // the same size, >= 2, or all empty: no ramp

  int size() const { return static_cast<int>(red.size()); }
  bool empty() const { return red.empty(); }
  // The three channels of one size, at least 2 entries each: what a ramp must be to be read.
  bool well_formed() const {
    return red.size() >= 2 && green.size() == red.size() && blue.size() == red.size();
  }
  const std::vector<std::uint16_t>& channel(int c) const {
    return c == 0 ? red : c == 1 ? green : blue;
  }
  std::vector<std::uint16_t>& channel(int c) { return c == 0 ? red : c == 1 ? green : blue; }
  // Within one 16-bit step of i * 65535 / (N - 1) at every entry: reading through it changes
  // nothing worth a pass.
  bool identity() const;
  // The screen's value for display value v of channel `c` (0..2): the entries interpolated
  // linearly; past 1, the value at 1 times v, so that over-bright values stay over-bright
  // (the ramp is defined on [0, 1] alone); below 0, and NaN, v itself (the pipeline sanitises).
  double at(int c, double v) const;

  // What XF86VidModeSetGamma's three exponents mean: entry i = (i / (N - 1))^(1 / gamma),
  // rounded, as the X server computes its ramp. Exponents must be > 0.
  static GammaRamp from_gamma(double red, double green, double blue, int size = 256);
};

// `image` read through `ramp` in the frame's own encoding: sRGB display values directly;
// linear radiance encoded to sRGB (the curve extended past 1), read through the ramp and
// decoded again. Alpha is left alone.
void apply_gamma_ramp(Image& image, const GammaRamp& ramp, bool srgb_input);

}  // namespace tonemap
