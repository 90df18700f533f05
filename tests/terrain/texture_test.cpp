// The pre-lit textures: the lighting model's values, the Lanczos filter's invariants, tiles
// without seams at the levels the margin covers, DXT1 through libsquish, the file's section.
#include <gtest/gtest.h>
#include <squish.h>

#include <cmath>

#include "terrain/texture.hpp"
#include "terrain_test_support.hpp"

namespace {

using namespace terrain_test;

TEST(Texture, ShadingFollowsTheStatedModel) {
  terrain::TextureOptions o;  // sun at azimuth 315 (north-west), elevation 45
  const float flat[4] = {0, 0, 0, 0};
  const std::array<float, 3> c = terrain::shade_cell(flat, 10, 10, o);
  // Flat ground at 0 m: the ramp's (70, 120, 60) under 0.3 + 0.7 sin 45°.
  const float light = 0.3f + 0.7f * std::sqrt(0.5f);
  EXPECT_NEAR(c[0], 70 * light, 1e-3);
  EXPECT_NEAR(c[1], 120 * light, 1e-3);
  EXPECT_NEAR(c[2], 60 * light, 1e-3);
  // A slope facing the sun squarely (normal = the sun's direction: rising 1 m per m towards the
  // south-east, i.e. dz/dx = +sqrt(.5), dz/dsouth = +sqrt(.5)): full light, rock-free under 50°...
  // its slope is 45°, so the rock blend is (45 − 30)/20 = 0.75.
  const double g = std::sqrt(0.5) * 10;  // height change over one 10 m cell
  const float facing[4] = {0, float(g), float(g), float(2 * g)};  // NW, NE, SW, SE
  const std::array<float, 3> f = terrain::shade_cell(facing, 10, 10, o);
  const float ramp_r = 70 + (float(g) / 300) * (110 - 70);  // mean height g m
  EXPECT_NEAR(f[0], ramp_r + 0.75f * (120 - ramp_r), 0.05);
  const float away[4] = {float(2 * g), float(g), float(g), 0};
  EXPECT_LT(terrain::shade_cell(away, 10, 10, o)[0], 0.31f * 120);  // ambient only
}

TEST(Texture, LanczosKeepsConstantsAndLinearRamps) {
  const std::array<double, 8> w = terrain::lanczos_weights();
  double sum = 0;
  for (int t = 0; t < 8; ++t) {
    sum += w[t];
    EXPECT_DOUBLE_EQ(w[t], w[7 - t]);
  }
  EXPECT_NEAR(sum, 1, 1e-15);
  EXPECT_LT(w[0], 0);  // Lanczos' negative lobe at ±1.75
  EXPECT_GT(w[3], 0);
  terrain::TextureLevel in;
  in.size = 64;
  in.margin = 12;
  const int n = in.size + 2 * in.margin;
  in.rgb.resize(n * n * 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      in.rgb[(y * n + x) * 3 + 0] = 100;
      in.rgb[(y * n + x) * 3 + 1] = 3.f * (x - in.margin) + 0.5f;  // the value at texel centres
      in.rgb[(y * n + x) * 3 + 2] = 2.f * (y - in.margin);
    }
  const terrain::TextureLevel out = terrain::lanczos_half(in);
  EXPECT_EQ(out.size, 32);
  EXPECT_EQ(out.margin, 4);
  for (int y = -4; y < 36; ++y)
    for (int x = -4; x < 36; ++x) {
      EXPECT_NEAR(out.at(x, y, 0), 100, 1e-4);
      // A symmetric normalised kernel keeps a linear function at the output centre 2k + 0.5.
      EXPECT_NEAR(out.at(x, y, 1), 3.f * (2 * x + 0.5f) + 0.5f, 1e-3);
      EXPECT_NEAR(out.at(x, y, 2), 2.f * (2 * y + 0.5f), 1e-3);
    }
}

// A tile's texture levels 0..5 depend on its neighbours' samples through the margin: the same
// with the DEM cropped just beyond the margin. Level m reads 4 (2^m − 1) level-0 texels beyond
// the tile (4, 12, 28, 60, 124): cropped 43 beyond it, levels 0..3 are unchanged and level 4
// is not.
TEST(Texture, MarginMakesTheFirstSixLevelsSeamless) {
  const std::shared_ptr<const terrain::DemSource> dem = terrain::generate_fbm(513, 8);
  const auto wide = terrain::crop_dem(dem, 0, 0, 256 + 1 + terrain::kTextureMargin + 1, 513);
  const auto narrow = terrain::crop_dem(dem, 0, 0, 300, 513);
  const terrain::TextureOptions o;
  auto chain = [&](const terrain::DemSource& d) {
    std::vector<terrain::TextureLevel> levels{terrain::prelit_level0(d, 0, 0, 1, {}, 0, 10, 10, o)};
    while (levels.back().size > 1) levels.push_back(terrain::lanczos_half(levels.back()));
    return levels;
  };
  const auto a = chain(*dem), b = chain(*wide), c = chain(*narrow);
  ASSERT_EQ(a.size(), 9u);
  auto same = [](const terrain::TextureLevel& p, const terrain::TextureLevel& q) {
    for (int y = 0; y < p.size; ++y)
      for (int x = 0; x < p.size; ++x)
        for (int k = 0; k < 3; ++k)
          if (p.at(x, y, k) != q.at(x, y, k)) return false;
    return true;
  };
  for (int m = 0; m < 9; ++m) EXPECT_TRUE(same(a[m], b[m])) << "level " << m;
  for (int m = 0; m <= 3; ++m) EXPECT_TRUE(same(a[m], c[m])) << "level " << m;
  EXPECT_FALSE(same(a[4], c[4]));
  // Across the seam: tile (0, 0)'s margin texels at each level are tile (1, 0)'s own.
  std::vector<terrain::TextureLevel> right{terrain::prelit_level0(*dem, 1, 0, 1, {}, 0, 10, 10, o)};
  while (right.back().size > 1) right.push_back(terrain::lanczos_half(right.back()));
  for (int m = 0; m < 5; ++m) {
    ASSERT_GT(a[m].margin, 0);
    for (int y = 0; y < a[m].size; ++y)
      for (int x = 0; x < a[m].margin; ++x)
        ASSERT_EQ(a[m].at(a[m].size + x, y, 1), right[m].at(x, y, 1)) << "level " << m;
  }
}

TEST(Texture, Dxt1ChainDecodesNearTheTexels) {
  for (int m = 0; m < 9; ++m)
    EXPECT_EQ(terrain::dxt1_bytes(256 >> m), static_cast<uint32_t>(squish::GetStorageRequirements(
                                                 256 >> m, 256 >> m, squish::kDxt1)));
  const auto dem = terrain::open_pgm(jacksboro_path());
  const terrain::TextureOptions o;
  const terrain::TextureLevel l0 = terrain::prelit_level0(*dem, 0, 0, 1, {}, 0, 74, 92.6, o);
  const std::vector<uint8_t> chain = terrain::dxt1_mip_chain(l0, o);
  ASSERT_EQ(chain.size(), terrain::dxt1_chain_bytes(256, 9));
  std::vector<uint8_t> rgba(256 * 256 * 4);
  squish::DecompressImage(rgba.data(), 256, 256, chain.data(), squish::kDxt1);
  double sum = 0, worst = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      for (int c = 0; c < 3; ++c) {
        const double e =
            std::abs(rgba[(y * 256 + x) * 4 + c] - std::clamp(l0.at(x, y, c), 0.f, 255.f));
        sum += e;
        worst = std::max(worst, e);
      }
  const double mean = sum / (256 * 256 * 3);
  std::printf("DXT1 (range fit) on Jacksboro tile 0: mean |error| %.2f, max %.1f of 255\n", mean,
              worst);
  EXPECT_LT(mean, 4.5);  // measured 2.19
  EXPECT_LT(worst, 30);  // measured 14.5
}

TEST(Texture, FileCarriesTheChainOrNot) {
  const auto dem = terrain::generate_fbm(257, 1);
  const std::string dir = temp_dir("file");
  terrain::BuildOptions o;
  terrain::build_dataset(*dem, o, dir + "/t.hdrt");
  o.textures = false;
  terrain::build_dataset(*dem, o, dir + "/n.hdrt");
  const terrain::Dataset t = terrain::Dataset::open(dir + "/t.hdrt"),
                         n = terrain::Dataset::open(dir + "/n.hdrt");
  EXPECT_EQ(t.header().flags & 2, 2u);
  EXPECT_EQ(t.header().texture_size, 256u);
  EXPECT_EQ(t.header().sun_azimuth, 315.f);
  EXPECT_EQ(t.tile(0).texture.size(), 43704u);  // 32768 + 8192 + 2048 + 512 + 128 + 32 + 3 × 8
  EXPECT_EQ(n.header().flags & 2, 0u);
  EXPECT_TRUE(n.tile(0).texture.empty());
  const terrain::TextureLevel l0 = terrain::prelit_level0(*dem, 0, 0, 1, {}, 0, 10, 10, {});
  const std::vector<uint8_t> chain = terrain::dxt1_mip_chain(l0, {});
  EXPECT_TRUE(std::equal(chain.begin(), chain.end(), t.tile(0).texture.begin()));
}

}  // namespace

namespace {

using namespace terrain_test;

// A smooth colour image, display values 0..255.
terrain::ColourImage gradient(int w, int h) {
  terrain::ColourImage im{"gradient", w, h, {}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      im.rgb.push_back(30 + 200.f * x / (w - 1));
      im.rgb.push_back(220 - 180.f * y / (h - 1));
      im.rgb.push_back(static_cast<float>(128 + 60 * std::sin(0.2 * x + 0.15 * y)));
    }
  return im;
}

TEST(ImageTexture, TilesDecodeToTheResampledImage) {
  const int w = 513, h = 433;
  std::vector<float> flat(static_cast<size_t>(w) * h, 100.f);
  const auto dem = terrain::memory_dem(w, h, std::move(flat));
  // 96 x 81 pixels over 512 x 432 cells (both 32:27): 5.33 cells a pixel, not a whole number,
  // so the bilinear weights vary; the second tile row runs 80 cells beyond the DEM.
  const auto image = std::make_shared<terrain::ColourImage>(gradient(96, 81));
  const std::string dir = temp_dir("image");
  terrain::BuildOptions o;
  o.texture.image = image;
  terrain::build_dataset(*dem, o, dir + "/t.hdrt");
  const terrain::Dataset d = terrain::Dataset::open(dir + "/t.hdrt");
  ASSERT_EQ(d.header().tiles_x, 2u);
  ASSERT_EQ(d.header().tiles_y, 2u);
  double sum = 0, worst = 0;
  size_t count = 0;
  std::vector<uint8_t> rgba(256 * 256 * 4);
  for (uint32_t t = 0; t < 4; ++t) {
    const int tx = static_cast<int>(t % 2), ty = static_cast<int>(t / 2);
    squish::DecompressImage(rgba.data(), 256, 256, d.tile(t).texture.data(), squish::kDxt1);
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) {
        // Beyond the DEM the cells clamp to its edge, as the mesh's samples do.
        const int cx = std::min(tx * 256 + x, w - 2), cy = std::min(ty * 256 + y, h - 2);
        for (int c = 0; c < 3; ++c) {
          const double e =
              std::abs(rgba[(y * 256 + x) * 4 + c] - image_rule(*image, w - 1, h - 1, cx, cy, c));
          sum += e;
          worst = std::max(worst, e);
          ++count;
        }
      }
  }
  const double mean = sum / count;
  std::printf("DXT1 (range fit) of a 96x81 image over 512x432 cells: mean |error| %.2f, max %.1f\n",
              mean, worst);
  // Measured 1.22 and 5.4: twice those, inside Dxt1ChainDecodesNearTheTexels' 4.5 and 30.
  EXPECT_LT(mean, 2.5);
  EXPECT_LT(worst, 11);
  // The mip levels are the computed texture's chain over the image's level 0.
  const std::vector<uint8_t> chain = terrain::dxt1_mip_chain(
      terrain::prelit_level0(*dem, 1, 1, 1, {}, 0, 1, 1, o.texture), o.texture);
  EXPECT_TRUE(std::equal(chain.begin(), chain.end(), d.tile(3).texture.begin()));
}

TEST(ImageTexture, LightingMultipliesByTheSunsLambertTerm) {
  // A plane rising 0.5 m a metre to the east: normal (−0.5, 0, 1)/|·|, the sun at 315°, 45°
  // points at (sin 315° cos 45°, cos 315° cos 45°, sin 45°); light = 0.3 + 0.7 · max(0, n·s).
  const int n = 257;
  std::vector<float> plane(static_cast<size_t>(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) plane[static_cast<size_t>(y) * n + x] = 0.5f * x;
  const auto dem = terrain::memory_dem(n, n, std::move(plane));
  terrain::TextureOptions o;
  o.image = std::make_shared<terrain::ColourImage>(gradient(64, 64));
  const terrain::TextureLevel off = terrain::prelit_level0(*dem, 0, 0, 1, {}, 0, 1, 1, o);
  o.image_lighting = true;
  const terrain::TextureLevel on = terrain::prelit_level0(*dem, 0, 0, 1, {}, 0, 1, 1, o);
  const double az = 315 * M_PI / 180, el = 45 * M_PI / 180;
  const double dot = (-0.5 * std::sin(az) * std::cos(el) + std::sin(el)) / std::sqrt(1.25);
  const double light = 0.3 + 0.7 * dot;
  for (int y = 0; y < 256; y += 17)
    for (int x = 0; x < 256; x += 13)
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(off.at(x, y, c), image_rule(*o.image, 256, 256, x, y, c), 1e-3);
        ASSERT_NEAR(on.at(x, y, c), light * off.at(x, y, c), 1e-3);
      }
}

TEST(ImageTexture, ImagesThatCannotCoverTheDemAreRefused) {
  const auto check = [](int w, int h) {
    terrain::ColourImage im{"im", w, h, std::vector<float>(static_cast<size_t>(w) * h * 3)};
    terrain::check_colour_image(im, 513, 257);  // 512 x 256 cells: aspect 2
  };
  EXPECT_THROW(check(1, 1), std::runtime_error);
  EXPECT_THROW(check(2, 1), std::runtime_error);
  EXPECT_NO_THROW(check(4, 2));
  EXPECT_NO_THROW(check(200, 100));
  EXPECT_NO_THROW(check(201, 100));                   // 0.5% off
  EXPECT_THROW(check(203, 100), std::runtime_error);  // 1.5% off
  EXPECT_THROW(check(100, 100), std::runtime_error);
}

}  // namespace
