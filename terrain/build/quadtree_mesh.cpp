// The nested restricted-quadtree hierarchy of one tile (Schneider & Westermann 2006, §3).
//
// A leaf node of size s is drawn as a fan around its centre: four corners always, an edge's
// midpoint when the same-size neighbour across that edge is split. Its error is exact: the
// largest |mesh − sample| over every sample of its four side triangles, for both choices of
// each edge (with and without the midpoint), since the neighbour decides which one is drawn.
// Errors are saturated up the tree (a node's is at least its children's), so the nodes that
// exceed e_i form a tree whose leaves all meet e_i; the restricted (no T-vertex) closure then
// only splits nodes whose children already meet it. Integer arithmetic in quantisation steps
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

}  // namespace

Hierarchy build_hierarchy(const TileSamples& tile, int levels, double antialias_spacing) {
  Hierarchy h;
  h.levels = levels;
  h.leaf_error.assign(kNodes, 0);
  std::vector<float> saturated(kNodes, 0);
  for (int d = kDepths - 1; d >= 0; --d) {
    const int s = static_cast<int>(kTileCells) >> d, hs = s / 2, n = 1 << d;
    for (int gy = 0; gy < n; ++gy)
      for (int gx = 0; gx < n; ++gx) {
        const int cx = gx * s + hs, cy = gy * s + hs;
        int32_t dev = 0;
        for (int sgn : {-1, 1}) {
          const SideDeviation ns = side_deviation(tile.q.data(), cy, cx, sgn, hs);
          const SideDeviation ew = side_deviation(tile.qt.data(), cx, cy, sgn, hs);
          dev = std::max({dev, ns.without_mid, ns.with_mid, ew.without_mid, ew.with_mid});
        }
        const int id = node_index(d, gx, gy);
        // dev < 2^23 and s a power of two: the quotient is exact in float.
        const float err = static_cast<float>(dev) * static_cast<float>(tile.step) / s;
        h.leaf_error[id] = err;
        float sat = err;
        if (d + 1 < kDepths)
          for (int k = 0; k < 4; ++k)
            sat = std::max(sat, saturated[node_index(d + 1, 2 * gx + (k & 1), 2 * gy + (k >> 1))]);
        saturated[id] = sat;
      }
  }
  h.coarsest_split.assign(kNodes, -1);
  for (int d = 0; d < kDepths; ++d) {
    const int s = static_cast<int>(kTileCells) >> d, n = 1 << d;
    // The spacing rule: no refinement of a node whose vertex spacing (s/2 samples) is below e_i.
    int spacing_cap = levels - 1;
    if (antialias_spacing > 0)
      while (spacing_cap > 0 && (s / 2) * antialias_spacing < (1 << spacing_cap) - 1) --spacing_cap;
    for (int i = 0; i < n * n; ++i) {
      const float sat = saturated[node_offset(d) + i];
      int cs = -1;
      while (cs + 1 < levels && static_cast<float>((1 << (cs + 1)) - 1) < sat) ++cs;
      h.coarsest_split[node_offset(d) + i] = static_cast<int8_t>(std::min(cs, spacing_cap));
    }
  }
  // Fine to coarse: a split node needs its parent split, and each same-size neighbour to exist
  // (that neighbour's parent split), which keeps adjacent leaves within one level.
  for (int d = kDepths - 1; d >= 1; --d) {
    const int n = 1 << d;
    for (int gy = 0; gy < n; ++gy)
      for (int gx = 0; gx < n; ++gx) {
        const int8_t cs = h.coarsest_split[node_index(d, gx, gy)];
        if (cs < 0) continue;
        auto raise = [&](int x, int y) {
          if (x < 0 || y < 0 || x >= n || y >= n) return;
          int8_t& p = h.coarsest_split[node_index(d - 1, x / 2, y / 2)];
          p = std::max(p, cs);
        };
        raise(gx, gy);
        raise(gx - 1, gy);
        raise(gx + 1, gy);
        raise(gx, gy - 1);
        raise(gx, gy + 1);
      }
  }
  return h;
}

}  // namespace terrain::detail
