// The pre-lit colour texture of a tile (Schneider & Westermann 2006 §3: computed from the
// terrain, dyadic Lanczos mipmaps, cut to the mesh tiles, DXT1). One texel per cell: texel (i, j)
// of a tile covers the cell between its samples (i, j) and (i+1, j+1).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "terrain/dem.hpp"

namespace terrain {

// A user's colour image draped over the whole DEM: RGB floats, display-referred 0..255, top row
// north (the DEM's first row).
struct ColourImage {
  std::string name;  // the file, for messages
  int width = 0, height = 0;
  std::vector<float> rgb;
};

// An image's aspect may differ from the DEM grid's by this fraction at most.
inline constexpr double kImageAspectTolerance = 0.01;

struct TextureOptions {
  double sun_azimuth = 315;   // degrees clockwise from north (the north-west light of maps)
  double sun_elevation = 45;  // degrees above the horizon
  bool cluster_fit = false;   // libsquish's cluster fit (slower, better) instead of range fit
  // Set: the texture is this image instead of the colour ramp, lit by the sun only if asked.
  std::shared_ptr<const ColourImage> image;
  bool image_lighting = false;
};

// Throws std::runtime_error naming the image when the image cannot cover a DEM of dem_width x
// dem_height samples: under 2x2 pixels, or its aspect more than kImageAspectTolerance from the
// grid's (dem_width − 1) : (dem_height − 1) cells.
void check_colour_image(const ColourImage& image, int dem_width, int dem_height);

// The image's colour for DEM cell (cx, cy) of a grid of cells_x x cells_y cells: bilinear at the
// cell's centre, the image covering the grid's extent edge to edge, clamped at its edges.
std::array<float, 3> image_cell(const ColourImage& image, int cells_x, int cells_y, int cx, int cy);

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
