// The HUD's font: the printable ASCII glyphs of DejaVu Sans Mono, rasterised at build time into
// one 8-bit coverage atlas (interpose/hud_font/make_hud_font.c), compiled into the shim.
#pragma once

namespace hdrshim::hud_font {

constexpr int kFirst = 32, kCount = 95;  // ' ' .. '~'

// A glyph's box in the atlas (texels, rows top-down), its offset from the pen on the baseline,
// and how far the pen moves (pixels at the baked size).
struct Glyph {
  int x0, y0, x1, y1;
  float x_offset, y_offset, advance;
};

struct Metrics {
  int width, height;  // the atlas's
  float ascent;       // baseline below the line's top
  float line_height;
  float advance;         // monospace: every glyph's
  int solid_x, solid_y;  // a texel of full coverage (the panel's and plot's)
};

extern const Metrics kMetrics;
extern const Glyph kGlyphs[kCount];
extern const unsigned char kAtlas[];

}  // namespace hdrshim::hud_font
