// The texture packs' pieces without GL (interpose/impl/texture_*): what an upload's bytes are
// under the unpack state, its hash against xxHash's own library, the dumps' decoding, the pack's
// mipmap levels, and that the hooks are off without the variables.
#include <gtest/gtest.h>

#include <xxhash.h>

#include <cstring>
#include <vector>

#include "texture_hooks.hpp"
#include "texture_pack.hpp"
#include "texture_upload.hpp"

namespace hdrshim {
namespace {

// 3x2 RGB texels 1..18, rows padded to `pitch` bytes (9 tight) with 0xEE.
std::vector<unsigned char> rgb_rows(size_t pitch, size_t skip_pixels = 0) {
  std::vector<unsigned char> out(pitch * 2 + skip_pixels * 3, 0xEE);
  for (size_t row = 0; row < 2; ++row) {
    for (size_t i = 0; i < 9; ++i)
      out[row * pitch + skip_pixels * 3 + i] = static_cast<unsigned char>(row * 9 + i + 1);
  }
  return out;
}

TextureUpload rgb_upload(const std::vector<unsigned char>& bytes) {
  TextureUpload u;
  u.width = 3, u.height = 2, u.format = GL_RGB, u.type = GL_UNSIGNED_BYTE;
  u.pixels = bytes.data();
  return u;
}

std::vector<unsigned char> tight() {
  std::vector<unsigned char> t(18);
  for (int i = 0; i < 18; ++i) t[i] = static_cast<unsigned char>(i + 1);
  return t;
}

TEST(TextureUpload, ReadsTheRowsTheUnpackStateNames) {
  const std::vector<unsigned char> aligned = rgb_rows(12);  // GL_UNPACK_ALIGNMENT 4 (default)
  TextureUpload u = rgb_upload(aligned);
  EXPECT_EQ(packed_size(u), 18u);
  EXPECT_EQ(packed_bytes(u), tight());

  const std::vector<unsigned char> wide = rgb_rows(5 * 3, 1);  // row length 5, skip 1 pixel
  u = rgb_upload(wide);
  u.unpack.alignment = 1;
  u.unpack.row_length = 5;
  u.unpack.skip_pixels = 1;
  EXPECT_EQ(packed_bytes(u), tight());

  const std::vector<unsigned char> skipped = [] {
    std::vector<unsigned char> s(12, 0xEE);  // one row skipped
    const std::vector<unsigned char> rows = rgb_rows(12);
    s.insert(s.end(), rows.begin(), rows.end());
    return s;
  }();
  u = rgb_upload(skipped);
  u.unpack.skip_rows = 1;
  EXPECT_EQ(packed_bytes(u), tight());
}

// What must be readable from the pointer (or offset into an unpack buffer): up to the last
// byte of the last row GL reads, counted by hand for each layout.
TEST(TextureUpload, ExtentEndsAtTheLastByteGlReads) {
  TextureUpload u = rgb_upload(rgb_rows(12));
  EXPECT_EQ(unpack_extent(u), 12u + 9u) << "alignment 4: one padded row, then 9 bytes";
  u.unpack.alignment = 1;
  EXPECT_EQ(unpack_extent(u), 18u);
  u.unpack.row_length = 5, u.unpack.skip_pixels = 1, u.unpack.skip_rows = 2;
  EXPECT_EQ(unpack_extent(u), (2u + 1u) * 15u + 3u + 9u);
  u.pixels = nullptr;  // an offset of 0 into a buffer: the same extent
  EXPECT_EQ(unpack_extent(u), (2u + 1u) * 15u + 3u + 9u);
  u.unpack.swap_bytes = true;
  EXPECT_EQ(unpack_extent(u), 0u) << "not read";
  TextureUpload compressed;
  compressed.width = compressed.height = 4, compressed.compressed = true;
  compressed.compressed_size = 8;
  EXPECT_EQ(unpack_extent(compressed), 8u);
}

TEST(TextureUpload, HashIsXxh3OfTheBytesAndTheShape) {
  const std::vector<unsigned char> aligned = rgb_rows(12);
  std::vector<unsigned char> named = tight();
  for (std::uint32_t word : {3u, 2u, std::uint32_t{GL_RGB}, std::uint32_t{GL_UNSIGNED_BYTE}}) {
    for (int b = 0; b < 4; ++b) named.push_back(static_cast<unsigned char>(word >> (8 * b)));
  }
  const std::uint64_t expected = XXH3_64bits(named.data(), named.size());
  TextureUpload u = rgb_upload(aligned);
  EXPECT_EQ(upload_hash(u), expected);
  const std::vector<unsigned char> t = tight();
  u = rgb_upload(t);
  u.unpack.alignment = 1;  // the same texels without padding: the same name
  EXPECT_EQ(upload_hash(u), expected);
  u.type = GL_BYTE;  // the same bytes read otherwise: another
  EXPECT_NE(upload_hash(u), expected);
  EXPECT_EQ(hash_name(0xabcULL), "0000000000000abc");
}

TEST(TextureUpload, DecodesDxt1AndPackedTypes) {
  // One DXT1 block: colour0 pure green (0x07E0), colour1 black, every index 1: colour1, so
  // black; then index 0 everywhere: green.
  const std::vector<unsigned char> black = {0xE0, 0x07, 0, 0, 0x55, 0x55, 0x55, 0x55};
  const std::vector<unsigned char> green = {0xE0, 0x07, 0, 0, 0, 0, 0, 0};
  TextureUpload u;
  u.width = u.height = 4;
  u.format = 0x83F0;  // GL_COMPRESSED_RGB_S3TC_DXT1_EXT
  u.compressed = true;
  u.compressed_size = 8;
  std::vector<unsigned char> rgba;
  std::string why;
  ASSERT_TRUE(decode_rgba8(u, green.data(), green.size(), rgba, why)) << why;
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(rgba[i * 4 + 0], 0);
    EXPECT_EQ(rgba[i * 4 + 1], 255);
    EXPECT_EQ(rgba[i * 4 + 3], 255);
  }
  ASSERT_TRUE(decode_rgba8(u, black.data(), black.size(), rgba, why)) << why;
  EXPECT_EQ(rgba[1], 0);

  TextureUpload v;  // 5-6-5: 0xF81F is magenta
  v.width = v.height = 1;
  v.format = GL_RGB;
  v.type = GL_UNSIGNED_SHORT_5_6_5;
  const unsigned char magenta[] = {0x1F, 0xF8};
  ASSERT_TRUE(decode_rgba8(v, magenta, 2, rgba, why)) << why;
  EXPECT_EQ(rgba, (std::vector<unsigned char>{255, 0, 255, 255}));

  v.type = GL_UNSIGNED_INT_2_10_10_10_REV;
  const unsigned char zero[4] = {};
  EXPECT_FALSE(decode_rgba8(v, zero, 4, rgba, why));
  EXPECT_NE(why.find("0x8368"), std::string::npos) << why;
}

TEST(TexturePack, LevelsHalveByBoxFilterToOne) {
  PackImage image{4, 2, std::vector<float>(32)};
  for (int i = 0; i < 8; ++i) {
    for (int k = 0; k < 4; ++k) image.rgba[i * 4 + k] = static_cast<float>(i);  // 0..7
  }
  const PackImage one = pack_level(image, 1);
  ASSERT_EQ(one.width, 2);
  ASSERT_EQ(one.height, 1);
  EXPECT_EQ(one.rgba[0], (0 + 1 + 4 + 5) / 4.0f);
  EXPECT_EQ(one.rgba[4], (2 + 3 + 6 + 7) / 4.0f);
  const PackImage two = pack_level(image, 2);
  ASSERT_EQ(two.width, 1);
  ASSERT_EQ(two.height, 1);
  EXPECT_EQ(two.rgba[0], 3.5f);
  EXPECT_EQ(pack_level(image, 9).width, 1);
}

TEST(TextureHooks, OffWithoutTheVariables) {
  ASSERT_EQ(std::getenv("HDRSHIM_TEXTURE_DUMP"), nullptr);
  ASSERT_EQ(std::getenv("HDRSHIM_TEXTURE_PACK"), nullptr);
  EXPECT_FALSE(texture_hooks_on());
  EXPECT_FALSE(pack_has_entries());
  EXPECT_TRUE(is_texture_hook("glTexImage2D"));
  EXPECT_TRUE(is_texture_hook("glCompressedTexSubImage2DARB"));
  EXPECT_FALSE(is_texture_hook("glReadPixels"));
}

}  // namespace
}  // namespace hdrshim
