// Selection: which tiles are drawn, front to back, and at which levels, so that every rendered
// sample's screen-space error is at most τ pixels.
//
// The bound: a vertical error δ at a true point of camera depth z and view tangent t = (x, y)/z
// moves it on screen by f·δ·|d⊥ − t·d_z| / (z + δ·d_z) pixels, from the perspective map (f the
// focal length in pixels, d the world's up in camera axes: d_z along the view, d⊥ across it).
// Over a tile, t lies in the rectangle of its box's corners' tangents clipped to the view's, and
// the numerator's largest value k there is at one of that rectangle's corners (it is convex in
// t); at most f(|d⊥| + ρ|d_z|) for the whole view (ρ its half-diagonal tangent). So an error of at
// most r(z) = τ·z / (k + τ|d_z|) metres is within τ; it grows linearly with depth. At each corner
// of a tile's box the depth is the smallest over the tile's heights, and the level there the
// inverse of the tile's convex ê_j (TileMesh::level_error): a concave function of position, so
// the bilinear interpolation of the corner levels (the geomorph's per-vertex level) never exceeds
// it. A box reaching in front of the near plane takes the near plane's level everywhere. A corner
// shared by tiles takes the finest of their levels, so that neighbours agree on it (each tile's
// corners are then at most its own levels, and the interpolation stays below its own concave
// bound); a tile draws the level of its finest corner.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "render/camera.hpp"
#include "render/mesh_set.hpp"

namespace terrain::render {

struct TileChoice {
  uint32_t tile = 0;
  uint32_t level = 0;  // the mesh drawn
  std::array<float, 4>
      corner{};      // continuous levels, north-west, north-east, south-west, south-east
  double depth = 0;  // nearest box depth, for the order
};

struct Selection {
  std::vector<TileChoice> tiles;   // visible, front to back
  std::vector<int32_t> choice_of;  // per tile: index into `tiles`, −1 when culled
  double predicted_px = 0;         // the bound's largest screen-space error at any drawn corner
};

// The bound's pixels for a vertical error of `error` metres at camera depth z (the formula
// above), and its inverse: the allowed error in metres at depth z.
double screen_error_px(const Camera& camera, double error, double depth);
double allowed_error(const Camera& camera, double tau, double depth);
// The continuous level whose ê is `error` metres (the inverse of the piecewise-linear ê).
float level_for_error(const std::vector<double>& level_error, double error);

// The bound's two per-tile refinements, both on by default (off: the global rule, for
// measuring what each gains): each tile's own ê_j instead of the largest over all tiles, and the
// view tangents of the tile's box instead of the whole view's.
struct BoundRule {
  bool tile_errors = true;
  bool tile_tangents = true;
};

Selection select_tiles(const MeshSet& meshes, const Camera& camera, double tau,
                       BoundRule rule = {});

// A tile's box in camera-relative metres.
void tile_box(const MeshSet& meshes, const Camera& camera, uint32_t t, glm::dvec3& lo,
              glm::dvec3& hi);

}  // namespace terrain::render
