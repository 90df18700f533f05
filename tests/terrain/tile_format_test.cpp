// The .hdrt file: packing, the mapped reader's checks, threads and ranges giving the same bytes.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "terrain_test_support.hpp"

namespace {

using namespace terrain_test;

std::string format_error(const std::function<void()>& f) {
  return message_of<terrain::FormatError>(f);
}

TEST(TileFormat, PackingRoundTripsEveryField) {
  for (uint32_t x : {0u, 1u, 255u, 256u, 511u})
    for (uint32_t y : {0u, 128u, 256u, 511u})
      for (uint32_t q : {0u, 1u, 127u, 128u, 8191u, 16383u}) {
        const terrain::UnpackedVertex u = terrain::unpack_vertex(terrain::pack_vertex(x, y, q));
        EXPECT_EQ(u.x, x);
        EXPECT_EQ(u.y, y);
        EXPECT_EQ(u.q, q);
      }
  // The documented layout: a = x | (q & 127) << 9, b = y | (q >> 7) << 9.
  const terrain::PackedVertex p = terrain::pack_vertex(3, 5, (9u << 7) | 17u);
  EXPECT_EQ(p.a, 3 | 17 << 9);
  EXPECT_EQ(p.b, 5 | 9 << 9);
}

TEST(TileFormat, ThreadsAndRangesGiveTheSameBytes) {
  const auto dem = terrain::generate_fbm(513, 4);  // 2 x 2 tiles
  const std::string dir = temp_dir("scale");
  terrain::BuildOptions o;
  o.threads = 1;
  terrain::build_dataset(*dem, o, dir + "/one.hdrt");
  o.threads = 2;
  terrain::build_dataset(*dem, o, dir + "/two.hdrt");
  const std::vector<unsigned char> whole = file_bytes(dir + "/one.hdrt");
  EXPECT_EQ(file_bytes(dir + "/two.hdrt"), whole);
  std::vector<std::string> parts;
  for (auto [a, b] : {std::pair{3u, 4u}, {0u, 1u}, {1u, 3u}}) {  // any order
    o.first_tile = a;
    o.tile_count = b - a;
    parts.push_back(dir + "/part" + std::to_string(a) + ".hdrt");
    const terrain::BuildReport r = terrain::build_dataset(*dem, o, parts.back());
    EXPECT_EQ(r.tile_count, b - a);
  }
  terrain::merge_datasets(parts, dir + "/merged.hdrt");
  EXPECT_EQ(file_bytes(dir + "/merged.hdrt"), whole);
  // A missing range, a range twice, and another data set's part are refused.
  auto merge_error = [&](std::vector<std::string> p) {
    try {
      terrain::merge_datasets(p, dir + "/bad.hdrt");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(merged)");
  };
  EXPECT_NE(merge_error({parts[0], parts[1]}).find("missing"), std::string::npos);
  EXPECT_NE(merge_error({parts[0], parts[1], parts[2], parts[2]}).find("two parts"),
            std::string::npos);
  o.first_tile = 1;
  o.tile_count = 2;
  o.levels = 8;
  terrain::build_dataset(*dem, o, dir + "/other.hdrt");
  EXPECT_NE(merge_error({parts[0], parts[1], dir + "/other.hdrt"}).find("not a part of the same"),
            std::string::npos);
}

TEST(TileFormat, ReaderRefusesDamagedFiles) {
  const auto dem = terrain::generate_fbm(257, 2);
  const std::string dir = temp_dir("damage");
  terrain::build_dataset(*dem, {}, dir + "/ok.hdrt");
  const std::vector<unsigned char> good = file_bytes(dir + "/ok.hdrt");
  const terrain::Dataset set = terrain::Dataset::open(dir + "/ok.hdrt");
  EXPECT_EQ(set.header().tile_count, 1u);
  EXPECT_NO_THROW(set.tile(0));

  std::vector<unsigned char> b = good;
  b[set.table()[0].offset + 1000] ^= 1;  // a byte inside the tile
  write_bytes(dir + "/tile.hdrt", b.data(), b.size());
  const terrain::Dataset damaged = terrain::Dataset::open(dir + "/tile.hdrt");
  EXPECT_NE(format_error([&] { damaged.tile(0); }).find("checksum"), std::string::npos);

  b = good;
  b[20] ^= 1;  // dem_height
  write_bytes(dir + "/header.hdrt", b.data(), b.size());
  EXPECT_NE(
      format_error([&] { terrain::Dataset::open(dir + "/header.hdrt"); }).find("header checksum"),
      std::string::npos);

  b = good;
  b[130] ^= 1;  // the tile table
  write_bytes(dir + "/table.hdrt", b.data(), b.size());
  EXPECT_NE(
      format_error([&] { terrain::Dataset::open(dir + "/table.hdrt"); }).find("table checksum"),
      std::string::npos);

  b.assign(good.begin(), good.end() - 8);
  write_bytes(dir + "/short.hdrt", b.data(), b.size());
  EXPECT_NE(format_error([&] { terrain::Dataset::open(dir + "/short.hdrt"); }).find("truncated"),
            std::string::npos);

  b = good;
  b[8] = 2;  // version 2
  write_bytes(dir + "/v2.hdrt", b.data(), b.size());
  EXPECT_NE(
      format_error([&] { terrain::Dataset::open(dir + "/v2.hdrt"); }).find("format version 2"),
      std::string::npos);

  b.assign(good.begin(), good.begin() + 100);
  write_bytes(dir + "/tiny.hdrt", b.data(), b.size());
  EXPECT_NE(format_error([&] { terrain::Dataset::open(dir + "/tiny.hdrt"); }).find("128-byte"),
            std::string::npos);
}

TEST(TileFormat, HeaderRecordsTheBuild) {
  const auto dem = terrain::open_pgm(jacksboro_path());
  terrain::BuildOptions o;
  o.spacing_x = 74;
  o.spacing_y = 92.6;
  o.levels = 7;
  const std::string path = temp_dir("header") + "/j.hdrt";
  terrain::build_dataset(*dem, o, path);
  const terrain::Dataset set = terrain::Dataset::open(path);
  const terrain::DatasetHeader& h = set.header();
  EXPECT_EQ(h.dem_width, 403u);
  EXPECT_EQ(h.dem_height, 344u);
  EXPECT_EQ(h.tiles_x, 2u);  // 403 = 256 + 147: padded to 513 by repeating the last column
  EXPECT_EQ(h.tiles_y, 2u);
  EXPECT_EQ(h.levels, 7u);
  EXPECT_EQ(h.spacing_x, 74);
  EXPECT_EQ(h.spacing_y, 92.6);
  EXPECT_EQ(set.tile(3).header->tile_x, 1u);
  EXPECT_EQ(set.tile(3).header->tile_y, 1u);
}

}  // namespace
