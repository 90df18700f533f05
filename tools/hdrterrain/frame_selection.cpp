#include "frame_selection.hpp"

#include "render/surface_error.hpp"

namespace hdrterrain {

using namespace terrain::render;

Selection select_for_mode(const MeshSet& meshes, const Camera& camera, double tau,
                          const std::string& mode, bool geomorph) {
  Selection s = select_tiles(meshes, camera, tau);
  if (mode == "full") {
    for (TileChoice& c : s.tiles) c.level = 0;
  }
  if (!geomorph || mode == "full") s = without_geomorph(std::move(s));
  return s;
}

}  // namespace hdrterrain
