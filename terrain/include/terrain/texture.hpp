// The pre-lit colour texture of a tile (Schneider & Westermann 2006 §3: computed from the
// terrain, dyadic Lanczos mipmaps, cut to the mesh tiles, DXT1). One texel per cell: texel (i, j)
// of a tile covers the cell between its samples (i, j) and (i+1, j+1).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "terrain/dem.hpp"

namespace terrain {

struct TextureOptions {
  double sun_azimuth = 315;   // degrees clockwise from north (the north-west light of maps)
  double sun_elevation = 45;  // degrees above the horizon
  bool cluster_fit = false;   // libsquish's cluster fit (slower, better) instead of range fit
};

inline constexpr int kTextureSize = 256;    // texels a side at level 0
inline constexpr int kTextureLevels = 9;    // 256² .. 1²
inline constexpr int kTextureMargin = 124;  // level-0 texels computed beyond each side
inline constexpr int kSeamlessLevels = 6;  // 256² .. 8²: equal to filtering the whole DEM's texture

// A mip level with its margin: (size + 2·margin)² RGB float texels, display-referred 0..255.
struct TextureLevel {
  int size = 0, margin = 0;
  std::vector<float> rgb;
  float at(int x, int y, int c) const {  // x, y in tile texels (may be in the margin)
    return rgb[(static_cast<size_t>(y + margin) * (size + 2 * margin) + (x + margin)) * 3 + c];
  }
};

// The colour of a cell from its four corner heights (metres) and the spacing (metres).
std::array<float, 3> shade_cell(const float h[4] /* NW, NE, SW, SE */, double spacing_x,
                                double spacing_y, const TextureOptions& options);

// The level-0 texels of tile (tx, ty) with kTextureMargin beyond each side, from the source's
// samples in metres (height_scale applied, nodata already replaced by `fill`); beyond the DEM the
// samples clamp to its edge (the mesh's padding rule).
TextureLevel prelit_level0(const DemSource& source, int tile_x, int tile_y, double height_scale,
                           std::optional<float> nodata, float fill, double spacing_x,
                           double spacing_y, const TextureOptions& options);

// One dyadic Lanczos (a = 2) step: 8 taps per axis at ±0.25, ±0.75, ±1.25, ±1.75 output texels,
// normalised; the margin shrinks to (margin − 4)/2, texels beyond the input's margin clamp.
TextureLevel lanczos_half(const TextureLevel& in);
std::array<double, 8> lanczos_weights();

// Every level's DXT1 blocks (libsquish), level 0 first, each level's RGBA rounded from the float.
std::vector<uint8_t> dxt1_mip_chain(const TextureLevel& level0, const TextureOptions& options);
size_t dxt1_level_bytes(int level);

}  // namespace terrain
