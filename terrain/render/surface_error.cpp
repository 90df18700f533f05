#include "render/surface_error.hpp"

#include <algorithm>
#include <cmath>

#include "render/geomorph.hpp"

namespace terrain::render {

void drawn_surface(const MeshSet& m, const TileChoice& c, std::vector<double>& out) {
  const TileMesh& tile = m.tile(c.tile);
  const MeshLevel& level = tile.levels[c.level];
  std::vector<double> h(level.block_end);
  for (uint32_t v = 0; v < level.block_end; ++v) {
    const UnpackedVertex u = unpack_vertex(tile.vertices[v]);
    h[v] = morphed_height(tile, v, vertex_level(c.corner, u.x, u.y));
  }
  rasterise(tile.vertices, level.fans, h, out);
}

namespace {

glm::dvec3 sample_point(const MeshSet& m, const Camera& camera, const TileMesh& tile, uint32_t x,
                        uint32_t y, double units) {
  const double gx = double(tile.tile_x) * kTileCells + x, gy = double(tile.tile_y) * kTileCells + y;
  return glm::dvec3(gx * m.spacing_x(), -gy * m.spacing_y(), units * m.height_unit()) -
         camera.position;
}

}  // namespace

ErrorStats screen_space_error(const MeshSet& m, const Selection& s, const Camera& camera) {
  const PixelProjection view(camera);
  std::vector<double> errors, drawn;
  for (const TileChoice& c : s.tiles) {
    const TileMesh& tile = m.tile(c.tile);
    const std::vector<double>& full = m.full_resolution(c.tile);
    drawn_surface(m, c, drawn);
    for (uint32_t y = 0; y < kTileSamples; ++y) {
      for (uint32_t x = 0; x < kTileSamples; ++x) {
        const size_t i = size_t(y) * kTileSamples + x;
        glm::dvec2 p, q;
        if (!view.project(sample_point(m, camera, tile, x, y, full[i]), p) || !view.on_screen(p)) {
          continue;
        }
        if (!view.project(sample_point(m, camera, tile, x, y, drawn[i]), q)) {
          errors.push_back(1e9);  // the drawn point went behind the eye: as bad as it gets
          continue;
        }
        errors.push_back(glm::length(p - q));
      }
    }
  }
  ErrorStats st;
  st.samples = errors.size();
  if (errors.empty()) return st;
  double sum = 0;
  for (double e : errors) sum += e;
  st.mean_px = sum / double(errors.size());
  st.max_px = *std::max_element(errors.begin(), errors.end());
  const size_t k = std::min(errors.size() - 1, size_t(0.99 * double(errors.size())));
  std::nth_element(errors.begin(), errors.begin() + k, errors.end());
  st.p99_px = errors[k];
  return st;
}

double popping(const MeshSet& m, const Selection& before, const Selection& after,
               const Camera& camera) {
  const PixelProjection view(camera);
  double worst = 0;
  std::vector<double> a, b;
  for (const TileChoice& c : after.tiles) {
    const int32_t i = before.choice_of[c.tile];
    if (i < 0) continue;
    const TileChoice& old = before.tiles[size_t(i)];
    if (old.level == c.level && old.corner == c.corner) continue;
    drawn_surface(m, old, a);
    drawn_surface(m, c, b);
    const TileMesh& tile = m.tile(c.tile);
    for (uint32_t y = 0; y < kTileSamples; ++y) {
      for (uint32_t x = 0; x < kTileSamples; ++x) {
        const size_t k = size_t(y) * kTileSamples + x;
        if (a[k] == b[k]) continue;
        glm::dvec2 p, q;
        if (!view.project(sample_point(m, camera, tile, x, y, a[k]), p) || !view.on_screen(p) ||
            !view.project(sample_point(m, camera, tile, x, y, b[k]), q)) {
          continue;
        }
        worst = std::max(worst, glm::length(p - q));
      }
    }
  }
  return worst;
}

Selection without_geomorph(Selection s) {
  for (TileChoice& c : s.tiles) c.corner.fill(float(c.level));
  return s;
}

}  // namespace terrain::render
