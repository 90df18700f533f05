// The nested restricted-quadtree hierarchy of one tile (Schneider & Westermann 2006, §3).
//
// A leaf node of size s is drawn as a fan around its centre: four corners always, an edge's
// midpoint when the same-size neighbour across that edge is split. Its error is exact: the
// largest |mesh − sample| over every sample of its four side triangles, computed once for both
// choices of each edge (with and without the midpoint). A leaf no neighbour gives a midpoint may
// instead be two triangles split by a diagonal, where that meets e_i (its error exact over its
// square the same way): RTIN's coarsest state of a square, which a fan about the centre cannot
// reach; a third fewer triangles at e >= 15 on Jacksboro.
// A leaf's error uses the edges it is drawn with (its neighbours decide them), so refinement
// repeats until no leaf exceeds e_i (build_hierarchy). Integer arithmetic in quantisation steps
// throughout, so the bound is exact.
#include <algorithm>
#include <cstdlib>

#include "tile_mesh.hpp"

namespace terrain::detail {
namespace {

struct SideDeviation {
  int32_t without_mid = 0, with_mid = 0;  // largest |s·q − s·mesh|
};

// The side triangle(s) between centre (rc, cc) and the edge at row rc + sgn·hs of grid g: row
// rc + sgn·t, column cc + u for t in [0, hs], u in [-t, t]. With a, b the edge's ends, m its
// midpoint, c the centre, s = 2 hs, the fan's height times s is
//   without the midpoint: s c + t (a + b − 2c) + u (b − a)
//   with it:              s c + 2t (m − c) + 2u (m − a) for u <= 0, ... + 2u (b − m) for u >= 0.
// The east and west sides are the same on the transposed grid.
SideDeviation side_deviation(const int32_t* g, int rc, int cc, int sgn, int hs) {
  const int32_t s = 2 * hs;
  const int er = (rc + sgn * hs) * kN;
  const int32_t c = g[rc * kN + cc], a = g[er + cc - hs], b = g[er + cc + hs], m = g[er + cc];
  SideDeviation d;
  for (int t = 0; t <= hs; ++t) {
    const int32_t* row = g + (rc + sgn * t) * kN + cc;
    const int32_t n0 = s * c + t * (a + b - 2 * c), du = b - a;
    const int32_t w0 = s * c + 2 * t * (m - c), dl = 2 * (m - a), dr = 2 * (b - m);
    int32_t dw = 0, dm = 0;
    for (int u = -t; u <= t; ++u) dw = std::max(dw, std::abs(s * row[u] - (n0 + u * du)));
    for (int u = -t; u <= 0; ++u) dm = std::max(dm, std::abs(s * row[u] - (w0 + u * dl)));
    for (int u = 0; u <= t; ++u) dm = std::max(dm, std::abs(s * row[u] - (w0 + u * dr)));
    d.without_mid = std::max(d.without_mid, dw);
    d.with_mid = std::max(d.with_mid, dm);
  }
  return d;
}

// The largest |s·q − s·mesh| over the square drawn as two triangles.
int32_t diagonal_deviation(const int32_t* g, int x0, int y0, int s, int kind) {
  int64_t dev = 0;
  for (int v = 0; v <= s; ++v) {
    for (int u = 0; u <= s; ++u) {
      const int64_t h = int64_t{s} * g[(y0 + v) * kN + x0 + u];
      dev = std::max(dev, std::abs(h - diagonal_mesh(g, x0, y0, s, kind, u, v)));
    }
  }
  return static_cast<int32_t>(dev);
}

}  // namespace

// With a, b, c, d the north-west, north-east, south-west and south-east corners and (u, v) the
// offset from a, s·mesh is
//   kind 0 (a–d): s a + u (b − a) + v (d − b) for u >= v, s a + v (c − a) + u (d − c) otherwise;
//   kind 1 (c–b): s a + u (b − a) + v (c − a) for u + v <= s, else
//                 s d + (s − u)(c − d) + (s − v)(b − d).
int64_t diagonal_mesh(const int32_t* g, int x0, int y0, int s, int kind, int u, int v) {
  const int64_t a = g[y0 * kN + x0], b = g[y0 * kN + x0 + s], c = g[(y0 + s) * kN + x0],
                d = g[(y0 + s) * kN + x0 + s];
  if (kind == 0)
    return u >= v ? s * a + u * (b - a) + v * (d - b) : s * a + v * (c - a) + u * (d - c);
  return u + v <= s ? s * a + u * (b - a) + v * (c - a)
                    : s * d + (s - u) * (c - d) + (s - v) * (b - d);
}

Hierarchy build_hierarchy(const TileSamples& tile, int levels, double antialias_spacing) {
  Hierarchy h;
  h.levels = levels;
  h.step = tile.step;
  h.deviation.resize(kNodes);
  h.diagonal.resize(kNodes);
  for (int d = 0; d < kDepths; ++d) {
    const int s = static_cast<int>(kTileCells) >> d, hs = s / 2, n = 1 << d;
    for (int gy = 0; gy < n; ++gy)
      for (int gx = 0; gx < n; ++gx) {
        const int cx = gx * s + hs, cy = gy * s + hs;
        std::array<int32_t, 8>& dev = h.deviation[node_index(d, gx, gy)];
        const SideDeviation w = side_deviation(tile.qt.data(), cx, cy, -1, hs);
        const SideDeviation so = side_deviation(tile.q.data(), cy, cx, 1, hs);
        const SideDeviation e = side_deviation(tile.qt.data(), cx, cy, 1, hs);
        const SideDeviation no = side_deviation(tile.q.data(), cy, cx, -1, hs);
        dev = {w.without_mid, w.with_mid, so.without_mid, so.with_mid,
               e.without_mid, e.with_mid, no.without_mid, no.with_mid};
        h.diagonal[node_index(d, gx, gy)] =
            diagonal_deviation(tile.q.data(), gx * s, gy * s, s, diagonal_kind(gx, gy));
      }
  }
  // The spacing rule: at level i, no refinement of a node whose vertex spacing (s/2 samples)
  // is below e_i.
  std::array<int, kDepths> spacing_cap{};
  for (int d = 0; d < kDepths; ++d) {
    spacing_cap[d] = levels - 1;
    const int s = static_cast<int>(kTileCells) >> d;
    if (antialias_spacing > 0)
      while (spacing_cap[d] > 0 && (s / 2) * antialias_spacing < (1 << spacing_cap[d]) - 1)
        --spacing_cap[d];
  }
  // Coarse to fine, each level starting from the next coarser one's splits (so the levels
  // nest): split every leaf whose error, with the midpoints its neighbours give it now, exceeds
  // e_i; close the split set (no T-vertices); repeat until no leaf exceeds e_i. Splits only grow,
  // so this ends; the bound holds for the edges the leaf is finally drawn with.
  h.coarsest_split.assign(kNodes, -1);
  for (int level = levels - 1; level >= 0; --level) {
    const float bound = static_cast<float>((1 << level) - 1);
    for (bool changed = true; changed;) {
      changed = false;
      // Every leaf of the current split set, top-down.
      std::vector<std::array<int, 3>> stack = {{0, 0, 0}};
      while (!stack.empty()) {
        const auto [d, gx, gy] = stack.back();
        stack.pop_back();
        int8_t& cs = h.coarsest_split[node_index(d, gx, gy)];
        if (cs >= level) {
          if (d + 1 < kDepths)
            for (int k = 0; k < 4; ++k)
              stack.push_back({d + 1, 2 * gx + (k & 1), 2 * gy + (k >> 1)});
          continue;
        }
        if (level <= spacing_cap[d] && h.error_as_leaf(level, d, gx, gy) > bound &&
            h.diagonal_leaf(level, d, gx, gy) < 0) {
          cs = static_cast<int8_t>(level);
          changed = true;
        }
      }
      if (!changed) break;
      // Fine to coarse: a split node needs its parent split, and each same-size neighbour to
      // exist (that neighbour's parent split), which keeps adjacent leaves within one level.
      for (int d = kDepths - 1; d >= 1; --d) {
        const int n = 1 << d;
        for (int gy = 0; gy < n; ++gy)
          for (int gx = 0; gx < n; ++gx) {
            if (h.coarsest_split[node_index(d, gx, gy)] < level) continue;
            auto raise = [&](int x, int y) {
              if (x < 0 || y < 0 || x >= n || y >= n) return;
              int8_t& p = h.coarsest_split[node_index(d - 1, x / 2, y / 2)];
              p = std::max(p, static_cast<int8_t>(level));
            };
            raise(gx, gy);
            raise(gx - 1, gy);
            raise(gx + 1, gy);
            raise(gx, gy - 1);
            raise(gx, gy + 1);
          }
      }
    }
  }
  return h;
}

float Hierarchy::error_as_leaf(int level, int d, int gx, int gy) const {
  const int n = 1 << d;
  auto split = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < n && y < n && coarsest_split[node_index(d, x, y)] >= level;
  };
  const std::array<int32_t, 8>& dev = deviation[node_index(d, gx, gy)];
  const int32_t worst = std::max({dev[0 + split(gx - 1, gy)], dev[2 + split(gx, gy + 1)],
                                  dev[4 + split(gx + 1, gy)], dev[6 + split(gx, gy - 1)]});
  // worst < 2^23 and the cell size a power of two: exact in float.
  return static_cast<float>(worst) * static_cast<float>(step) /
         static_cast<float>(static_cast<int>(kTileCells) >> d);
}

}  // namespace terrain::detail

namespace terrain::detail {

int Hierarchy::diagonal_leaf(int level, int d, int gx, int gy) const {
  const int n = 1 << d;
  auto split = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < n && y < n && coarsest_split[node_index(d, x, y)] >= level;
  };
  if (split(gx, gy) || split(gx - 1, gy) || split(gx + 1, gy) || split(gx, gy - 1) ||
      split(gx, gy + 1)) {
    return -1;
  }
  const float error = static_cast<float>(diagonal[node_index(d, gx, gy)]) *
                      static_cast<float>(step) /
                      static_cast<float>(static_cast<int>(kTileCells) >> d);
  return error <= static_cast<float>((1 << level) - 1) ? diagonal_kind(gx, gy) : -1;
}

}  // namespace terrain::detail
