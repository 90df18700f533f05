// Geomorph offsets: for each vertex and each coarser level j, the height of mesh M_j where the
// vertex lies, less the vertex's own, in quantisation steps rounded to nearest, 8-bit signed.
// A level whose offsets exceed ±127 steps in a tile stores them in units of 2^k steps, k the
// smallest that fits (LevelEntry::morph_shift): the morph target is then off by at most
// 2^(k-1) steps, instead of the level losing its geomorph.
#include <cstdlib>

#include "tile_mesh.hpp"

namespace terrain::detail {

std::pair<int64_t, int> mesh_height(const TileSamples& tile, const Hierarchy& h, int level, int x,
                                    int y) {
  int d = 0, gx = 0, gy = 0;
  auto split = [&](int dd, int ax, int ay) {
    const int n = 1 << dd;
    if (ax < 0 || ay < 0 || ax >= n || ay >= n) return false;
    return h.coarsest_split[node_index(dd, ax, ay)] >= level;
  };
  while (d + 1 < kDepths && split(d, gx, gy)) {
    const int hs = (static_cast<int>(kTileCells) >> d) / 2;
    gx = 2 * gx + (x >= gx * 2 * hs + hs);
    gy = 2 * gy + (y >= gy * 2 * hs + hs);
    ++d;
  }
  if (split(d, gx, gy)) return {tile.q[y * kN + x], 1};  // a full fan: every sample a vertex
  const int s = static_cast<int>(kTileCells) >> d, hs = s / 2;
  if (const int k = h.diagonal_leaf(level, d, gx, gy); k >= 0) {
    return {diagonal_mesh(tile.q.data(), gx * s, gy * s, s, k, x - gx * s, y - gy * s), s};
  }
  const int cx = gx * s + hs, cy = gy * s + hs, dx = x - cx, dy = y - cy;
  const int32_t* g;
  int rc, cc, sgn, t, u;
  bool mid;
  if (std::abs(dy) >= std::abs(dx)) {
    g = tile.q.data(), rc = cy, cc = cx, sgn = dy < 0 ? -1 : 1, t = std::abs(dy), u = dx;
    mid = split(d, gx, gy + sgn);
  } else {
    g = tile.qt.data(), rc = cx, cc = cy, sgn = dx < 0 ? -1 : 1, t = std::abs(dx), u = dy;
    mid = split(d, gx + sgn, gy);
  }
  const int er = (rc + sgn * hs) * kN;
  const int64_t c = g[rc * kN + cc], a = g[er + cc - hs], b = g[er + cc + hs], m = g[er + cc];
  if (!mid) return {s * c + t * (a + b - 2 * c) + u * (b - a), s};
  return {s * c + 2 * t * (m - c) + 2 * u * (u <= 0 ? m - a : b - m), s};
}

void compute_morph(const TileSamples& tile, const Hierarchy& h, TileMesh& mesh) {
  const int levels = h.levels;
  const size_t nv = mesh.xy.size();
  const int stride = levels - 1;
  mesh.morph.assign(nv * stride, 0);
  mesh.morph_shift.assign(levels, 0);
  std::vector<int32_t> offset(nv);
  for (int j = 1; j < levels; ++j) {
    int32_t largest = 0;
    for (size_t v = 0; v < nv; ++v) {
      offset[v] = 0;
      if (v < mesh.block_end[j]) continue;  // a vertex of M_j: it does not move
      const auto [x, y] = mesh.xy[v];
      const auto [num, s] = mesh_height(tile, h, j, x, y);
      const int64_t target = (2 * num + s) / (2 * s);  // num >= 0: rounds to nearest
      offset[v] = static_cast<int32_t>(target - tile.q[y * kN + x]);
      largest = std::max(largest, std::abs(offset[v]));
    }
    int k = 0;
    while (((largest + ((1 << k) >> 1)) >> k) > 127) ++k;
    mesh.morph_shift[j] = static_cast<uint8_t>(k);
    for (size_t v = mesh.block_end[j]; v < nv; ++v) {
      const int32_t o = offset[v], r = (std::abs(o) + ((1 << k) >> 1)) >> k;
      mesh.morph[v * stride + (j - 1)] = static_cast<int8_t>(o < 0 ? -r : r);
    }
  }
}

}  // namespace terrain::detail
