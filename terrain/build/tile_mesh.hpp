// The stages of one tile, in build order: samples (tiler), the nested hierarchy
// (quadtree_mesh), fans and vertex blocks (fan_order), geomorph offsets (vertex_packing), bytes
// (tile_format). Internal to the library.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "terrain/dem.hpp"
#include "terrain/tile_format.hpp"

namespace terrain::detail {

constexpr int kN = kTileSamples;  // 257
constexpr int kDepths = 8;        // quadtree depth 0 (a 256-cell node) .. 7 (a 2-cell node)

constexpr int node_offset(int depth) {
  return ((1 << 2 * depth) - 1) / 3;
}
constexpr int kNodes = node_offset(kDepths);  // 21845
constexpr int node_index(int depth, int gx, int gy) {
  return node_offset(depth) + (gy << depth) + gx;
}

// How a source becomes height units, and which nodata fill applies.
struct SampleRule {
  double scale = 1;  // height units per source unit (height_scale / height_unit)
  std::optional<float> nodata;
  float fill = 0;  // source units
};

// A tile's samples quantised: height = base + q × step units, q < 2^14.
struct TileSamples {
  int tile_x = 0, tile_y = 0;
  int32_t base = 0;
  uint32_t step = 1;
  std::vector<int32_t> q, qt;  // 257², row-major and transposed
  std::vector<double> units;   // the unquantised heights, height units
  float max_quantisation_error = 0;
  uint32_t nodata_filled = 0;
};

// Samples [256 tx, 256 tx + 256] on both axes; beyond the DEM each axis clamps to its last
// sample (the padding rule), nodata becomes rule.fill.
TileSamples read_tile(const DemSource& source, const SampleRule& rule, int tile_x, int tile_y);

// coarsest_split[node] = the coarsest level at which the node is split (refined), -1 if never:
// split at level i <=> i <= coarsest_split, so the levels nest by construction.
struct Hierarchy {
  int levels = 0;
  uint32_t step = 1;
  std::vector<int8_t> coarsest_split;
  // Per node, per side (west, south, east, north), the largest |s·q − s·mesh| over the side's
  // samples without and with the edge's midpoint (steps × the node's cell size s).
  std::vector<std::array<int32_t, 8>> deviation;
  // Per node, the largest |s·q − s·mesh| over its square drawn as two triangles split by its
  // diagonal (diagonal_kind).
  std::vector<int32_t> diagonal;
  // The node's L-infinity error at `level` drawn as a leaf with the midpoints its neighbours give
  // it there, in height units.
  float error_as_leaf(int level, int depth, int gx, int gy) const;
  // Which diagonal a leaf at `level` is drawn with, as two triangles instead of a fan about its
  // centre, or -1: only a leaf that no neighbour gives a midpoint, and only where that meets
  // e_level. Both conditions only loosen at coarser levels, so the levels still nest.
  int diagonal_leaf(int level, int depth, int gx, int gy) const;
};

// The diagonal a node may be split by, fixed by its place as in RTIN: from the north-west corner
// (0) for a parent's north-west and south-east quadrants (the root too), from the south-west
// corner (1) for the other two. Each quadrant's diagonal then lies along a line of its parent's
// fan or diagonal, or on one side of it, so every finer level's triangles lie inside one of each
// coarser level's, which the geomorph's error bound needs (a vertex blends M_j and M_j+1 linearly
// over the drawn triangle).
inline int diagonal_kind(int gx, int gy) {
  return (gx ^ gy) & 1;
}
// s × the height at offset (u, v) from (x0, y0) of the square of size s on grid g (row-major,
// quantisation steps) drawn as two triangles split by diagonal `kind`: exact.
int64_t diagonal_mesh(const int32_t* g, int x0, int y0, int s, int kind, int u, int v);
// antialias_spacing: the sample spacing in height units for the spacing rule, 0 for none.
Hierarchy build_hierarchy(const TileSamples& tile, int levels, double antialias_spacing);

struct TileMesh {
  std::vector<std::array<uint16_t, 2>> xy;  // vertex positions, in buffer order
  std::vector<uint32_t> block_end;          // per level
  std::vector<std::vector<uint32_t>> indices;
  std::vector<uint32_t> triangles;
  std::vector<float> max_error;
  std::array<std::vector<uint32_t>, 4> border;  // west, east, north, south
  std::vector<int8_t> morph;                    // vertex × (levels - 1)
  std::vector<uint8_t> morph_shift;             // per level
};
TileMesh emit_mesh(const TileSamples& tile, const Hierarchy& hierarchy);

// The height of level `level`'s mesh at sample (x, y), times the leaf's cell size s: returns
// {numerator, s} (exact, in quantisation steps).
std::pair<int64_t, int> mesh_height(const TileSamples& tile, const Hierarchy& h, int level, int x,
                                    int y);
void compute_morph(const TileSamples& tile, const Hierarchy& h, TileMesh& mesh);

std::vector<std::byte> serialize_tile(const TileSamples& tile, const TileMesh& mesh,
                                      const std::vector<uint8_t>& texture);

}  // namespace terrain::detail
