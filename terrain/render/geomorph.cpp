#include "render/geomorph.hpp"

#include <algorithm>

namespace terrain::render {

double morphed_height(const TileMesh& tile, uint32_t v, float level) {
  const uint32_t levels = uint32_t(tile.levels.size());
  level = std::clamp(level, 0.0f, float(levels - 1));
  const UnpackedVertex u = unpack_vertex(tile.vertices[v]);
  float offset = 0;
  for (uint32_t j = 1; j < levels; ++j) {
    offset += morph_weight(level, j) * float(tile.morph[size_t(v) * (levels - 1) + j - 1]) *
              tile.levels[j].morph_unit;
  }
  return double(float(tile.base) + float(u.q) * float(tile.step) + offset);
}

}  // namespace terrain::render
