// Stitching: zero-area triangles between neighbouring tiles drawn at different levels. Along a
// common side both tiles' border vertices lie on one vertical plane; the strip zips the two
// polylines together (each step advances the one whose next vertex comes first along the side),
// so that every border edge of either tile is an edge of exactly one stitch triangle, and where
// four (or three) drawn tiles meet, their corner vertices are joined by one or two more. The
// triangles reference the tiles' own vertices (tile, index), which the renderer duplicates into
// the stitch buffer byte for byte and evaluates with the same shader: the shared vertices are
// bit-identical, so the surface is watertight whatever the morph does to either side.
#pragma once

#include <cstdint>
#include <vector>

#include "render/mesh_set.hpp"
#include "render/selection.hpp"

namespace terrain::render {

struct StitchVertex {
  uint32_t tile = 0, vertex = 0;
  bool operator==(const StitchVertex&) const = default;
};

// Three vertices per triangle.
std::vector<StitchVertex> stitch(const MeshSet& meshes, const Selection& s);

}  // namespace terrain::render
