// What a frame draws in each of `render`'s modes, shared by `render` and `render-bench`.
#pragma once

#include <string>

#include "render/camera.hpp"
#include "render/mesh_set.hpp"
#include "render/selection.hpp"

namespace hdrterrain {

// "nested" and "grid": the tiles and levels by the τ rule over `meshes`' hierarchy; "full" (on
// the grid hierarchy): the same visible tiles at level 0, without geomorphs.
terrain::render::Selection select_for_mode(const terrain::render::MeshSet& meshes,
                                           const terrain::render::Camera& camera, double tau,
                                           const std::string& mode, bool geomorph);

}  // namespace hdrterrain
