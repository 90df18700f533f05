#include "render/mesh_set.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace terrain::render {

void rasterise(std::span<const PackedVertex> vertices, std::span<const uint32_t> fans,
               std::span<const double> height, std::vector<double>& out) {
  constexpr int n = kTileSamples;
  out.assign(size_t{n} * n, 0.0);
  for_each_triangle(fans, [&](uint32_t a, uint32_t b, uint32_t c) {
    const UnpackedVertex va = unpack_vertex(vertices[a]), vb = unpack_vertex(vertices[b]),
                         vc = unpack_vertex(vertices[c]);
    const int64_t ax = va.x, ay = va.y, bx = vb.x, by = vb.y, cx = vc.x, cy = vc.y;
    const int64_t area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (area == 0) return;
    const int x0 = int(std::min({ax, bx, cx})), x1 = int(std::max({ax, bx, cx}));
    const int y0 = int(std::min({ay, by, cy})), y1 = int(std::max({ay, by, cy}));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        // Edge functions in integers: exact inside tests, samples on edges included.
        const int64_t wa = (bx - x) * (cy - y) - (by - y) * (cx - x);
        const int64_t wb = (cx - x) * (ay - y) - (cy - y) * (ax - x);
        const int64_t wc = area - wa - wb;
        if (area > 0 ? (wa < 0 || wb < 0 || wc < 0) : (wa > 0 || wb > 0 || wc > 0)) continue;
        out[size_t(y) * n + x] =
            (double(wa) * height[a] + double(wb) * height[b] + double(wc) * height[c]) /
            double(area);
      }
    }
  });
}

namespace {

// Raises e_j where needed so that its increments never decrease (a convex function of j).
std::vector<double> convex(std::vector<double> e) {
  for (size_t j = 2; j < e.size(); ++j) e[j] = std::max(e[j], 2 * e[j - 1] - e[j - 2]);
  return e;
}

std::array<std::vector<uint32_t>, 4> borders_of(std::span<const PackedVertex> vertices,
                                                const std::span<const uint32_t> finest[4],
                                                uint32_t block_end) {
  std::array<std::vector<uint32_t>, 4> out;
  for (int s = 0; s < 4; ++s) {
    for (uint32_t v : finest[s]) {
      if (v < block_end) out[s].push_back(v);
    }
    // Along the side: west and east by row, north and south by column.
    std::sort(out[s].begin(), out[s].end(), [&](uint32_t a, uint32_t b) {
      const UnpackedVertex ua = unpack_vertex(vertices[a]), ub = unpack_vertex(vertices[b]);
      return s < 2 ? ua.y < ub.y : ua.x < ub.x;
    });
  }
  return out;
}

void full_resolution_of(const TileMesh& t, std::vector<double>& out) {
  std::vector<double> h(t.vertices.size());
  for (size_t v = 0; v < h.size(); ++v) {
    h[v] = t.base + double(unpack_vertex(t.vertices[v]).q) * t.step;
  }
  rasterise(t.vertices, t.levels[0].fans, h, out);
  // Level 0's error is 0 at every sample: what is left is rounding.
  for (double& x : out) x = t.base + std::round((x - t.base) / t.step) * t.step;
}

// The uniform grids over a tile's full-resolution surface, level k every 2^k-th sample.
void make_grid(TileMesh& t, const std::vector<double>& full, uint32_t levels) {
  constexpr uint32_t n = kTileSamples;
  auto level_of = [&](uint32_t x, uint32_t y) {
    uint32_t k = 0;
    while (k + 1 < levels && x % (2u << k) == 0 && y % (2u << k) == 0) ++k;
    return k;
  };
  std::vector<uint32_t> index(n * n);
  t.own_vertices.clear();
  std::vector<uint32_t> block_end(levels);
  for (int k = int(levels) - 1; k >= 0; --k) {
    for (uint32_t y = 0; y < n; ++y) {
      for (uint32_t x = 0; x < n; ++x) {
        if (level_of(x, y) != uint32_t(k)) continue;
        index[y * n + x] = uint32_t(t.own_vertices.size());
        const double q = (full[y * n + x] - t.base) / t.step;
        t.own_vertices.push_back(pack_vertex(x, y, uint32_t(std::lround(q))));
      }
    }
    block_end[k] = uint32_t(t.own_vertices.size());
  }
  t.own_morph.assign(t.own_vertices.size() * (levels - 1) + 16, 0);
  t.own_fans.clear();
  std::vector<std::pair<size_t, size_t>> ranges(levels);
  for (uint32_t k = 0; k < levels; ++k) {
    const uint32_t s = 1u << k;
    ranges[k].first = t.own_fans.size();
    for (uint32_t y = 0; y + s < n; y += s) {
      for (uint32_t x = 0; x + s < n; x += s) {
        t.own_fans.insert(t.own_fans.end(),
                          {index[y * n + x], index[y * n + x + s], index[(y + s) * n + x + s],
                           index[(y + s) * n + x], kPrimitiveRestart});
      }
    }
    ranges[k].second = t.own_fans.size() - ranges[k].first;
  }
  t.vertices = t.own_vertices;
  t.morph = std::span<const int8_t>(t.own_morph.data(), t.own_vertices.size() * (levels - 1));
  t.levels.assign(levels, {});
  for (uint32_t k = 0; k < levels; ++k) {
    MeshLevel& l = t.levels[k];
    const uint32_t s = 1u << k;
    l.block_end = block_end[k];
    l.fans = std::span<const uint32_t>(t.own_fans).subspan(ranges[k].first, ranges[k].second);
    l.triangles = 2 * (256 / s) * (256 / s);
    l.morph_unit = float(t.step);
    for (uint32_t i = 0; i < n; i += s) {
      l.border[kWest].push_back(index[i * n]);
      l.border[kEast].push_back(index[i * n + n - 1]);
      l.border[kNorth].push_back(index[i]);
      l.border[kSouth].push_back(index[(n - 1) * n + i]);
    }
  }
}

}  // namespace

MeshSet::MeshSet(const Dataset& dataset, Hierarchy hierarchy) : hierarchy_(hierarchy) {
  const DatasetHeader& h = dataset.header();
  if (h.first_tile != 0 || h.tile_count != h.tiles_x * h.tiles_y) {
    throw FormatError(dataset.path() + ": holds tiles " + std::to_string(h.first_tile) + ".." +
                      std::to_string(h.first_tile + h.tile_count - 1) + " of " +
                      std::to_string(h.tiles_x * h.tiles_y) +
                      ": a part file (hdrterrain merge joins the parts)");
  }
  tiles_x_ = h.tiles_x;
  tiles_y_ = h.tiles_y;
  spacing_x_ = h.spacing_x;
  spacing_y_ = h.spacing_y;
  height_unit_ = h.height_unit;
  texture_size_ = h.texture_size;
  texture_levels_ = h.texture_levels;
  levels_ = hierarchy == Hierarchy::grid ? std::min<uint32_t>(h.levels, 9) : h.levels;
  tiles_.resize(h.tile_count);
  full_.resize(h.tile_count);
  std::vector<double> all(levels_, 0.0);
  for (uint32_t i = 0; i < h.tile_count; ++i) {
    const TileView view = dataset.tile(i);
    TileMesh& t = tiles_[i];
    t.tile_x = view.header->tile_x;
    t.tile_y = view.header->tile_y;
    t.base = view.header->base;
    t.step = view.header->step;
    t.vertices = view.vertices;
    t.morph = view.morph;
    t.texture = view.texture;
    t.levels.resize(h.levels);
    for (uint32_t j = 0; j < h.levels; ++j) {
      MeshLevel& l = t.levels[j];
      l.block_end = view.levels[j].block_end;
      l.fans = view.level_indices(j);
      l.triangles = view.levels[j].triangle_count;
      l.morph_unit = float(t.step) * float(1u << view.levels[j].morph_shift);
      l.border = borders_of(view.vertices, view.border, l.block_end);
    }
    full_resolution_of(t, full_[i]);
    const auto [lo, hi] = std::minmax_element(full_[i].begin(), full_[i].end());
    std::vector<double> error(levels_, 0.0);
    if (hierarchy == Hierarchy::grid) {
      make_grid(t, full_[i], levels_);
      std::vector<double> hv(t.vertices.size()), raster;
      for (size_t v = 0; v < hv.size(); ++v) {
        hv[v] = t.base + double(unpack_vertex(t.vertices[v]).q) * t.step;
      }
      for (uint32_t k = 0; k < levels_; ++k) {
        rasterise(t.vertices, t.levels[k].fans, hv, raster);
        double e = 0;
        for (size_t s = 0; s < raster.size(); ++s)
          e = std::max(e, std::abs(raster[s] - full_[i][s]));
        error[k] = e;
      }
      t.min_units = *lo;
      t.max_units = *hi;
    } else {
      float pad = 0;
      for (uint32_t j = 0; j < h.levels; ++j) {
        const double rounding = j == 0 ? 0.0 : 0.5 * t.levels[j].morph_unit;
        error[j] = double(view.levels[j].max_error) + rounding;
        pad = std::max(pad, float(rounding));
      }
      t.min_units = *lo - pad;
      t.max_units = *hi + pad;
    }
    for (uint32_t j = 0; j < levels_; ++j) {
      error[j] *= height_unit_;
      all[j] = std::max(all[j], error[j]);
    }
    t.level_error = convex(error);
  }
  level_error_ = convex(all);
}

}  // namespace terrain::render
