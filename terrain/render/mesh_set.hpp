// The meshes the renderer draws, per tile and level, from one of two hierarchies: the data set's
// nested restricted-quadtree levels (the paper's), or uniform grids (the CDLOD-like baseline:
// level k samples every 2^k-th row and column; level 0 is the brute-force full resolution).
// Both give the same things: packed vertices in blocks coarse to fine, geomorph offsets, fans per
// level and each level's border vertices per side, so selection, stitching and drawing are one
// code for both.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "terrain/tile_format.hpp"

namespace terrain::render {

enum class Hierarchy { nested, grid };

enum Side { kWest = 0, kEast = 1, kNorth = 2, kSouth = 3 };

struct MeshLevel {
  uint32_t block_end = 0;          // the level uses vertices [0, block_end)
  std::span<const uint32_t> fans;  // kPrimitiveRestart between fans
  uint32_t triangles = 0;
  float morph_unit = 0;                         // height units per morph offset step to this level
  std::array<std::vector<uint32_t>, 4> border;  // vertices on each side, in order along it
};

struct TileMesh {
  uint32_t tile_x = 0, tile_y = 0;
  int32_t base = 0;  // height units: a vertex's height is base + q · step
  uint32_t step = 1;
  std::span<const PackedVertex> vertices;
  std::span<const int8_t> morph;  // (levels − 1) per vertex: offsets to levels 1 ..
  std::vector<MeshLevel> levels;
  double min_units = 0, max_units = 0;  // the heights any morph state can take, height units
  // ê_j of this tile in metres: its level j's L∞ error, including the geomorph targets'
  // rounding, raised where needed so that it is convex in j (selection relies on it).
  std::vector<double> level_error;
  std::span<const uint8_t> texture;  // DXT1 chain, empty without textures
  // Owned storage behind the spans (the grid hierarchy; the nested one maps the file).
  std::vector<PackedVertex> own_vertices;
  std::vector<int8_t> own_morph;
  std::vector<uint32_t> own_fans;
};

class MeshSet {
 public:
  // The data set's own hierarchy, or uniform grids over its full-resolution surface (level 0
  // of the data set, whose L∞ error is 0 at every sample).
  MeshSet(const Dataset& dataset, Hierarchy hierarchy);

  Hierarchy hierarchy() const { return hierarchy_; }
  uint32_t tiles_x() const { return tiles_x_; }
  uint32_t tiles_y() const { return tiles_y_; }
  uint32_t levels() const { return levels_; }
  double spacing_x() const { return spacing_x_; }
  double spacing_y() const { return spacing_y_; }
  double height_unit() const { return height_unit_; }
  uint32_t texture_size() const { return texture_size_; }
  uint32_t texture_levels() const { return texture_levels_; }
  const TileMesh& tile(uint32_t t) const { return tiles_[t]; }
  size_t tile_count() const { return tiles_.size(); }
  // ê_j in metres over all tiles: the convex hull from above of the tiles' largest ê_j (a bound
  // for every tile's own TileMesh::level_error; the global rule selection can fall back to).
  const std::vector<double>& level_error() const { return level_error_; }
  // The full-resolution surface of tile t, 257² heights in height units, row-major.
  const std::vector<double>& full_resolution(uint32_t t) const { return full_[t]; }

 private:
  Hierarchy hierarchy_;
  uint32_t tiles_x_ = 0, tiles_y_ = 0, levels_ = 0, texture_size_ = 0, texture_levels_ = 0;
  double spacing_x_ = 1, spacing_y_ = 1, height_unit_ = 1;
  std::vector<TileMesh> tiles_;
  std::vector<double> level_error_;
  std::vector<std::vector<double>> full_;
};

// Calls f(a, b, c) for every triangle of a level's fans (vertex indices).
template <typename F>
void for_each_triangle(std::span<const uint32_t> fans, F&& f) {
  size_t start = 0;
  for (size_t i = 0; i <= fans.size(); ++i) {
    if (i == fans.size() || fans[i] == kPrimitiveRestart) {
      for (size_t k = start + 2; k < i; ++k) f(fans[start], fans[k - 1], fans[k]);
      start = i + 1;
    }
  }
}

// Scan-converts the triangles of `fans` over the 257² sample grid: out[y · 257 + x] is the
// linear interpolation of `height` (one value per vertex) at every sample the triangles cover.
void rasterise(std::span<const PackedVertex> vertices, std::span<const uint32_t> fans,
               std::span<const double> height, std::vector<double>& out);

}  // namespace terrain::render
