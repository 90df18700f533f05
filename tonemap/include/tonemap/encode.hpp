// Display encoding of the reference's linear results.
#pragma once

#include <cstdint>

#include "tonemap/raster.hpp"

namespace tonemap {

// IEC 61966-2-1 transfer functions on [0, 1] (inputs outside are clamped).
double srgb_encode(double linear);
double srgb_decode(double encoded);

// Clamps to [0, 1], sRGB-encodes RGB (alpha stays linear) and quantises to 8 bits. With
// `dither`, triangular noise of +-1 LSB from a hash of (x, y, channel, seed) is added before
// rounding, so the result is reproducible.
Image8 encode_srgb8(const ImageD& linear, bool dither = false, unsigned seed = 0);
// That noise, in codes, at pixel (x, y) and `channel`.
double dither_noise(int x, int y, int channel, unsigned seed);
// One row y of encode_srgb8: `width` pixels of `channels` samples from `linear` to `out`.
void encode_srgb8_row(const double* linear, int width, int channels, int y, bool dither,
                      unsigned seed, std::uint8_t* out);

// Inverse of encode_srgb8 without dither: 8-bit sRGB to linear [0, 1].
ImageD decode_srgb8(const Image8& encoded);

}  // namespace tonemap
