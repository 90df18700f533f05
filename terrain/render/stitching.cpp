#include "render/stitching.hpp"

namespace terrain::render {

namespace {

// Zips p (tile tp) and q (tile tq), both ordered along the side; `along` reads a vertex's
// coordinate along it.
template <typename Along>
void zip(const TileMesh& a, uint32_t ta, const std::vector<uint32_t>& p, const TileMesh& b,
         uint32_t tb, const std::vector<uint32_t>& q, Along along, std::vector<StitchVertex>& out) {
  size_t i = 0, j = 0;
  while (i + 1 < p.size() || j + 1 < q.size()) {
    const bool advance_p =
        j + 1 == q.size() ||
        (i + 1 < p.size() && along(a.vertices[p[i + 1]]) <= along(b.vertices[q[j + 1]]));
    if (advance_p) {
      out.insert(out.end(), {{ta, p[i]}, {ta, p[i + 1]}, {tb, q[j]}});
      ++i;
    } else {
      out.insert(out.end(), {{tb, q[j]}, {tb, q[j + 1]}, {ta, p[i]}});
      ++j;
    }
  }
}

uint32_t along_x(PackedVertex v) {
  return unpack_vertex(v).x;
}
uint32_t along_y(PackedVertex v) {
  return unpack_vertex(v).y;
}

}  // namespace

std::vector<StitchVertex> stitch(const MeshSet& m, const Selection& s) {
  std::vector<StitchVertex> out;
  auto drawn = [&](uint32_t tx, uint32_t ty) -> const TileChoice* {
    if (tx >= m.tiles_x() || ty >= m.tiles_y()) return nullptr;
    const int32_t i = s.choice_of[ty * m.tiles_x() + tx];
    return i < 0 ? nullptr : &s.tiles[size_t(i)];
  };
  auto border = [&](const TileChoice& c, Side side) -> const std::vector<uint32_t>& {
    return m.tile(c.tile).levels[c.level].border[side];
  };
  for (const TileChoice& a : s.tiles) {
    const TileMesh& ta = m.tile(a.tile);
    const uint32_t x = ta.tile_x, y = ta.tile_y;
    const TileChoice* east = drawn(x + 1, y);
    const TileChoice* south = drawn(x, y + 1);
    const TileChoice* south_east = drawn(x + 1, y + 1);
    if (east) {
      zip(ta, a.tile, border(a, kEast), m.tile(east->tile), east->tile, border(*east, kWest),
          along_y, out);
    }
    if (south) {
      zip(ta, a.tile, border(a, kSouth), m.tile(south->tile), south->tile, border(*south, kNorth),
          along_x, out);
    }
    // The corner where a (north-west), east, south-east and south meet, in that cyclic order.
    std::vector<StitchVertex> ring;
    ring.push_back({a.tile, border(a, kEast).back()});
    if (east) ring.push_back({east->tile, border(*east, kWest).back()});
    if (south_east) ring.push_back({south_east->tile, border(*south_east, kWest).front()});
    if (south) ring.push_back({south->tile, border(*south, kEast).front()});
    for (size_t k = 2; k < ring.size(); ++k) out.insert(out.end(), {ring[0], ring[k - 1], ring[k]});
  }
  // The corner whose north-west tile is not drawn but whose other three are.
  for (const TileChoice& c : s.tiles) {
    const TileMesh& t = m.tile(c.tile);
    if (t.tile_x == 0 || t.tile_y == 0 || drawn(t.tile_x - 1, t.tile_y - 1)) continue;
    const TileChoice* west = drawn(t.tile_x - 1, t.tile_y);   // south-west of the corner
    const TileChoice* north = drawn(t.tile_x, t.tile_y - 1);  // north-east of the corner
    if (west && north) {
      out.insert(out.end(), {{north->tile, border(*north, kWest).back()},
                             {c.tile, border(c, kWest).front()},
                             {west->tile, border(*west, kEast).front()}});
    }
  }
  return out;
}

}  // namespace terrain::render
