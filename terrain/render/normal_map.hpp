// The terrain's shading normals: per tile, the full-resolution surface's slope at each of its
// 257² samples (central differences over the whole data set, so that tiles meeting at a border
// agree), whatever level is drawn. terrain.frag filters them linearly, so a coarse mesh is lit
// as the full-resolution surface (and as the pre-processor lit its texture), not by its facets.
#pragma once

#include <cstdint>
#include <vector>

#include "render/mesh_set.hpp"

struct GladGLContext;

namespace terrain::render {

// (∂z/∂x, ∂z/∂y) in world metres (x east, y north) at sample (sx, sy) of tile t; at the data
// set's edge one-sided.
std::vector<float> tile_slopes(const MeshSet& meshes, uint32_t t);

// A GL_TEXTURE_2D_ARRAY of RG32F slopes, a layer a tile (the tile's index), or 0 where the
// tiles outnumber GL_MAX_ARRAY_TEXTURE_LAYERS (terrain.frag then takes the drawn facets').
unsigned make_normal_map(const GladGLContext& gl, const MeshSet& meshes);

}  // namespace terrain::render
