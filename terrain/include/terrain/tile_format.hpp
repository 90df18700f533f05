// The .hdrt tile data set: what hdrterrain build writes and the renderer reads (docs/terrain.md
// "File format" is the byte-level description; this header is its one definition in code).
// Little-endian throughout; every section 4-byte aligned, every tile 8-byte aligned.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace terrain {

inline constexpr char kMagic[8] = {'H', 'D', 'R', 'T', 'E', 'R', 'R', '\0'};
inline constexpr uint32_t kFormatVersion = 1;
inline constexpr uint32_t kTileSamples = 257;  // 2^8 + 1: 256 cells and one sample of overlap
inline constexpr uint32_t kTileCells = kTileSamples - 1;
inline constexpr uint32_t kPrimitiveRestart = 0xFFFFFFFFu;
inline constexpr int kMaxLevels = 14;  // e_13 = 8191 units: half the 14-bit range

struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bytes 0..127 of the file.
struct DatasetHeader {
  char magic[8];
  uint32_t version;
  uint32_t header_bytes;  // 128
  uint32_t dem_width, dem_height;
  uint32_t tiles_x, tiles_y;
  uint32_t tile_samples;  // 257
  uint32_t levels;
  uint32_t first_tile, tile_count;  // the row-major tiles this file holds
  double spacing_x, spacing_y;      // metres between samples
  double height_unit;               // metres per height unit
  uint32_t flags;                   // bit 0: antialias spacing rule, bit 1: textures
  uint32_t reserved0;
  uint64_t table_offset;  // 128
  uint64_t file_bytes;
  uint32_t table_crc32;              // of the tile table
  float sun_azimuth, sun_elevation;  // degrees, of the pre-lit textures
  uint32_t texture_size;             // texels a side of a tile's level 0 (256), 0: no textures
  uint32_t texture_levels;           // DXT1 mip levels per tile (9: 256² .. 1²)
  uint32_t reserved[2];
  uint32_t header_crc32;  // of bytes 0..123
};
static_assert(sizeof(DatasetHeader) == 128);

struct TileTableEntry {
  uint64_t offset, bytes;
  uint32_t crc32;  // of the tile's bytes
  uint32_t reserved;
};
static_assert(sizeof(TileTableEntry) == 24);

// The start of every tile record; sections follow at the offsets given (from the tile's start).
struct TileHeader {
  uint32_t tile_x, tile_y;
  int32_t base;   // height units: sample height = base + q × step
  uint32_t step;  // height units per quantisation step (a power of two)
  uint32_t vertex_count;
  uint32_t levels;
  float max_quantisation_error;  // height units, over the tile's samples
  uint32_t nodata_filled;
  uint32_t vertices_offset;  // vertex_count × 2 uint16 (packed, see unpack_vertex)
  uint32_t morph_offset;     // vertex_count × (levels - 1) int8: offsets to levels 1..levels-1
  uint32_t indices_offset;   // uint32 fans, all levels one after the other
  uint32_t border_offset;    // uint32 vertex indices: west, east, north, south borders
  uint32_t border_count[4];  // west (x = 0), east (x = 256), north (y = 0), south (y = 256)
  uint32_t texture_offset;   // DXT1 blocks of every mip level, level 0 first
  uint32_t texture_bytes;    // 0 without textures
};
static_assert(sizeof(TileHeader) == 72);

// DXT1 bytes of a size² level: 8 per 4×4 block, partial blocks padded.
inline constexpr uint32_t dxt1_bytes(uint32_t size) {
  return ((size + 3) / 4) * ((size + 3) / 4) * 8;
}
inline constexpr uint32_t dxt1_chain_bytes(uint32_t size, uint32_t levels) {
  uint32_t total = 0;
  for (uint32_t m = 0; m < levels; ++m) total += dxt1_bytes(size >> m);
  return total;
}

// After TileHeader, one per level 0 (finest) .. levels-1 (coarsest).
struct LevelEntry {
  uint32_t block_end;    // level i uses vertices [0, block_end): blocks coarse to fine
  uint32_t index_first;  // in uint32 from indices_offset
  uint32_t index_count;  // fans separated by kPrimitiveRestart
  uint32_t triangle_count;
  float max_error;      // the bound the builder met, height units (<= 2^i - 1)
  uint8_t morph_shift;  // offsets to this level are in units of 2^morph_shift steps
  uint8_t reserved[3];
};
static_assert(sizeof(LevelEntry) == 24);

struct PackedVertex {
  uint16_t a, b;  // a = x | (q & 127) << 9, b = y | (q >> 7) << 9
};
struct UnpackedVertex {
  uint32_t x, y, q;
};
inline PackedVertex pack_vertex(uint32_t x, uint32_t y, uint32_t q) {
  return {static_cast<uint16_t>(x | (q & 127u) << 9), static_cast<uint16_t>(y | (q >> 7) << 9)};
}
inline UnpackedVertex unpack_vertex(PackedVertex v) {
  return {v.a & 511u, v.b & 511u, uint32_t{v.a} >> 9 | (uint32_t{v.b} >> 9) << 7};
}

// One tile of a mapped file, its sections as spans into the mapping.
struct TileView {
  const TileHeader* header;
  std::span<const LevelEntry> levels;
  std::span<const PackedVertex> vertices;
  std::span<const int8_t> morph;  // vertex v's offset to level j (1..) at [v*(levels-1) + j-1]
  std::span<const uint32_t> indices;
  std::span<const uint32_t> border[4];
  std::span<const uint8_t> texture;  // empty without textures
  std::span<const uint8_t> texture_level(uint32_t size, uint32_t m) const {
    return texture.subspan(dxt1_chain_bytes(size, m), dxt1_bytes(size >> m));
  }
  std::span<const uint32_t> level_indices(uint32_t level) const {
    return indices.subspan(levels[level].index_first, levels[level].index_count);
  }
};

// A data set file, memory-mapped read-only. open() checks the header, the table and that every
// tile lies inside the file; tile() checks that tile's checksum and section bounds.
class Dataset {
 public:
  static Dataset open(const std::string& path);
  Dataset(Dataset&&) noexcept;
  Dataset& operator=(Dataset&&) noexcept;
  ~Dataset();
  const DatasetHeader& header() const { return *header_; }
  std::span<const TileTableEntry> table() const { return table_; }
  // i indexes this file's tiles (0 .. tile_count-1), tile first_tile + i of the data set.
  TileView tile(uint32_t i) const;
  std::span<const std::byte> tile_bytes(uint32_t i) const;
  const std::string& path() const { return path_; }

 private:
  Dataset() = default;
  std::string path_;
  const std::byte* data_ = nullptr;
  size_t size_ = 0;
  const DatasetHeader* header_ = nullptr;
  std::span<const TileTableEntry> table_;
};

uint32_t crc32_of(const void* data, size_t bytes);

}  // namespace terrain
