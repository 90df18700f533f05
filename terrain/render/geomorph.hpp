// The geomorph, the CPU twin of shaders/terrain/terrain.vert: a vertex's continuous level is the
// bilinear interpolation of its tile's four corner levels, and its height the piecewise-linear
// interpolant of its heights at the levels (the paper's clamped forward differences, no
// branches). The same float operations as the shader, so that tests see what the GPU draws.
#pragma once

#include <array>
#include <cstdint>

#include "render/mesh_set.hpp"

namespace terrain::render {

// Corners in the order (x = 0, y = 0), (256, 0), (0, 256), (256, 256): north-west, north-east,
// south-west, south-east. Written as a·(1 − u) + b·u, exact at u = 0 and u = 1, so that two tiles
// give a vertex on their common side the same level.
inline float vertex_level(const std::array<float, 4>& corner, uint32_t x, uint32_t y) {
  const float u = float(x) / 256.0f, v = float(y) / 256.0f;
  const float north = corner[0] * (1.0f - u) + corner[1] * u;
  const float south = corner[2] * (1.0f - u) + corner[3] * u;
  return north * (1.0f - v) + south * v;
}

// Weight of level j's offset (j >= 1) at continuous level l: clamp(l − (j − 1)) − clamp(l − j).
inline float morph_weight(float level, uint32_t j) {
  auto c = [](float t) { return t < 0.0f ? 0.0f : t > 1.0f ? 1.0f : t; };
  return c(level - float(j - 1)) - c(level - float(j));
}

// Vertex v's height in height units at continuous level `level` (clamped to the hierarchy).
double morphed_height(const TileMesh& tile, uint32_t v, float level);

}  // namespace terrain::render
