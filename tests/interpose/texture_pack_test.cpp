// Texture packs (HDRSHIM_TEXTURE_DUMP, HDRSHIM_TEXTURE_PACK) on textured_quad: the texture it
// uploads is dumped under the name the test computes from the same bytes with xxHash's own
// library, with the pattern's pixels; a pack image under that name replaces it, and the
// capture's input holds the pack's radiance where the program's 8-bit texels were; a malformed
// pack file is reported once and the program's texture is drawn.
#include <gtest/gtest.h>

#include <xxhash.h>

#include <algorithm>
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

// From memory and from a pixel unpack buffer (whose bytes the shim copies out): the same name.
TEST_F(TexturePacks, DumpWritesTheUploadOnceUnderItsHash) {
  for (const std::string mode : {"rgba", "pbo"}) {
    SCOPED_TRACE(mode);
    const std::string dump = dir.file("dump-" + mode);
    const tonemap::Image capture = run_captured(mode, {{"HDRSHIM_TEXTURE_DUMP", dump}});
    expect_pattern(capture);  // the dump changes nothing the program draws
    EXPECT_EQ(files_in(dump), std::vector<std::string>{rgba_name() + ".png"})
        << "the one texture, under the hash of what GL read (not of the wider buffer)";
    const Rgb8 png = read_image8(dump + "/" + rgba_name() + ".png");
    ASSERT_EQ(png.width, kPatternSize);
    ASSERT_EQ(png.height, kPatternSize);
    expect_dumped_pattern(png);
  }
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
// complete (an RGBA8 level under an RGBA16F level 0 would sample black). glTexStorage2D's
// textures (storage, dxt1-storage, dsa) are allocated mutable for it; pbo's bytes come from
// its buffer object.
TEST_F(TexturePacks, PackReplacesTheTextureWithItsRadiance) {
  for (const std::string mode :
       {"rgba", "subimage", "mipmaps", "dxt1", "storage", "dxt1-storage", "pbo", "dsa"}) {
    SCOPED_TRACE(mode);
    const std::string pack = dir.file("pack-" + mode);
    std::filesystem::create_directories(pack);
    write_pack_image(pack + "/" + (mode.starts_with("dxt1") ? dxt1_name() : rgba_name()) + ".exr");
    expect_pattern(run_captured(mode, {}));
    expect_pack(run_captured(mode, {{"HDRSHIM_TEXTURE_PACK", pack}}));
  }
}

// HDRSHIM_TEXTURE_STORAGE=keep: glTexStorage2D's texture stays immutable, so the pack cannot
// replace it; it is said once and the program's texture is drawn.
TEST_F(TexturePacks, KeptImmutableStorageIsNotReplaced) {
  const std::string pack = dir.file("pack");
  std::filesystem::create_directories(pack);
  write_pack_image(pack + "/" + rgba_name() + ".exr");
  std::string output;
  expect_pattern(run_captured(
      "storage", {{"HDRSHIM_TEXTURE_PACK", pack}, {"HDRSHIM_TEXTURE_STORAGE", "keep"}}, &output));
  EXPECT_NE(output.find("goes into a texture of glTexStorage2D"), std::string::npos) << output;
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

// A real program: glmark2's texture scene uploads one texture, its crate (Debian's
// crate-base.png, decoded by glmark2 itself); the dump holds exactly that picture, in the rows
// glmark2 uploads (either way up), and a pack of radiance 40 under its name reaches the float
// buffer, where the program's own texels never pass display white.
TEST_F(TexturePacks, Glmark2sCrateIsDumpedAndReplaced) {
  const std::string crate = "/usr/share/glmark2/textures/crate-base.png";
  if (!test::have_program("glmark2") || !std::filesystem::exists(crate))
    GTEST_SKIP() << "glmark2 missing";
  auto captured_input = [&](const std::string& name, const Env& more) {
    const std::string capture = dir.file(name);
    const auto r = run_with(
        with(with(kExact, {{"HDRSHIM_CAPTURE_DIR", capture}, {"HDRSHIM_CAPTURE_FRAMES", "10"}}),
             more),
        "timeout 300 glmark2 -s 160x120 -b texture:duration=0.5");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string base = capture_base(capture, 10);
    EXPECT_FALSE(base.empty()) << r.output;
    return base.empty() ? tonemap::Image{} : tonemap::read_exr(base + "-input.exr");
  };
  auto brightest = [](const tonemap::Image& image) {
    float most = 0;
    for (size_t i = 0; i < image.pixels(); ++i)
      for (int c = 0; c < 3; ++c) most = std::max(most, image.pixel(i)[c]);
    return most;
  };
  const std::string dump = dir.file("dump");
  const float own = brightest(captured_input("own", {{"HDRSHIM_TEXTURE_DUMP", dump}}));
  const std::vector<std::string> dumped = files_in(dump);
  ASSERT_EQ(dumped.size(), 1u) << "the crate alone";
  const Rgb8 png = read_image8(dump + "/" + dumped[0]);
  const Rgb8 original = read_image8(crate);
  ASSERT_EQ(png.width, original.width);
  ASSERT_EQ(png.height, original.height);
  Rgb8 flipped = original;
  const size_t row = static_cast<size_t>(original.width) * 3;
  for (int y = 0; y < original.height; ++y)
    std::copy_n(&original.data[y * row], row, &flipped.data[(original.height - 1 - y) * row]);
  EXPECT_TRUE(png.data == original.data || png.data == flipped.data)
      << "the dump is the crate's picture";
  EXPECT_GT(own, 0.05f) << "the crate is drawn";
  EXPECT_LE(own, 1.0f) << "8-bit texels, lit: never past white";

  const std::string pack = dir.file("pack");
  std::filesystem::create_directories(pack);
  tonemap::Image radiance(64, 64, 3, 40.0f);
  tonemap::write_exr(pack + "/" + dumped[0].substr(0, 16) + ".exr", radiance);
  const float packed = brightest(captured_input("packed", {{"HDRSHIM_TEXTURE_PACK", pack}}));
  // glmark2 lights the crate: its texels times a diffuse factor of at most 1.
  EXPECT_GT(packed, 40.0f * own * 0.5f) << "the pack's radiance, lit as the crate was";
  EXPECT_LE(packed, 40.0f * 1.001f);
}

}  // namespace
