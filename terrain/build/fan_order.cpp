// Each level's mesh as triangle fans in depth-first Hilbert order (the paper's P-order: a
// space-filling curve, so consecutive fans share an edge's vertices), and the vertex buffer in
// blocks coarse to fine: a vertex is numbered when the coarsest level that uses it is emitted,
// so level i uses exactly the first block_end[i] vertices.
#include <algorithm>
#include <mutex>

#include "tile_mesh.hpp"

namespace terrain::detail {
namespace {

int hilbert_index(int n, int x, int y) {
  int d = 0;
  for (int s = n / 2; s > 0; s /= 2) {
    const int rx = (x & s) > 0, ry = (y & s) > 0;
    d += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

// For every node above the last depth, its children (bit 0: x, bit 1: y) in Hilbert order.
const std::vector<std::array<uint8_t, 4>>& child_order() {
  static const std::vector<std::array<uint8_t, 4>> table = [] {
    std::vector<std::array<uint8_t, 4>> t(node_offset(kDepths - 1));
    for (int d = 0; d + 1 < kDepths; ++d) {
      const int n = 1 << d;
      for (int gy = 0; gy < n; ++gy)
        for (int gx = 0; gx < n; ++gx) {
          std::array<uint8_t, 4> k = {0, 1, 2, 3};
          std::sort(k.begin(), k.end(), [&](uint8_t a, uint8_t b) {
            return hilbert_index(2 * n, 2 * gx + (a & 1), 2 * gy + (a >> 1)) <
                   hilbert_index(2 * n, 2 * gx + (b & 1), 2 * gy + (b >> 1));
          });
          t[node_index(d, gx, gy)] = k;
        }
    }
    return t;
  }();
  return table;
}

struct Emitter {
  const TileSamples& tile;
  const Hierarchy& h;
  TileMesh& mesh;
  std::vector<int32_t>& vertex_of;
  int level;
  std::vector<uint32_t>* out;
  float max_error = 0;

  bool split(int d, int gx, int gy) const {
    const int n = 1 << d;
    if (gx < 0 || gy < 0 || gx >= n || gy >= n) return false;
    return h.coarsest_split[node_index(d, gx, gy)] >= level;
  }
  uint32_t vertex(int x, int y) {
    int32_t& v = vertex_of[y * kN + x];
    if (v < 0) {
      v = static_cast<int32_t>(mesh.xy.size());
      mesh.xy.push_back({static_cast<uint16_t>(x), static_cast<uint16_t>(y)});
    }
    return static_cast<uint32_t>(v);
  }
  void node(int d, int gx, int gy) {
    const bool is_split = split(d, gx, gy);
    if (is_split && d + 1 < kDepths) {
      for (uint8_t k : child_order()[node_index(d, gx, gy)])
        node(d + 1, 2 * gx + (k & 1), 2 * gy + (k >> 1));
      return;
    }
    const int s = static_cast<int>(kTileCells) >> d, x0 = gx * s, y0 = gy * s, x1 = x0 + s,
              y1 = y0 + s, cx = x0 + s / 2, cy = y0 + s / 2;
    if (!out->empty()) out->push_back(kPrimitiveRestart);
    if (const int k = is_split ? -1 : h.diagonal_leaf(level, d, gx, gy); k >= 0) {
      // Two triangles, a fan about the diagonal's first end, in the rim's order.
      const std::array<std::array<int, 2>, 4> rim = {{{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}}};
      for (int i = 0; i < 4; ++i) out->push_back(vertex(rim[(i + k) % 4][0], rim[(i + k) % 4][1]));
      max_error = std::max(max_error, static_cast<float>(h.diagonal[node_index(d, gx, gy)]) *
                                          static_cast<float>(h.step) / static_cast<float>(s));
      mesh.triangles[level] += 2;
      return;
    }
    // A leaf, or a split 2-cell node, which is its full 9-vertex fan.
    if (!is_split) max_error = std::max(max_error, h.error_as_leaf(level, d, gx, gy));
    const bool west = is_split || split(d, gx - 1, gy), south = is_split || split(d, gx, gy + 1),
               east = is_split || split(d, gx + 1, gy), north = is_split || split(d, gx, gy - 1);
    out->push_back(vertex(cx, cy));
    const uint32_t first = vertex(x0, y0);
    out->push_back(first);
    uint32_t tris = 0;
    auto rim = [&](bool present, int x, int y) {
      if (!present) return;
      out->push_back(vertex(x, y));
      ++tris;
    };
    rim(west, x0, cy);
    rim(true, x0, y1);
    rim(south, cx, y1);
    rim(true, x1, y1);
    rim(east, x1, cy);
    rim(true, x1, y0);
    rim(north, cx, y0);
    out->push_back(first);
    mesh.triangles[level] += tris + 1;
  }
};

}  // namespace

TileMesh emit_mesh(const TileSamples& tile, const Hierarchy& h) {
  TileMesh mesh;
  const int levels = h.levels;
  mesh.block_end.assign(levels, 0);
  mesh.indices.assign(levels, {});
  mesh.triangles.assign(levels, 0);
  mesh.max_error.assign(levels, 0);
  std::vector<int32_t> vertex_of(kN * kN, -1);
  for (int level = levels - 1; level >= 0; --level) {
    Emitter e{tile, h, mesh, vertex_of, level, &mesh.indices[level]};
    e.node(0, 0, 0);
    mesh.block_end[level] = static_cast<uint32_t>(mesh.xy.size());
    mesh.max_error[level] = e.max_error;
  }
  for (int k = 0; k <= static_cast<int>(kTileCells); ++k) {
    auto add = [&](int side, int x, int y) {
      if (vertex_of[y * kN + x] >= 0) mesh.border[side].push_back(vertex_of[y * kN + x]);
    };
    add(0, 0, k);
    add(1, kTileCells, k);
    add(2, k, 0);
    add(3, k, kTileCells);
  }
  compute_morph(tile, h, mesh);
  return mesh;
}

}  // namespace terrain::detail
