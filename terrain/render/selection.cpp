#include "render/selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace terrain::render {

namespace {

// The screen-space factor of a vertical error at depth z: pixels = δ·k / (z − δ|d_z|).
struct ErrorFactor {
  double k, dz;
  explicit ErrorFactor(const Camera& camera) {
    const glm::dvec3 f = camera.forward();
    dz = std::abs(f.z);  // the world's up along the view
    const double across = std::sqrt(std::max(0.0, 1 - f.z * f.z));
    k = camera.focal_pixels() * (across + camera.max_view_tangent() * dz);
  }
};

// The same factor for the true points inside one box: δ moves a point of view tangent t by
// f·δ·|d⊥ − t·d_z| / (z + δ·d_z) pixels, convex in t, so its largest value over the box is at a
// corner of the tangents' rectangle: the box's corners' tangents (the box's image is their convex
// hull) clipped to the view's.
ErrorFactor box_factor(const Camera& camera, const glm::dvec3& lo, const glm::dvec3& hi) {
  ErrorFactor e(camera);
  const glm::dvec3 f = camera.forward();
  const glm::dvec3 up = std::abs(f.z) > 0.999999
                            ? glm::dvec3(-std::sin(camera.yaw), std::cos(camera.yaw), 0)
                            : glm::dvec3(0, 0, 1);  // as Camera::relative_view_projection
  const glm::dvec3 right = glm::normalize(glm::cross(f, up)), above = glm::cross(right, f);
  const double dx = right.z, dy = above.z, dz = f.z;  // the world's up in camera axes
  const double ty = std::tan(camera.fov_y / 2), tx = ty * camera.width / camera.height;
  double x0 = -tx, x1 = tx, y0 = -ty, y1 = ty;
  double cx0 = 1e300, cx1 = -1e300, cy0 = 1e300, cy1 = -1e300;
  bool in_front = true;
  for (int k = 0; k < 8 && in_front; ++k) {
    const glm::dvec3 p{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z};
    const double z = glm::dot(p, f);
    in_front = z > 1e-9;
    const double u = glm::dot(p, right) / z, v = glm::dot(p, above) / z;
    cx0 = std::min(cx0, u), cx1 = std::max(cx1, u), cy0 = std::min(cy0, v), cy1 = std::max(cy1, v);
  }
  if (in_front && cx0 <= x1 && cx1 >= x0 && cy0 <= y1 && cy1 >= y0) {
    x0 = std::max(x0, cx0), x1 = std::min(x1, cx1), y0 = std::max(y0, cy0), y1 = std::min(y1, cy1);
  }
  double worst = 0;
  for (const double u : {x0, x1}) {
    for (const double v : {y0, y1}) worst = std::max(worst, std::hypot(dx - u * dz, dy - v * dz));
  }
  e.k = std::min(e.k, camera.focal_pixels() * worst);
  return e;
}

double allowed(const ErrorFactor& e, double tau, double depth) {
  return tau * depth / (e.k + tau * e.dz);
}

}  // namespace

double screen_error_px(const Camera& camera, double error, double depth) {
  const ErrorFactor e(camera);
  const double z = depth - error * e.dz;
  return z <= 0 ? std::numeric_limits<double>::infinity() : error * e.k / z;
}

double allowed_error(const Camera& camera, double tau, double depth) {
  return allowed(ErrorFactor(camera), tau, depth);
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

Selection select_tiles(const MeshSet& m, const Camera& camera, double tau, BoundRule rule) {
  const PixelProjection view(camera);
  std::vector<ErrorFactor> factor(m.tile_count(), ErrorFactor(camera));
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
    if (rule.tile_tangents) factor[t] = box_factor(camera, lo, hi);
    const std::vector<double>& e = rule.tile_errors ? tile.level_error : m.level_error();
    for (int k = 0; k < 4; ++k) {
      const double z = nearest < camera.near_plane ? camera.near_plane : column[k];
      c.corner[k] = level_for_error(e, allowed(factor[t], tau, z));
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
      const std::vector<double>& le =
          rule.tile_errors ? m.tile(c.tile).level_error : m.level_error();
      const double e = j + 1 < m.levels() ? le[j] + (l - j) * (le[j + 1] - le[j]) : le[j];
      const ErrorFactor& f = factor[c.tile];
      s.predicted_px = std::max(s.predicted_px, e * f.k / std::max(z - e * f.dz, 1e-9));
    }
  }
  return s;
}

}  // namespace terrain::render
