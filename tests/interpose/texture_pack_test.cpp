// Texture packs (HDRSHIM_TEXTURE_DUMP, HDRSHIM_TEXTURE_PACK) on textured_quad: the texture it
// uploads is dumped under the name the test computes from the same bytes with xxHash's own
// library, with the pattern's pixels; a pack image under that name replaces it, and the
// capture's input holds the pack's radiance where the program's 8-bit texels were; a malformed
// pack file is reported once and the program's texture is drawn.
#include <gtest/gtest.h>

#include <xxhash.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "programs/texture_pattern.h"
#include "shim_test_support.hpp"
#include "test_support.hpp"
#include "tonemap/io.hpp"

namespace {

using namespace shim_test;

constexpr std::uint32_t kRgba = 0x1908, kUnsignedByte = 0x1401, kDxt1Rgb = 0x83F0;

// docs/shim.md's name: XXH3-64 of the bytes, then width, height, format and type as
// little-endian 32-bit words.
std::string name_of(std::vector<unsigned char> bytes, std::uint32_t format, std::uint32_t type) {
  for (std::uint32_t word :
       {std::uint32_t{kPatternSize}, std::uint32_t{kPatternSize}, format, type}) {
    for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<unsigned char>(word >> (8 * b)));
  }
  char name[17];
  std::snprintf(name, sizeof name, "%016llx",
                static_cast<unsigned long long>(XXH3_64bits(bytes.data(), bytes.size())));
  return name;
}

std::string rgba_name() {
  std::vector<unsigned char> bytes(kPatternSize * kPatternSize * 4);
  pattern_rgba8(bytes.data());
  return name_of(bytes, kRgba, kUnsignedByte);
}

std::string dxt1_name() {
  std::vector<unsigned char> bytes(kPatternDxt1Bytes);
  pattern_dxt1(bytes.data());
  return name_of(bytes, kDxt1Rgb, 0);
}

// The pack image: 4 times the pattern's size, a grey radiance per quadrant, rows in upload
// order (the file's top row is the texture's row 0).
constexpr float kPackRadiance[4] = {50.0f, 10.0f, 2.0f, 0.5f};
void write_pack_image(const std::string& path) {
  const int size = kPatternSize * 4;
  tonemap::Image image(size, size, 3);
  for (int row = 0; row < size; ++row) {
    for (int x = 0; x < size; ++x) {
      for (int k = 0; k < 3; ++k)
        image.at(x, row, k) = kPackRadiance[pattern_quadrant(x / 4, row / 4)];
    }
  }
  tonemap::write_exr(path, image);
}

// The middle of quadrant q in the 64x64 capture (rows top-down; the texture's row 0 is drawn
// at the window's bottom).
const float* quadrant_middle(const tonemap::Image& capture, int q) {
  const int x = q % 2 ? 48 : 16, y = q / 2 ? 16 : 48;
  return &capture.at(x, y, 0);
}

class TexturePacks : public ::testing::Test {
 protected:
  void SetUp() override {
    if (x_display().empty()) GTEST_SKIP() << "no Xvfb (the xvfb_start fixture did not run)";
  }
  test::TempDir dir;

  // Runs textured_quad `mode` under the shim with `more`, captures frame 2, returns its input.
  tonemap::Image run_captured(const std::string& mode, const Env& more,
                              std::string* output = nullptr) {
    const auto r = run_with(with(with(kExact, {{"HDRSHIM_CAPTURE_DIR", dir.file("capture")},
                                               {"HDRSHIM_CAPTURE_FRAMES", "2"}}),
                                 more),
                            program("textured_quad") + " " + mode + " 3");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    if (output) *output = r.output;
    const std::string base = capture_base(dir.file("capture"), 2);
    EXPECT_FALSE(base.empty()) << r.output;
    if (base.empty()) return {};
    return tonemap::read_exr(base + "-input.exr");
  }

  void expect_pattern(const tonemap::Image& capture) {
    ASSERT_EQ(capture.width, 64);
    for (int q = 0; q < 4; ++q) {
      unsigned char rgba[4];
      pattern_quadrant_rgba(q, rgba);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(quadrant_middle(capture, q)[k], rgba[k] / 255.0f, 1e-3) << "quadrant " << q;
    }
  }

  void expect_pack(const tonemap::Image& capture) {
    ASSERT_EQ(capture.width, 64);
    for (int q = 0; q < 4; ++q) {
      for (int k = 0; k < 3; ++k)  // fp16 holds these values exactly
        EXPECT_EQ(quadrant_middle(capture, q)[k], kPackRadiance[q]) << "quadrant " << q;
    }
  }

  std::vector<std::string> files_in(const std::string& folder) {
    std::vector<std::string> names;
    std::error_code e;
    for (const auto& f : std::filesystem::directory_iterator(folder, e))
      names.push_back(f.path().filename().string());
    return names;
  }
};

// A dumped PNG holds texture_pattern.h's texels, its top row the upload's row 0.
void expect_dumped_pattern(const Rgb8& png) {
  for (int row = 0; row < kPatternSize; ++row) {
    for (int x = 0; x < kPatternSize; ++x) {
      unsigned char rgba[4];
      pattern_quadrant_rgba(pattern_quadrant(x, row), rgba);
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(png.data[(static_cast<size_t>(row) * kPatternSize + x) * 3 + k], rgba[k])
            << x << "," << row;
    }
  }
}

TEST_F(TexturePacks, DumpWritesTheUploadOnceUnderItsHash) {
  const tonemap::Image capture = run_captured("rgba", {{"HDRSHIM_TEXTURE_DUMP", dir.file("dump")}});
  expect_pattern(capture);  // the dump changes nothing the program draws
  EXPECT_EQ(files_in(dir.file("dump")), std::vector<std::string>{rgba_name() + ".png"})
      << "the one texture, under the hash of what GL read (not of the wider buffer)";
  const Rgb8 png = read_image8(dir.file("dump/" + rgba_name() + ".png"));
  ASSERT_EQ(png.width, kPatternSize);
  ASSERT_EQ(png.height, kPatternSize);
  expect_dumped_pattern(png);
}

TEST_F(TexturePacks, DumpDecodesDxt1) {
  run_captured("dxt1", {{"HDRSHIM_TEXTURE_DUMP", dir.file("dump")}});
  EXPECT_EQ(files_in(dir.file("dump")), std::vector<std::string>{dxt1_name() + ".png"});
  const Rgb8 png = read_image8(dir.file("dump/" + dxt1_name() + ".png"));
  ASSERT_EQ(png.width, kPatternSize);
  expect_dumped_pattern(png);
}

// Every upload path: the capture holds the pack's radiance, at the pack's 4x resolution (each
// quadrant's middle), instead of the 8-bit texels; with the mipmap chain the texture stays
// complete (an RGBA8 level under an RGBA16F level 0 would sample black).
TEST_F(TexturePacks, PackReplacesTheTextureWithItsRadiance) {
  for (const std::string mode : {"rgba", "subimage", "mipmaps", "dxt1"}) {
    SCOPED_TRACE(mode);
    const std::string pack = dir.file("pack-" + mode);
    std::filesystem::create_directories(pack);
    write_pack_image(pack + "/" + (mode == "dxt1" ? dxt1_name() : rgba_name()) + ".exr");
    expect_pattern(run_captured(mode, {}));
    expect_pack(run_captured(mode, {{"HDRSHIM_TEXTURE_PACK", pack}}));
  }
}

TEST_F(TexturePacks, MalformedPackFileIsReportedOnceAndSkipped) {
  const std::string pack = dir.file("pack");
  std::filesystem::create_directories(pack);
  const std::string path = pack + "/" + rgba_name() + ".exr";
  std::ofstream(path) << "not an OpenEXR file";
  std::string output;
  expect_pattern(run_captured("rgba", {{"HDRSHIM_TEXTURE_PACK", pack}}, &output));
  const size_t first = output.find("HDRSHIM_TEXTURE_PACK: " + path);
  EXPECT_NE(first, std::string::npos) << output;
  EXPECT_EQ(output.find("HDRSHIM_TEXTURE_PACK: " + path, first + 1), std::string::npos) << output;
}

}  // namespace
