// Exact measurements on the CPU of what the renderer draws (the geomorphed surface of every
// drawn tile, sample by sample) against the full-resolution surface: G3's screen-space error,
// G5's popping. terrain-anchors.md §6.2 items 1 and 5.
#pragma once

#include <cstdint>
#include <vector>

#include "render/camera.hpp"
#include "render/mesh_set.hpp"
#include "render/selection.hpp"

namespace terrain::render {

// Tile c's drawn surface at every one of its 257² samples, height units.
void drawn_surface(const MeshSet& meshes, const TileChoice& c, std::vector<double>& out);

struct ErrorStats {
  double max_px = 0, p99_px = 0, mean_px = 0;
  uint64_t samples = 0;  // samples whose true point is in front of the near plane and on screen
};

// For every sample of every drawn tile whose full-resolution point P is on screen: the pixel
// distance between P and the drawn surface's point above or below it.
ErrorStats screen_space_error(const MeshSet& meshes, const Selection& s, const Camera& camera);

// The largest pixel displacement, seen from `camera`, between the surfaces that `before` and
// `after` draw, over the samples of the tiles both draw (on screen): the change the level
// selection alone makes in one frame.
double popping(const MeshSet& meshes, const Selection& before, const Selection& after,
               const Camera& camera);

// The same selection with every vertex at its tile's drawn level (no geomorph).
Selection without_geomorph(Selection s);

}  // namespace terrain::render
