#include "render/selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace terrain::render {

namespace {

// The screen-space factor of a vertical error at depth z: pixels = δ·k / (z − δ|d_z|).
struct ErrorFactor {
  double k, dz;
  ErrorFactor(const Camera& camera) {
    const glm::dvec3 f = camera.forward();
    dz = std::abs(f.z);  // the world's up along the view
    const double across = std::sqrt(std::max(0.0, 1 - f.z * f.z));
    k = camera.focal_pixels() * (across + camera.max_view_tangent() * dz);
  }
};

}  // namespace

double screen_error_px(const Camera& camera, double error, double depth) {
  const ErrorFactor e(camera);
  const double z = depth - error * e.dz;
  return z <= 0 ? std::numeric_limits<double>::infinity() : error * e.k / z;
}

double allowed_error(const Camera& camera, double tau, double depth) {
  const ErrorFactor e(camera);
  return tau * depth / (e.k + tau * e.dz);
}

float level_for_error(const std::vector<double>& e, double error) {
  for (size_t j = 0; j + 1 < e.size(); ++j) {
    if (error < e[j + 1]) {
      return error <= e[j] ? float(j) : float(j + (error - e[j]) / (e[j + 1] - e[j]));
    }
  }
  return float(e.size() - 1);
}

void tile_box(const MeshSet& m, const Camera& camera, uint32_t t, glm::dvec3& lo, glm::dvec3& hi) {
  const TileMesh& tile = m.tile(t);
  const double x0 = double(tile.tile_x) * kTileCells * m.spacing_x();
  const double y1 = -double(tile.tile_y) * kTileCells * m.spacing_y();
  lo = glm::dvec3(x0, y1 - kTileCells * m.spacing_y(), tile.min_units * m.height_unit()) -
       camera.position;
  hi = glm::dvec3(x0 + kTileCells * m.spacing_x(), y1, tile.max_units * m.height_unit()) -
       camera.position;
}

Selection select_tiles(const MeshSet& m, const Camera& camera, double tau) {
  const PixelProjection view(camera);
  const ErrorFactor factor(camera);
  const uint32_t nx = m.tiles_x() + 1;
  std::vector<float> node(size_t(nx) * (m.tiles_y() + 1), std::numeric_limits<float>::max());
  Selection s;
  s.choice_of.assign(m.tile_count(), -1);
  for (uint32_t t = 0; t < m.tile_count(); ++t) {
    glm::dvec3 lo, hi;
    tile_box(m, camera, t, lo, hi);
    if (!view.box_visible(lo, hi)) continue;
    TileChoice c;
    c.tile = t;
    // Corner columns in the order of TileChoice::corner: (x0, y north), (x1, north), ...
    double nearest = std::numeric_limits<double>::max(), column[4];
    for (int k = 0; k < 4; ++k) {
      const double x = k & 1 ? hi.x : lo.x, y = k & 2 ? lo.y : hi.y;
      column[k] = std::min(view.depth({x, y, lo.z}), view.depth({x, y, hi.z}));
      nearest = std::min(nearest, column[k]);
    }
    c.depth = nearest;
    const TileMesh& tile = m.tile(t);
    for (int k = 0; k < 4; ++k) {
      const double z = nearest < camera.near_plane ? camera.near_plane : column[k];
      c.corner[k] = level_for_error(m.level_error(), allowed_error(camera, tau, z));
      const uint32_t n = (tile.tile_y + (k >> 1)) * nx + tile.tile_x + (k & 1);
      node[n] = std::min(node[n], c.corner[k]);
    }
    s.choice_of[t] = int32_t(s.tiles.size());
    s.tiles.push_back(c);
  }
  for (TileChoice& c : s.tiles) {
    const TileMesh& tile = m.tile(c.tile);
    float finest = std::numeric_limits<float>::max();
    for (int k = 0; k < 4; ++k) {
      c.corner[k] = node[(tile.tile_y + (k >> 1)) * nx + tile.tile_x + (k & 1)];
      finest = std::min(finest, c.corner[k]);
    }
    c.level = std::min(uint32_t(std::floor(finest)), m.levels() - 1);
  }
  std::sort(s.tiles.begin(), s.tiles.end(),
            [](const TileChoice& a, const TileChoice& b) { return a.depth < b.depth; });
  for (size_t i = 0; i < s.tiles.size(); ++i) s.choice_of[s.tiles[i].tile] = int32_t(i);
  // What the bound predicts at the corners it was computed at.
  for (const TileChoice& c : s.tiles) {
    glm::dvec3 lo, hi;
    tile_box(m, camera, c.tile, lo, hi);
    for (int k = 0; k < 4; ++k) {
      const double x = k & 1 ? hi.x : lo.x, y = k & 2 ? lo.y : hi.y;
      double z = std::min(view.depth({x, y, lo.z}), view.depth({x, y, hi.z}));
      z = std::max(z, camera.near_plane);
      const float l = c.corner[k];
      const size_t j = std::min<size_t>(size_t(l), m.levels() - 1);
      const double e =
          j + 1 < m.levels()
              ? m.level_error()[j] + (l - j) * (m.level_error()[j + 1] - m.level_error()[j])
              : m.level_error()[j];
      s.predicted_px = std::max(s.predicted_px, e * factor.k / std::max(z - e * factor.dz, 1e-9));
    }
  }
  return s;
}

}  // namespace terrain::render
