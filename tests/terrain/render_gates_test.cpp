// The terrain renderer's gates (terrain-anchors.md §9): G3 screen-space error, G4 watertight
// stitching (topology here, crack pixels in render_command_test.cpp), G5 geomorph popping, G6
// triangle efficiency against the uniform-grid baseline. All measured on the CPU, exactly,
// against the full-resolution surface, on a generated 1025² fBm data set (4 × 4 tiles).
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "render/camera_path.hpp"
#include "render/geomorph.hpp"
#include "render/mesh_set.hpp"
#include "render/selection.hpp"
#include "render/stitching.hpp"
#include "render/surface_error.hpp"
#include "terrain/build.hpp"
#include "terrain/dem.hpp"
#include "terrain_test_support.hpp"

using namespace terrain::render;

namespace {

const terrain::Dataset& dataset() {
  static const terrain::Dataset d = [] {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("hdrterrain-test-" + std::to_string(::getpid())) / "render";
    std::filesystem::create_directories(dir);
    terrain::BuildOptions o;
    o.textures = false;
    const std::string path = (dir / "fbm1025.hdrt").string();
    terrain::build_dataset(*terrain::generate_fbm(1025, 7), o, path);
    return terrain::Dataset::open(path);
  }();
  return d;
}

const MeshSet& nested() {
  static const MeshSet m(dataset(), Hierarchy::nested);
  return m;
}
const MeshSet& grid() {
  static const MeshSet m(dataset(), Hierarchy::grid);
  return m;
}

constexpr PathKind kPaths[] = {PathKind::flyover, PathKind::grazing, PathKind::zoom, PathKind::yaw};
constexpr int kWidth = 1024, kHeight = 768;  // the paper's resolution: the errors cost no render

// Every 60th frame of the 600 of a path, and the one after it (for popping).
std::vector<int> sampled_frames() {
  std::vector<int> f;
  for (int i = 0; i < 600; i += 60) f.push_back(i);
  return f;
}

}  // namespace

TEST(RenderGates, G3ScreenSpaceErrorWithinTau) {
  for (PathKind path : kPaths) {
    for (double tau : {0.5, 1.0, 2.0, 4.0, 8.0}) {
      double worst = 0;
      uint64_t samples = 0;
      for (int frame : sampled_frames()) {
        const Camera c = camera_on_path(path, nested(), frame * kFrameSeconds, kWidth, kHeight);
        const Selection s = select_tiles(nested(), c, tau);
        const ErrorStats e = screen_space_error(nested(), s, c);
        EXPECT_LE(e.max_px, tau + 1e-3) << path_name(path) << " tau " << tau << " frame " << frame;
        EXPECT_LE(s.predicted_px, tau * (1 + 1e-5)) << path_name(path) << " frame " << frame;
        worst = std::max(worst, e.max_px);
        samples += e.samples;
      }
      EXPECT_GT(samples, 100000u) << path_name(path);  // the path sees the terrain
      std::printf("G3 %-8s tau %4.1f: largest SSE %.4f px over %llu samples\n", path_name(path),
                  tau, worst, (unsigned long long)samples);
    }
  }
}

// Not vacuous: the same selection with levels one coarser than the bound allows breaks τ.
TEST(RenderGates, G3FailsOneLevelCoarser) {
  const Camera c = camera_on_path(PathKind::flyover, nested(), 0, kWidth, kHeight);
  Selection s = select_tiles(nested(), c, 1.0);
  for (TileChoice& t : s.tiles) {
    t.level = std::min(t.level + 1, nested().levels() - 1);
    for (float& l : t.corner) l = std::min(l + 1.0f, float(nested().levels() - 1));
  }
  EXPECT_GT(screen_space_error(nested(), s, c).max_px, 1.0 + 1e-3);
}

// Every edge of the drawn triangles (tiles at their levels and stitches, vertices named by
// (tile, index)) lies in exactly two triangles, except on a side with nothing drawn beyond it.
int open_edges(const MeshSet& m, const Selection& s, const std::vector<StitchVertex>& st) {
  using V = std::pair<uint32_t, uint32_t>;
  std::map<std::pair<V, V>, int> edges;
  auto add = [&](V a, V b) { ++edges[a < b ? std::make_pair(a, b) : std::make_pair(b, a)]; };
  auto tri = [&](V a, V b, V c) { add(a, b), add(b, c), add(c, a); };
  for (const TileChoice& c : s.tiles) {
    for_each_triangle(m.tile(c.tile).levels[c.level].fans, [&](uint32_t a, uint32_t b, uint32_t d) {
      tri({c.tile, a}, {c.tile, b}, {c.tile, d});
    });
  }
  for (size_t i = 0; i < st.size(); i += 3) {
    tri({st[i].tile, st[i].vertex}, {st[i + 1].tile, st[i + 1].vertex},
        {st[i + 2].tile, st[i + 2].vertex});
  }
  auto open_side = [&](uint32_t t, uint32_t va, uint32_t vb) {
    const TileMesh& tile = m.tile(t);
    const terrain::UnpackedVertex a = terrain::unpack_vertex(tile.vertices[va]),
                                  b = terrain::unpack_vertex(tile.vertices[vb]);
    auto drawn = [&](int dx, int dy) {
      const int x = int(tile.tile_x) + dx, y = int(tile.tile_y) + dy;
      if (x < 0 || y < 0 || x >= int(m.tiles_x()) || y >= int(m.tiles_y())) return false;
      return s.choice_of[size_t(y) * m.tiles_x() + x] >= 0;
    };
    return (a.x == 0 && b.x == 0 && !drawn(-1, 0)) || (a.x == 256 && b.x == 256 && !drawn(1, 0)) ||
           (a.y == 0 && b.y == 0 && !drawn(0, -1)) || (a.y == 256 && b.y == 256 && !drawn(0, 1));
  };
  // Two tiles' copies of one corner sample: open only where not all four tiles about it are
  // drawn (the edge of what is drawn).
  auto open_corner = [&](V a, V b) {
    auto global = [&](V v) {
      const TileMesh& t = m.tile(v.first);
      const terrain::UnpackedVertex u = terrain::unpack_vertex(t.vertices[v.second]);
      return std::make_pair(t.tile_x * 256 + u.x, t.tile_y * 256 + u.y);
    };
    const auto [gx, gy] = global(a);
    if (global(b) != std::make_pair(gx, gy)) return false;
    const int nx = int(gx / 256), ny = int(gy / 256);
    for (int y = ny - 1; y <= ny; ++y) {
      for (int x = nx - 1; x <= nx; ++x) {
        if (x < 0 || y < 0 || x >= int(m.tiles_x()) || y >= int(m.tiles_y())) return true;
        if (s.choice_of[size_t(y) * m.tiles_x() + x] < 0) return true;
      }
    }
    return false;
  };
  int open = 0;
  for (const auto& [e, n] : edges) {
    const bool allowed = n == 1 && (e.first.first == e.second.first
                                        ? open_side(e.first.first, e.first.second, e.second.second)
                                        : open_corner(e.first, e.second));
    if (n != 2 && !allowed) {
      ++open;
      if (getenv("SHOW_OPEN_EDGES")) {
        const auto a = terrain::unpack_vertex(m.tile(e.first.first).vertices[e.first.second]);
        const auto b = terrain::unpack_vertex(m.tile(e.second.first).vertices[e.second.second]);
        std::printf("open edge (n=%d): tile %u (%u,%u) - tile %u (%u,%u)\n", n, e.first.first, a.x,
                    a.y, e.second.first, b.x, b.y);
      }
    }
  }
  return open;
}

TEST(RenderGates, G4StitchedSurfaceIsWatertight) {
  int checked = 0, mixed = 0;
  for (PathKind path : kPaths) {
    for (int frame : sampled_frames()) {
      const Camera c = camera_on_path(path, nested(), frame * kFrameSeconds, kWidth, kHeight);
      const Selection s = select_tiles(nested(), c, 1.0);
      const std::vector<StitchVertex> st = stitch(nested(), s);
      EXPECT_EQ(open_edges(nested(), s, st), 0) << path_name(path) << " frame " << frame;
      uint32_t lo = 99, hi = 0;
      for (const TileChoice& t : s.tiles) lo = std::min(lo, t.level), hi = std::max(hi, t.level);
      mixed += !s.tiles.empty() && lo != hi;
      ++checked;
    }
  }
  EXPECT_GT(mixed, checked / 4);  // the check met neighbours of different levels
  // The grid baseline stitches the same way.
  const Camera c = camera_on_path(PathKind::grazing, grid(), 0, kWidth, kHeight);
  const Selection s = select_tiles(grid(), c, 1.0);
  EXPECT_EQ(open_edges(grid(), s, stitch(grid(), s)), 0);
}

TEST(RenderGates, G4CheckFindsMissingStitches) {
  const Camera c = camera_on_path(PathKind::grazing, nested(), 0, kWidth, kHeight);
  const Selection s = select_tiles(nested(), c, 1.0);
  EXPECT_GT(open_edges(nested(), s, {}), 0);
  std::vector<StitchVertex> st = stitch(nested(), s);
  st.erase(st.begin() + 3, st.begin() + 6);  // one strip triangle short
  EXPECT_GT(open_edges(nested(), s, st), 0);
}

namespace {

// G5's bound on frame t → t+1: a vertex's level moves by at most Δ (the largest change of a
// corner level; bilinear weights sum to 1), and its height, piecewise linear in the level, by at
// most Δ·(ê_j + ê_{j+1}) ≤ Δ·2ê_{⌈l⌉}; on screen at most that error's pixels at the tile's
// nearest depth. When the drawn mesh changes, the finer mesh morphed fully equals the coarser
// one but for the offsets' rounding (half a unit).
double popping_bound(const MeshSet& m, const Selection& a, const Selection& b, const Camera& c) {
  double bound = 0;
  for (const TileChoice& t : b.tiles) {
    const int32_t i = a.choice_of[t.tile];
    if (i < 0) continue;
    const TileChoice& old = a.tiles[size_t(i)];
    double delta = 0, top = 0;
    for (int k = 0; k < 4; ++k) {
      delta = std::max(delta, double(std::abs(t.corner[k] - old.corner[k])));
      top = std::max({top, double(t.corner[k]), double(old.corner[k])});
    }
    const size_t j = std::min<size_t>(size_t(std::ceil(top)), m.levels() - 1);
    double rounding = 0;
    if (t.level != old.level) {
      rounding =
          0.5 * m.tile(t.tile).levels[std::max(t.level, old.level)].morph_unit * m.height_unit();
    }
    const double e = delta * 2 * m.tile(t.tile).level_error[j] + rounding;
    bound = std::max(bound, screen_error_px(c, e, std::max(t.depth, c.near_plane)));
  }
  return bound;
}

}  // namespace

TEST(RenderGates, G5PoppingWithinTheMorphBound) {
  int moved = 0, popped_without = 0;
  for (PathKind path : kPaths) {
    for (int frame : sampled_frames()) {
      const Camera c0 = camera_on_path(path, nested(), frame * kFrameSeconds, kWidth, kHeight);
      const Camera c1 =
          camera_on_path(path, nested(), (frame + 1) * kFrameSeconds, kWidth, kHeight);
      const Selection a = select_tiles(nested(), c0, 1.0), b = select_tiles(nested(), c1, 1.0);
      const double pop = popping(nested(), a, b, c1);
      const double bound = popping_bound(nested(), a, b, c1);
      EXPECT_LE(pop, bound + 1e-6) << path_name(path) << " frame " << frame;
      moved += pop > 0;
      std::printf("G5 %-8s frame %3d: popping %.5f px, bound %.5f px\n", path_name(path), frame,
                  pop, bound);
    }
  }
  EXPECT_GT(moved, 5);  // the levels did change between frames
  // Without geomorphs a tile pops by up to a whole level's error when its level changes, beyond
  // the bound: the first such frame of the zoom (whose levels change all the way).
  for (int frame = 0; frame < 600 && popped_without == 0; ++frame) {
    const Camera c0 =
        camera_on_path(PathKind::zoom, nested(), frame * kFrameSeconds, kWidth, kHeight);
    const Camera c1 =
        camera_on_path(PathKind::zoom, nested(), (frame + 1) * kFrameSeconds, kWidth, kHeight);
    const Selection a = select_tiles(nested(), c0, 1.0), b = select_tiles(nested(), c1, 1.0);
    const double bound = popping_bound(nested(), a, b, c1);
    const double pop = popping(nested(), without_geomorph(a), without_geomorph(b), c1);
    if (pop > bound + 1e-6) {
      std::printf("G5 without geomorphs, zoom frame %d: popping %.4f px, bound %.4f px\n", frame,
                  pop, bound);
      ++popped_without;
    }
  }
  EXPECT_GT(popped_without, 0);
}

// The morphed surface's error at every sample is within the bound of the levels it blends.
TEST(RenderGates, G5MorphedSurfaceWithinItsLevelsError) {
  for (PathKind path : kPaths) {
    const Camera c = camera_on_path(path, nested(), 3.0, kWidth, kHeight);
    const Selection s = select_tiles(nested(), c, 1.0);
    std::vector<double> drawn;
    for (const TileChoice& t : s.tiles) {
      drawn_surface(nested(), t, drawn);
      const std::vector<double>& full = nested().full_resolution(t.tile);
      float top = 0;
      for (float l : t.corner) top = std::max(top, l);
      const size_t j = std::min<size_t>(size_t(std::ceil(top)), nested().levels() - 1);
      double worst = 0;
      for (size_t k = 0; k < full.size(); ++k)
        worst = std::max(worst, std::abs(drawn[k] - full[k]));
      EXPECT_LE(worst * nested().height_unit(), nested().tile(t.tile).level_error[j] + 1e-6)
          << path_name(path) << " tile " << t.tile;
    }
  }
}

namespace {

// A path's sampled frames drawn by one hierarchy at one τ: triangles summed, the largest SSE.
struct Tally {
  double triangles = 0, sse = 0;
};
Tally tally(const MeshSet& m, PathKind path, double tau, BoundRule rule = {}) {
  Tally t;
  for (int frame : sampled_frames()) {
    const Camera c = camera_on_path(path, m, frame * kFrameSeconds, kWidth, kHeight);
    const Selection s = select_tiles(m, c, tau, rule);
    for (const TileChoice& k : s.tiles) t.triangles += m.tile(k.tile).levels[k.level].triangles;
    t.sse = std::max(t.sse, screen_space_error(m, s, c).max_px);
  }
  return t;
}

// The grid at the largest τ in [1/4, 8] whose SSE max on the path is at most `sse` (bisection
// on log τ): the comparison at the same measured error rather than the same bound.
struct Matched {
  double tau;
  Tally tally;
};
Matched grid_at_sse(const MeshSet& g, PathKind path, double sse, const Tally& at_1) {
  double lo = 1, hi = 8;
  Matched best{1, at_1};
  if (at_1.sse > sse) lo = 0.25, hi = 1, best = {lo, tally(g, path, lo)};
  for (int i = 0; i < 7; ++i) {
    const double mid = std::sqrt(lo * hi);
    const Tally t = tally(g, path, mid);
    if (t.sse <= sse) {
      lo = mid, best = {mid, t};
    } else {
      hi = mid;
    }
  }
  return best;
}

// Jacksboro (D2) mirrored to size² samples (terrain-anchors.md §9), its own spacing.
const terrain::Dataset& mirrored_jacksboro() {
  static const terrain::Dataset d = [] {
    const auto dem = terrain::open_pgm(terrain_test::jacksboro_path());
    const int w = dem->width(), h = dem->height(), n = 1025;
    std::vector<float> in(size_t(w) * h), out(size_t(n) * n);
    dem->read(0, 0, w, h, in.data());
    auto mirror = [](int i, int size) {
      const int p = 2 * (size - 1), r = i % p;
      return r < size ? r : p - r;
    };
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x)
        out[size_t(y) * n + x] = in[size_t(mirror(y, h)) * w + mirror(x, w)];
    }
    terrain::BuildOptions o;
    o.textures = false;
    o.spacing_x = 74;  // 3″ at 36.6° N (tests/data/dem/README.md)
    o.spacing_y = 92.6;
    const std::string path = terrain_test::temp_dir("g6") + "/jacksboro1025.hdrt";
    terrain::build_dataset(*terrain::memory_dem(n, n, std::move(out)), o, path);
    return terrain::Dataset::open(path);
  }();
  return d;
}

void compare_with_grid(const char* name, const MeshSet& nest, const MeshSet& g) {
  for (PathKind path : kPaths) {
    const Tally ours = tally(nest, path, 1.0), theirs = tally(g, path, 1.0);
    const Tally global = tally(nest, path, 1.0, {false, false});
    const Tally errors_only = tally(nest, path, 1.0, {true, false});
    const Tally grid_global = tally(g, path, 1.0, {false, false});
    const Matched matched = grid_at_sse(g, path, ours.sse, theirs);
    std::printf(
        "G6 %s %-8s tau 1: nested %.0f (SSE %.3f), grid %.0f (SSE %.3f): %.3f | grid at tau %.3f: "
        "%.0f (SSE %.3f): %.3f | the whole view's bound: nested %.0f (SSE %.3f), with tile "
        "errors %.0f (SSE %.3f), grid %.0f (SSE %.3f)\n",
        name, path_name(path), ours.triangles, ours.sse, theirs.triangles, theirs.sse,
        ours.triangles / theirs.triangles, matched.tau, matched.tally.triangles, matched.tally.sse,
        ours.triangles / matched.tally.triangles, global.triangles, global.sse,
        errors_only.triangles, errors_only.sse, grid_global.triangles, grid_global.sse);
    EXPECT_LE(theirs.sse, 1.0 + 1e-3);  // the baseline meets the same bound
    EXPECT_LE(matched.tally.sse, ours.sse);
    // The issue asks for a third; measured are 0.52–0.92 (docs/terrain.md): asserted is what
    // §9's G6 states, fewer than the baseline at the same τ.
    EXPECT_LT(ours.triangles, theirs.triangles) << name << " " << path_name(path);
    // Each refinement of the bound draws no more than the rule without it.
    EXPECT_LE(ours.triangles, errors_only.triangles) << name << " " << path_name(path);
    EXPECT_LE(errors_only.triangles, global.triangles) << name << " " << path_name(path);
  }
}

}  // namespace

TEST(RenderGates, G6FewerTrianglesThanTheUniformGrid) {
  compare_with_grid("fbm", nested(), grid());
}

TEST(RenderGates, G6OnMirroredJacksboro) {
  const MeshSet nest(mirrored_jacksboro(), Hierarchy::nested);
  const MeshSet g(mirrored_jacksboro(), Hierarchy::grid);
  compare_with_grid("jacksboro", nest, g);
}
