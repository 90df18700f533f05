#include "render/camera_path.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <vector>

namespace terrain::render {

namespace {

// One keyframe: where (fractions u east, v south of the extent), how high (`height`: metres
// above the ground, or above the highest point in tile widths for the flyover), the heading
// and pitch in degrees (the heading NaN: along the path).
struct Key {
  double u, v, height, yaw, pitch;
};

// P1: 1–2 tile widths above the highest point (less over a data set under 10 tiles across, so
// that the view stays on it), pitch −20°, around the data set.
const std::vector<Key> kFlyover = {{0.15, 0.85, 1.5, NAN, -20}, {0.5, 0.7, 1.2, NAN, -20},
                                   {0.85, 0.8, 1.8, NAN, -20},  {0.8, 0.3, 1.5, NAN, -20},
                                   {0.4, 0.15, 1.2, NAN, -20},  {0.2, 0.45, 1.6, NAN, -20}};
// P2: 2–50 m above the ground, pitch 0 to −5°, along the data set.
const std::vector<Key> kGrazing = {{0.1, 0.5, 20, NAN, -2},
                                   {0.3, 0.45, 2, NAN, 0},
                                   {0.5, 0.55, 50, NAN, -5},
                                   {0.7, 0.5, 5, NAN, -1},
                                   {0.9, 0.45, 30, NAN, -3}};
// P3: straight up from 50 m to 50 km above the centre, looking steeply down.
// P4: 90°/s of heading while moving across at a tile width of height.

double catmull_rom(double p0, double p1, double p2, double p3, double t) {
  return 0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t * t +
                (-p0 + 3 * p1 - 3 * p2 + p3) * t * t * t);
}

Key along(const std::vector<Key>& keys, double s) {
  // s in [0, 1): the keys span the path, the ends repeated.
  const double x = s * double(keys.size() - 1);
  const int i = std::min(int(x), int(keys.size()) - 2);
  const double t = x - i;
  auto at = [&](int k) { return keys[size_t(std::clamp(k, 0, int(keys.size()) - 1))]; };
  const Key a = at(i - 1), b = at(i), c = at(i + 1), d = at(i + 2);
  return {catmull_rom(a.u, b.u, c.u, d.u, t), catmull_rom(a.v, b.v, c.v, d.v, t),
          catmull_rom(a.height, b.height, c.height, d.height, t), NAN,
          catmull_rom(a.pitch, b.pitch, c.pitch, d.pitch, t)};
}

double smoothstep(double t) {
  return t * t * (3 - 2 * t);
}

// The sunward path. Along the line towards the sun (unit `to_sun` in x east, y north) through
// the centre moved sideways by an eighth of the extent (off the tile borders through the
// centre, along which the view would look), at fractions r of the half-extent from −1 (away
// from the sun) to 1: the ridge is the highest ground on r ∈ [0.2, 0.8], the valley the lowest
// on [−0.6, 0]. Over the ridge looking away from the sun (at the slopes facing it, the data set
// ahead), down into the valley while turning to face the sun (the slopes seen face away from
// it), then climbing and looking up into the sun. Keyframes (fraction of the path's time, r,
// metres above the ground, heading from the sun's and pitch in degrees), each stretch eased by
// smoothstep.
void place_sunward(Camera& c, const MeshSet& m, double s, glm::dvec2 to_sun, double tile_width) {
  const double w = m.tiles_x() * kTileCells * m.spacing_x();
  const double h = m.tiles_y() * kTileCells * m.spacing_y();
  const double reach = 0.5 * std::min(w, h);
  const glm::dvec2 centre =
      glm::dvec2(0.5 * w, -0.5 * h) + 0.25 * reach * glm::dvec2(-to_sun.y, to_sun.x);
  auto ground = [&](double r) {
    const glm::dvec2 p = centre + r * reach * to_sun;
    return ground_height(m, p.x, p.y);
  };
  auto extreme = [&](double lo, double hi, bool highest) {
    double best = lo, best_z = ground(lo);
    for (int i = 1; i <= 64; ++i) {
      const double r = lo + (hi - lo) * i / 64, z = ground(r);
      if (highest ? z > best_z : z < best_z) best = r, best_z = z;
    }
    return best;
  };
  const double ridge = extreme(0.2, 0.8, true), valley = extreme(-0.6, 0.0, false);
  struct SunKey {
    double t, r, above, heading, pitch;
  };
  const double high = 0.5 * tile_width, low = 0.05 * tile_width;
  const SunKey keys[] = {{0.0, ridge + 0.1, high, 180, -30},
                         {0.3, ridge - 0.05, high, 180, -30},
                         {0.55, valley - 0.05, low, 0, -22},
                         {0.75, valley, low, 0, -22},
                         {1.0, valley + 0.1, 0.3 * tile_width, 0, 8}};
  int i = 0;
  while (i + 2 < int(std::size(keys)) && s >= keys[i + 1].t) ++i;
  const SunKey &a = keys[i], &b = keys[i + 1];
  const double f = smoothstep(std::clamp((s - a.t) / (b.t - a.t), 0.0, 1.0));
  auto mix = [f](double x, double y) { return x + (y - x) * f; };
  const double r = mix(a.r, b.r);
  const glm::dvec2 p = centre + r * reach * to_sun;
  c.position = {p.x, p.y, ground(r) + mix(a.above, b.above)};
  c.yaw = std::atan2(to_sun.y, to_sun.x) + glm::radians(mix(a.heading, b.heading));
  c.pitch = glm::radians(mix(a.pitch, b.pitch));
}

}  // namespace

std::optional<PathKind> path_named(const std::string& name) {
  for (PathKind k :
       {PathKind::flyover, PathKind::grazing, PathKind::zoom, PathKind::yaw, PathKind::sunward}) {
    if (name == path_name(k)) return k;
  }
  return std::nullopt;
}

const char* path_name(PathKind kind) {
  switch (kind) {
    case PathKind::flyover:
      return "flyover";
    case PathKind::grazing:
      return "grazing";
    case PathKind::zoom:
      return "zoom";
    case PathKind::yaw:
      return "yaw";
    case PathKind::sunward:
      return "sunward";
  }
  return "?";
}

double ground_height(const MeshSet& m, double x, double y) {
  const double gx = std::clamp(x / m.spacing_x(), 0.0, double(m.tiles_x() * kTileCells));
  const double gy = std::clamp(-y / m.spacing_y(), 0.0, double(m.tiles_y() * kTileCells));
  const uint32_t tx = std::min(uint32_t(gx / kTileCells), m.tiles_x() - 1);
  const uint32_t ty = std::min(uint32_t(gy / kTileCells), m.tiles_y() - 1);
  const std::vector<double>& full = m.full_resolution(ty * m.tiles_x() + tx);
  const uint32_t sx = std::min(uint32_t(std::lround(gx - tx * kTileCells)), kTileCells);
  const uint32_t sy = std::min(uint32_t(std::lround(gy - ty * kTileCells)), kTileCells);
  return full[sy * kTileSamples + sx] * m.height_unit();
}

Camera camera_on_path(PathKind kind, const MeshSet& m, double seconds, int width, int height,
                      double sun_azimuth_deg) {
  const double w = m.tiles_x() * kTileCells * m.spacing_x();
  const double h = m.tiles_y() * kTileCells * m.spacing_y();
  // The flyover's and the yaw path's unit of height: a tile width, or a tenth of a small data
  // set's extent.
  const double tile_width =
      std::min(kTileCells * std::max(m.spacing_x(), m.spacing_y()), 0.1 * std::min(w, h));
  double top = -1e300;
  for (size_t t = 0; t < m.tile_count(); ++t) top = std::max(top, m.tile(uint32_t(t)).max_units);
  top *= m.height_unit();
  const double s = std::fmod(seconds, kPathSeconds) / kPathSeconds;
  Camera c;
  c.width = width;
  c.height = height;
  c.far_plane = 4 * std::max({w, h, tile_width * 4});
  auto place = [&](const std::vector<Key>& keys, bool above_top) {
    // The flyover looks at the data set's centre as it circles it; the grazing path along
    // its way.
    const Key k = along(keys, s);
    const Key next = along(keys, std::min(s + 1e-3, 0.999999));
    c.position = {k.u * w, -k.v * h, 0};
    c.position.z = above_top ? top + k.height * tile_width
                             : ground_height(m, c.position.x, c.position.y) + k.height;
    const glm::dvec2 dir(next.u * w - k.u * w, -(next.v * h - k.v * h));
    c.yaw = above_top ? std::atan2(-0.5 * h - c.position.y, 0.5 * w - c.position.x)
                      : std::atan2(dir.y, dir.x);
    c.pitch = glm::radians(k.pitch);
  };
  switch (kind) {
    case PathKind::flyover:
      place(kFlyover, true);
      break;
    case PathKind::grazing:
      place(kGrazing, false);
      c.near_plane = 0.5;
      break;
    case PathKind::zoom: {
      const double agl = 50.0 * std::pow(1000.0, s);  // 50 m → 50 km
      c.position = {0.5 * w, -0.5 * h, 0};
      c.position.z = ground_height(m, c.position.x, c.position.y) + agl;
      c.yaw = glm::radians(90.0);
      c.pitch = glm::radians(-80.0);
      c.far_plane = std::max(c.far_plane, 4 * agl);
      break;
    }
    case PathKind::yaw:
      c.position = {(0.2 + 0.6 * s) * w, -(0.3 + 0.4 * s) * h, top + tile_width};
      c.yaw = glm::radians(90.0) * seconds;  // 90°/s
      c.pitch = glm::radians(-15.0);
      break;
    case PathKind::sunward: {
      const double a = glm::radians(sun_azimuth_deg);
      place_sunward(c, m, s, {std::sin(a), std::cos(a)}, tile_width);
      break;
    }
  }
  // The near plane a fraction of the height above the ground, so depth precision follows it.
  if (kind != PathKind::grazing) {
    const double agl = c.position.z - ground_height(m, c.position.x, c.position.y);
    c.near_plane = std::clamp(0.25 * agl, 0.5, 100.0);
  }
  return c;
}

}  // namespace terrain::render
