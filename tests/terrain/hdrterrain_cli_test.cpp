// hdrterrain as a user runs it: exit codes (usage 2, other errors 1) and messages.
#include <gtest/gtest.h>

#include <squish.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#include <sys/wait.h>
#include <array>
#include <cstdio>

#include "terrain_test_support.hpp"

namespace {

using namespace terrain_test;

TEST(HdrterrainCli, UsageErrorsExit2) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("build " + jacksboro_path()).code, 2);  // no -o
  const std::string dir = temp_dir("usage");
  Result r = run("build " + jacksboro_path() + " -o " + dir + " --tiles 3:1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--tiles 3:1"), std::string::npos);
  r = run("build x.raw --raw-size 12by4 -o " + dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("expected WxH"), std::string::npos);
  EXPECT_EQ(run("build -o " + dir).code, 2);  // no DEM
  EXPECT_EQ(run("build --generate 257 " + jacksboro_path() + " -o " + dir).code, 2);
  EXPECT_EQ(run("build --generate 257 --levels 15 -o " + dir).code, 2);
}

TEST(HdrterrainCli, BadInputExits1WithTheReason) {
  const std::string dir = temp_dir("bad");
  Result r = run("build " + dir + "/missing.pgm -o " + dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("missing.pgm"), std::string::npos);
  r = run("build --generate 1000 -o " + dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("2^k + 1"), std::string::npos);
  r = run("build " + jacksboro_path() + " --raw-size 100x100 -o " + dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("wrong size"), std::string::npos);
  r = run("info " + jacksboro_path());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("not a valid hdrterrain data set"), std::string::npos);
}

TEST(HdrterrainCli, BuildRangesMergeInfo) {
  const std::string dir = temp_dir("ok");
  Result r = run("build --generate 513 --seed 5 -o " + dir + "/whole");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("2 x 2 tiles"), std::string::npos);
  ASSERT_EQ(run("build --generate 513 --seed 5 --tiles 0:3 -o " + dir + "/parts").code, 0);
  ASSERT_EQ(run("build --generate 513 --seed 5 --tiles 3:4 -o " + dir + "/parts").code, 0);
  r = run("merge " + dir + "/parts/terrain.tiles-0-3.hdrt " + dir +
          "/parts/terrain.tiles-3-4.hdrt -o " + dir + "/merged");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(file_bytes(dir + "/merged/terrain.hdrt"), file_bytes(dir + "/whole/terrain.hdrt"));
  r = run("info " + dir + "/merged/terrain.hdrt");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("every tile's checksum and sections valid"), std::string::npos);
}

// A little-endian colour PFM (bottom row first, as the format stores it) of w x h linear values.
void write_pfm(const std::string& path, int w, int h) {
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fprintf(f, "PF\n%d %d\n-1.0\n", w, h);
  for (int i = 0; i < w * h; ++i) {
    const float rgb[3] = {0.2f, 0.5f, static_cast<float>(i % w) / w};
    std::fwrite(rgb, sizeof rgb, 1, f);
  }
  std::fclose(f);
}

TEST(HdrterrainCli, TextureImage) {
  const std::string dir = temp_dir("image");
  write_pfm(dir + "/ok.pfm", 32, 32);
  write_pfm(dir + "/one.pfm", 1, 1);
  write_pfm(dir + "/wide.pfm", 64, 32);
  {
    FILE* f = std::fopen((dir + "/junk.png").c_str(), "wb");
    std::fputs("not an image", f);
    std::fclose(f);
  }
  const std::string build = "build --generate 257 -o " + dir + "/out --texture ";
  Result r = run(build + dir + "/ok.pfm --texture-lighting on");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("info " + dir + "/out/terrain.hdrt");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("textures: 256² DXT1"), std::string::npos) << r.output;
  r = run(build + dir + "/missing.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("missing.png: cannot open"), std::string::npos) << r.output;
  r = run(build + dir + "/junk.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("junk.png: unrecognised image format"), std::string::npos) << r.output;
  r = run(build + dir + "/one.pfm");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("1x1 pixels; at least 2x2"), std::string::npos) << r.output;
  r = run(build + dir + "/wide.pfm");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("aspect 64x32 (2.0000) differs from the DEM's 256x256 cells"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(run(build + dir + "/ok.pfm --texture-lighting maybe").code, 2);
  EXPECT_EQ(run(build + dir + "/ok.pfm --no-texture").code, 2);
  EXPECT_EQ(run("build --generate 257 -o " + dir + "/out --texture-lighting on").code, 2);
}

// 8-bit files keep their values: a JPEG and a PNG (written by stb) through the command, tile 0's
// level 0 decoded against the bilinear rule over the pixels stb decodes from the same file.
TEST(HdrterrainCli, TextureJpegAndPngKeepTheirValues) {
  const std::string dir = temp_dir("image8");
  const int n = 64;
  std::vector<unsigned char> pixels;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      for (const int v : {20 + 3 * x, 230 - 3 * y, 60 + 2 * (x + y) % 120})
        pixels.push_back(static_cast<unsigned char>(v));
  ASSERT_TRUE(stbi_write_jpg((dir + "/t.jpg").c_str(), n, n, 3, pixels.data(), 95));
  ASSERT_TRUE(stbi_write_png((dir + "/t.png").c_str(), n, n, 3, pixels.data(), n * 3));
  for (const std::string name : {"t.jpg", "t.png"}) {
    const Result r =
        run("build --generate 257 --texture " + dir + "/" + name + " -o " + dir + "/out-" + name);
    ASSERT_EQ(r.code, 0) << r.output;
    int w = 0, h = 0, channels = 0;
    unsigned char* decoded = stbi_load((dir + "/" + name).c_str(), &w, &h, &channels, 3);
    ASSERT_NE(decoded, nullptr);
    terrain::ColourImage image{name, w, h, std::vector<float>(decoded, decoded + w * h * 3)};
    stbi_image_free(decoded);
    const terrain::Dataset d = terrain::Dataset::open(dir + "/out-" + name + "/terrain.hdrt");
    std::vector<uint8_t> rgba(256 * 256 * 4);
    squish::DecompressImage(rgba.data(), 256, 256, d.tile(0).texture.data(), squish::kDxt1);
    double sum = 0, worst = 0;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x)
        for (int c = 0; c < 3; ++c) {
          const double e =
              std::abs(rgba[(y * 256 + x) * 4 + c] - image_rule(image, 256, 256, x, y, c));
          sum += e;
          worst = std::max(worst, e);
        }
    std::printf("%s: DXT1 against the image, mean |error| %.2f, max %.1f\n", name.c_str(),
                sum / (256 * 256 * 3), worst);
    // Measured 1.33 and 12.5 (JPEG), 1.29 and 12.1 (PNG), the blue sawtooth's edges DXT1's
    // worst: twice those, inside Texture.Dxt1ChainDecodesNearTheTexels' 4.5 and 30.
    EXPECT_LT(sum / (256 * 256 * 3), 2.7) << name;
    EXPECT_LT(worst, 25) << name;
  }
}

}  // namespace
