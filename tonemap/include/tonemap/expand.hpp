// LDR-to-HDR expansion (the expand stage): Banterle et al. 2006's inverse of Reinhard's global
// curve, applied to a program's 8-bit display values before the pipeline, so that the
// adaptation has a range to work on (docs/shim.md, "8-bit programs"). The reference of the
// GPU pipeline's expand pass (Pipeline::set_expansion, shaders/expand.frag).
#pragma once

#include "tonemap/raster.hpp"

namespace tonemap {

struct Expansion {
  // L_white of the curve Ld = L (1 + L / W^2) / (1 + L) that the expansion inverts: display
  // white becomes L = W; 1 is no expansion at all, larger values stretch the highlights more.
  double white = 8.0;
  // L_max: the luminance display white becomes, in the program's units (HDRSHIM_INPUT_SCALE
  // applies on top). peak = white leaves dark values as they are (the slope at black is
  // peak / white).
  double peak = 8.0;
};

// The curve's L for display luminance ld (clamped to [0, 1]; NaN: 0), the root of the
// quadratic L^2 / W^2 + L (1 - Ld) - Ld = 0 written without its cancellation,
// 2 Ld / (sqrt((1 - Ld)^2 + 4 Ld / W^2) + 1 - Ld).
double inverse_reinhard(double ld, double white);

// Lw / Ld = (peak / W) L / Ld, what each channel of a pixel of display luminance ld is
// multiplied by (Banterle et al. scale the colour with the luminance): finite at Ld = 0,
// where it is peak / W.
double expansion_ratio(double ld, const Expansion& expansion);

// A frame of display values expanded into linear radiance: each channel sanitised (NaN and
// negative: 0, +Inf: 1), its part up to 1 (8-bit values, the domain of the inverse) decoded
// from sRGB where `srgb_input` (else taken as linear display values), its finite part past 1
// (over-bright lighting, a texture pack's radiance: the float buffer keeps what an 8-bit one
// would clip) added linearly, as multiples of display white, then scaled by expansion_ratio
// of the pixel's Rec. 709 luminance (so display white and past it: times the peak), at most
// the largest float. Alpha is sanitised.
Image expand(const Image& display, const Expansion& expansion, bool srgb_input);

}  // namespace tonemap
