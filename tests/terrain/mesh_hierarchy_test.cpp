// G1 and G2 (terrain-anchors.md §9) on the real DEM and on terrains made to break a mesher:
// every level of every tile rasterised from the file alone and compared with every sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "terrain_test_support.hpp"

namespace {

using namespace terrain_test;

// Meshes only: the textures have their own tests (texture_test.cpp).
terrain::Dataset build(const terrain::DemSource& dem, terrain::BuildOptions o,
                       const std::string& name) {
  const std::string path = temp_dir(name) + "/terrain.hdrt";
  o.textures = false;
  terrain::build_dataset(dem, o, path);
  return terrain::Dataset::open(path);
}

// Every level of every tile: G1 (L-infinity <= e_i after quantisation, over all 257² samples
// including the overlap and padding), G2 (structure), nesting of blocks, geomorph targets
// against the rasterised coarser level, and the border lists.
void check_dataset(const terrain::Dataset& set, const terrain::DemSource& dem, double scale,
                   float fill = 0) {
  const terrain::DatasetHeader& h = set.header();
  for (uint32_t i = 0; i < h.tile_count; ++i) {
    const terrain::TileView t = set.tile(i);
    SCOPED_TRACE("tile " + std::to_string(h.first_tile + i));
    const std::vector<double> units =
        expected_units(dem, t.header->tile_x, t.header->tile_y, scale, fill);
    std::vector<LevelCheck> levels;
    for (uint32_t l = 0; l < h.levels; ++l) {
      levels.push_back(check_level(t, l, units));
      const LevelCheck& c = levels.back();
      SCOPED_TRACE("level " + std::to_string(l));
      EXPECT_TRUE(c.failures.empty()) << c.failures.front();
      const double e = (1 << l) - 1;
      EXPECT_LE(c.max_error_quantised, e + 1e-9);
      EXPECT_LE(c.max_error_source, e + t.header->max_quantisation_error + 1e-6);
      EXPECT_LE(t.levels[l].max_error, e);
      EXPECT_EQ(c.triangles, t.levels[l].triangle_count);
      if (l > 0) {
        EXPECT_LE(t.levels[l].block_end, t.levels[l - 1].block_end);  // V_{i+1} ⊆ V_i
      }
    }
    // Geomorph offsets: a vertex not in M_j moves to M_j's height where it lies.
    const uint32_t stride = h.levels - 1;
    for (uint32_t j = 1; j < h.levels; ++j) {
      const double tolerance = 0.5 + ((1 << t.levels[j].morph_shift) >> 1) + 1e-9;
      for (uint32_t k = 0; k < t.vertices.size(); ++k) {
        const terrain::UnpackedVertex v = terrain::unpack_vertex(t.vertices[k]);
        const int off = t.morph[k * stride + j - 1] * (1 << t.levels[j].morph_shift);
        if (k < t.levels[j].block_end) {
          ASSERT_EQ(off, 0) << "a vertex of M_" << j << " has an offset to it";
          continue;
        }
        ASSERT_NEAR(v.q + off, levels[j].raster[v.y * 257 + v.x], tolerance)
            << "vertex " << k << " to level " << j;
      }
    }
    // Border lists: the finest level's vertices on each side, ordered along it.
    for (int side = 0; side < 4; ++side) {
      std::vector<uint32_t> expect;
      for (uint32_t s = 0; s <= 256; ++s)
        for (uint32_t k = 0; k < t.levels[0].block_end; ++k) {
          const terrain::UnpackedVertex v = terrain::unpack_vertex(t.vertices[k]);
          const uint32_t along = side < 2 ? v.y : v.x, across = side < 2 ? v.x : v.y;
          if (along == s && across == (side % 2 ? 256u : 0u)) expect.push_back(k);
        }
      EXPECT_EQ(std::vector<uint32_t>(t.border[side].begin(), t.border[side].end()), expect);
    }
  }
}

TEST(MeshHierarchy, JacksboroEveryTileEveryLevel) {
  const auto dem = terrain::open_pgm(jacksboro_path());
  check_dataset(build(*dem, {}, "jacksboro"), *dem, 1.0);
}

TEST(MeshHierarchy, CliffsSpikesPlateausNoiseBathymetry) {
  struct Case {
    const char* name;
    std::unique_ptr<terrain::DemSource> dem;
  } cases[] = {{"cliffs", cliffs(300, 257)},
               {"spikes", spikes(257, 300)},
               {"plateaus", plateaus(257, 257)},
               {"noise", noise(257, 257)},
               {"bathymetry", bathymetry(257, 257)}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    check_dataset(build(*c.dem, {}, c.name), *c.dem, 1.0);
  }
}

TEST(MeshHierarchy, GeneratedFbmWithFractionalHeights) {
  const auto dem = terrain::generate_fbm(257, 3);
  terrain::BuildOptions o;
  o.height_unit = 0.25;  // quantisation of the float heights: at most 0.5 unit
  const terrain::Dataset set = build(*dem, o, "fbm");
  EXPECT_GT(set.tile(0).header->max_quantisation_error, 0.1);
  EXPECT_LE(set.tile(0).header->max_quantisation_error, 0.5);
  check_dataset(set, *dem, 4.0);
}

TEST(MeshHierarchy, RangeBeyond14BitsGetsACoarserStep) {
  // 0 .. 4500 m at 0.05 m: 90000 units, which fit 14 bits at step 8 (16383 × 8 >= 90000 > 16383
  // × 4); the errors stay exact against the quantised field.
  const auto dem = cliffs(257, 257);
  terrain::BuildOptions o;
  o.height_unit = 0.05;
  const terrain::Dataset set = build(*dem, o, "step");
  EXPECT_EQ(set.tile(0).header->step, 8u);
  check_dataset(set, *dem, 20.0);
}

// The anti-aliasing rule (off by default): a level does not refine nodes whose vertex spacing is
// below e_i, so the coarse levels get fewer triangles and may exceed e_i; levels whose e_i is at
// most the sample spacing still meet their bound everywhere.
TEST(MeshHierarchy, AntialiasSpacingRuleCapsCoarseLevels) {
  const auto dem = terrain::open_pgm(jacksboro_path());
  terrain::BuildOptions o;
  o.spacing_x = o.spacing_y = 5;  // 5 units between samples
  const terrain::Dataset plain = build(*dem, o, "plain");
  o.antialias = true;
  const terrain::Dataset aa = build(*dem, o, "aa");
  EXPECT_EQ(aa.header().flags & 1, 1u);
  const terrain::TileView a = plain.tile(0), b = aa.tile(0);
  const std::vector<double> units = expected_units(*dem, 0, 0, 1.0);
  for (uint32_t l = 0; l < 3; ++l) {  // e_i = 0, 1, 3 <= 5
    const LevelCheck c = check_level(b, l, units);
    EXPECT_TRUE(c.failures.empty());
    EXPECT_LE(c.max_error_quantised, (1 << l) - 1) << l;
  }
  for (uint32_t l = 6; l < 9; ++l)
    EXPECT_LT(b.levels[l].triangle_count, a.levels[l].triangle_count) << l;
  EXPECT_GT(b.levels[8].max_error, 255);  // the rule's price, stated in the level table
}

// Triangle counts on the Jacksboro 257² crops of terrain-anchors.md §7, beside its exact-L∞
// RTIN counts (a bintree triangulation, which needs about as many triangles as a restricted
// quadtree for the same bound, or fewer: ours must not land far below it).
TEST(MeshHierarchy, JacksboroCropTriangleCountsAgainstRtinBracket) {
  const std::shared_ptr<const terrain::DemSource> dem = terrain::open_pgm(jacksboro_path());
  struct Crop {
    int x, y;
    uint32_t rtin[7];  // e = 0, 1, 3, 7, 15, 31, 63
  } crops[] = {{0, 0, {128304, 117631, 98165, 66667, 31912, 12282, 4191}},
               {146, 87, {127379, 115679, 94889, 62597, 29726, 11283, 3553}}};
  for (const Crop& c : crops) {
    const auto crop = terrain::crop_dem(dem, c.x, c.y, 257, 257);
    const terrain::Dataset set = build(*crop, {}, "crop" + std::to_string(c.x));
    const terrain::TileView t = set.tile(0);
    for (int l = 0; l < 7; ++l) {
      const uint32_t ours = t.levels[l].triangle_count;
      std::printf("crop (%d,%d) e=%2d: ours %6u  exact RTIN %6u  ratio %.2f\n", c.x, c.y,
                  (1 << l) - 1, ours, c.rtin[l], double(ours) / c.rtin[l]);
      EXPECT_GE(ours, c.rtin[l] * 0.98) << "far below an exact L-infinity bintree: broken errors?";
      // Leaves drawn as two triangles where that meets e_i bring the coarse levels to 1.31–1.44×
      // the bracket (fans about every leaf's centre alone: 1.87–2.09× at e >= 15).
      if (l >= 3) {
        EXPECT_LE(ours, c.rtin[l] * 1.5) << "e = " << (1 << l) - 1;
      }
    }
  }
}

}  // namespace
