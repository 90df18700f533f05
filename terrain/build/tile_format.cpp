// The .hdrt format: a tile's bytes, the streaming writer, and the mapped reader's checks.
#include <libdeflate.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

#include "dataset_writer.hpp"
#include "mapped_file.hpp"
#include "tile_mesh.hpp"

namespace terrain {

uint32_t crc32_of(const void* data, size_t bytes) {
  return libdeflate_crc32(0, data, bytes);
}

namespace detail {
namespace {

template <typename T>
void put(std::vector<std::byte>& out, const T* data, size_t count) {
  const auto* p = reinterpret_cast<const std::byte*>(data);
  out.insert(out.end(), p, p + sizeof(T) * count);
}
void pad_to(std::vector<std::byte>& out, size_t alignment) {
  while (out.size() % alignment) out.push_back(std::byte{0});
}

}  // namespace

std::vector<std::byte> serialize_tile(const TileSamples& tile, const TileMesh& mesh,
                                      const std::vector<uint8_t>& texture) {
  const uint32_t levels = static_cast<uint32_t>(mesh.block_end.size());
  TileHeader th{};
  th.tile_x = tile.tile_x;
  th.tile_y = tile.tile_y;
  th.base = tile.base;
  th.step = tile.step;
  th.vertex_count = static_cast<uint32_t>(mesh.xy.size());
  th.levels = levels;
  th.max_quantisation_error = tile.max_quantisation_error;
  th.nodata_filled = tile.nodata_filled;
  std::vector<LevelEntry> le(levels);
  std::vector<uint32_t> indices;
  for (uint32_t i = 0; i < levels; ++i) {
    le[i].block_end = mesh.block_end[i];
    le[i].index_first = static_cast<uint32_t>(indices.size());
    le[i].index_count = static_cast<uint32_t>(mesh.indices[i].size());
    le[i].triangle_count = mesh.triangles[i];
    le[i].max_error = mesh.max_error[i];
    le[i].morph_shift = mesh.morph_shift[i];
    indices.insert(indices.end(), mesh.indices[i].begin(), mesh.indices[i].end());
  }
  std::vector<PackedVertex> packed(mesh.xy.size());
  for (size_t v = 0; v < mesh.xy.size(); ++v) {
    const auto [x, y] = mesh.xy[v];
    packed[v] = pack_vertex(x, y, static_cast<uint32_t>(tile.q[y * kN + x]));
  }
  std::vector<std::byte> out;
  out.reserve(sizeof(TileHeader) + le.size() * sizeof(LevelEntry) + packed.size() * 4 +
              mesh.morph.size() + indices.size() * 4 + 4096);
  out.resize(sizeof(TileHeader));
  put(out, le.data(), le.size());
  th.vertices_offset = static_cast<uint32_t>(out.size());
  put(out, packed.data(), packed.size());
  th.morph_offset = static_cast<uint32_t>(out.size());
  put(out, mesh.morph.data(), mesh.morph.size());
  pad_to(out, 4);
  th.indices_offset = static_cast<uint32_t>(out.size());
  put(out, indices.data(), indices.size());
  th.border_offset = static_cast<uint32_t>(out.size());
  for (int k = 0; k < 4; ++k) {
    th.border_count[k] = static_cast<uint32_t>(mesh.border[k].size());
    put(out, mesh.border[k].data(), mesh.border[k].size());
  }
  th.texture_offset = static_cast<uint32_t>(out.size());
  th.texture_bytes = static_cast<uint32_t>(texture.size());
  put(out, texture.data(), texture.size());
  std::memcpy(out.data(), &th, sizeof th);
  return out;
}

DatasetHeader make_header(uint32_t dem_width, uint32_t dem_height, uint32_t tiles_x,
                          uint32_t tiles_y, uint32_t levels, uint32_t first_tile,
                          uint32_t tile_count, double spacing_x, double spacing_y,
                          double height_unit, uint32_t flags) {
  DatasetHeader h{};
  std::memcpy(h.magic, kMagic, 8);
  h.version = kFormatVersion;
  h.header_bytes = sizeof(DatasetHeader);
  h.dem_width = dem_width;
  h.dem_height = dem_height;
  h.tiles_x = tiles_x;
  h.tiles_y = tiles_y;
  h.tile_samples = kTileSamples;
  h.levels = levels;
  h.first_tile = first_tile;
  h.tile_count = tile_count;
  h.spacing_x = spacing_x;
  h.spacing_y = spacing_y;
  h.height_unit = height_unit;
  h.flags = flags;
  h.table_offset = sizeof(DatasetHeader);
  return h;
}

DatasetWriter::DatasetWriter(const std::string& path, const DatasetHeader& header)
    : path_(path), temporary_(path + ".tmp"), header_(header) {
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_) throw std::runtime_error(temporary_ + ": cannot create: " + std::strerror(errno));
  table_.reserve(header.tile_count);
  const std::vector<std::byte> zeros(sizeof(DatasetHeader) +
                                     sizeof(TileTableEntry) * header.tile_count);
  write(zeros.data(), zeros.size());
  static const std::byte pad[8] = {};
  write(pad, (8 - offset_ % 8) % 8);
}

DatasetWriter::~DatasetWriter() {
  if (file_) {
    std::fclose(file_);
    std::remove(temporary_.c_str());
  }
}

void DatasetWriter::write(const void* data, size_t bytes) {
  if (bytes && std::fwrite(data, 1, bytes, file_) != bytes)
    throw std::runtime_error(temporary_ + ": write failed: " + std::strerror(errno));
  offset_ += bytes;
}

void DatasetWriter::append(std::span<const std::byte> tile) {
  if (table_.size() == header_.tile_count)
    throw std::logic_error("DatasetWriter: more tiles than the header says");
  table_.push_back({offset_, tile.size(), crc32_of(tile.data(), tile.size()), 0});
  write(tile.data(), tile.size());
  static const std::byte pad[8] = {};
  write(pad, (8 - offset_ % 8) % 8);
}

void DatasetWriter::finish() {
  if (table_.size() != header_.tile_count)
    throw std::logic_error("DatasetWriter: fewer tiles than the header says");
  header_.file_bytes = offset_;
  header_.table_crc32 = crc32_of(table_.data(), table_.size() * sizeof(TileTableEntry));
  header_.header_crc32 = crc32_of(&header_, offsetof(DatasetHeader, header_crc32));
  if (std::fseek(file_, 0, SEEK_SET) != 0)
    throw std::runtime_error(temporary_ + ": seek failed: " + std::strerror(errno));
  write(&header_, sizeof header_);
  write(table_.data(), table_.size() * sizeof(TileTableEntry));
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (closed != 0) {
    std::remove(temporary_.c_str());
    throw std::runtime_error(temporary_ + ": close failed: " + std::strerror(errno));
  }
  std::error_code ec;
  std::filesystem::rename(temporary_, path_, ec);
  if (ec) {
    std::remove(temporary_.c_str());
    throw std::runtime_error(path_ + ": cannot rename into place: " + ec.message());
  }
}

}  // namespace detail

// ---- reading -------------------------------------------------------------------------------

Dataset Dataset::open(const std::string& path) {
  MappedFile file(path);
  Dataset d;
  d.path_ = path;
  d.size_ = file.size();
  auto fail = [&](const std::string& why) -> FormatError {
    return FormatError(path + ": not a valid hdrterrain data set: " + why);
  };
  if (d.size_ < sizeof(DatasetHeader)) throw fail("shorter than the 128-byte header");
  const auto* h = reinterpret_cast<const DatasetHeader*>(file.data());
  if (std::memcmp(h->magic, kMagic, 8) != 0) throw fail("no HDRTERR magic");
  if (h->version != kFormatVersion)
    throw fail("format version " + std::to_string(h->version) + ", this reader reads " +
               std::to_string(kFormatVersion));
  if (h->header_crc32 != crc32_of(h, offsetof(DatasetHeader, header_crc32)))
    throw fail("header checksum mismatch");
  if (h->header_bytes != sizeof(DatasetHeader) || h->tile_samples != kTileSamples ||
      h->levels < 1 || h->levels > static_cast<uint32_t>(kMaxLevels) || h->tiles_x == 0 ||
      h->tiles_y == 0 || h->dem_width < 2 || h->dem_height < 2 ||
      uint64_t{h->first_tile} + h->tile_count > uint64_t{h->tiles_x} * h->tiles_y ||
      ((h->flags & 2) && (h->texture_size != 256 || h->texture_levels != 9)))
    throw fail("inconsistent header fields");
  if (h->file_bytes != d.size_)
    throw fail("the header says " + std::to_string(h->file_bytes) + " bytes, the file has " +
               std::to_string(d.size_) + " (truncated?)");
  const uint64_t table_bytes = uint64_t{h->tile_count} * sizeof(TileTableEntry);
  if (h->table_offset != sizeof(DatasetHeader) || h->table_offset + table_bytes > d.size_)
    throw fail("tile table outside the file");
  const auto* table = reinterpret_cast<const TileTableEntry*>(file.data() + h->table_offset);
  if (h->table_crc32 != crc32_of(table, table_bytes)) throw fail("tile table checksum mismatch");
  for (uint32_t i = 0; i < h->tile_count; ++i)
    if (table[i].offset < h->table_offset + table_bytes || table[i].bytes < sizeof(TileHeader) ||
        table[i].offset + table[i].bytes > d.size_ || table[i].offset % 8 != 0)
      throw fail("tile " + std::to_string(i) + " lies outside the file");
  d.data_ = file.release();
  d.header_ = h;
  d.table_ = {table, h->tile_count};
  return d;
}

Dataset::Dataset(Dataset&& o) noexcept {
  *this = std::move(o);
}
Dataset& Dataset::operator=(Dataset&& o) noexcept {
  if (this != &o) {
    if (data_) munmap(const_cast<std::byte*>(data_), size_);
    path_ = std::move(o.path_);
    data_ = std::exchange(o.data_, nullptr);
    size_ = std::exchange(o.size_, 0);
    header_ = o.header_;
    table_ = o.table_;
  }
  return *this;
}
Dataset::~Dataset() {
  if (data_) munmap(const_cast<std::byte*>(data_), size_);
}

std::span<const std::byte> Dataset::tile_bytes(uint32_t i) const {
  if (i >= table_.size()) throw std::out_of_range(path_ + ": no tile " + std::to_string(i));
  return {data_ + table_[i].offset, table_[i].bytes};
}

TileView Dataset::tile(uint32_t i) const {
  const std::span<const std::byte> bytes = tile_bytes(i);
  const std::string where = path_ + ": tile " + std::to_string(header_->first_tile + i) + ": ";
  if (crc32_of(bytes.data(), bytes.size()) != table_[i].crc32)
    throw FormatError(where + "checksum mismatch");
  const auto* th = reinterpret_cast<const TileHeader*>(bytes.data());
  const uint32_t t = header_->first_tile + i;
  if (th->tile_x != t % header_->tiles_x || th->tile_y != t / header_->tiles_x ||
      th->levels != header_->levels || th->vertex_count > kTileSamples * kTileSamples ||
      th->step == 0 || (th->step & (th->step - 1)) != 0)
    throw FormatError(where + "inconsistent tile header");
  const uint64_t nv = th->vertex_count, levels = th->levels;
  auto section = [&](uint64_t offset, uint64_t size, uint64_t alignment) {
    if (offset % alignment != 0 || offset + size > bytes.size())
      throw FormatError(where + "a section lies outside the tile");
  };
  section(sizeof(TileHeader), levels * sizeof(LevelEntry), 4);
  section(th->vertices_offset, nv * sizeof(PackedVertex), 2);
  section(th->morph_offset, nv * (levels - 1), 1);
  TileView v;
  v.header = th;
  v.levels = {reinterpret_cast<const LevelEntry*>(bytes.data() + sizeof(TileHeader)), levels};
  uint64_t index_total = 0;
  for (const LevelEntry& l : v.levels) {
    if (l.block_end > nv || uint64_t{l.index_first} != index_total)
      throw FormatError(where + "inconsistent level table");
    index_total += l.index_count;
  }
  section(th->indices_offset, index_total * 4, 4);
  uint64_t border_total = 0;
  for (uint32_t c : th->border_count) border_total += c;
  section(th->border_offset, border_total * 4, 4);
  const uint32_t texture_bytes =
      header_->flags & 2 ? dxt1_chain_bytes(header_->texture_size, header_->texture_levels) : 0;
  if (th->texture_bytes != texture_bytes)
    throw FormatError(where + "texture of " + std::to_string(th->texture_bytes) + " bytes, " +
                      std::to_string(texture_bytes) + " expected");
  section(th->texture_offset, texture_bytes, 4);
  v.vertices = {reinterpret_cast<const PackedVertex*>(bytes.data() + th->vertices_offset), nv};
  v.morph = {reinterpret_cast<const int8_t*>(bytes.data() + th->morph_offset), nv * (levels - 1)};
  v.indices = {reinterpret_cast<const uint32_t*>(bytes.data() + th->indices_offset), index_total};
  const auto* border = reinterpret_cast<const uint32_t*>(bytes.data() + th->border_offset);
  for (int k = 0; k < 4; ++k) {
    v.border[k] = {border, th->border_count[k]};
    border += th->border_count[k];
  }
  v.texture = {reinterpret_cast<const uint8_t*>(bytes.data() + th->texture_offset), texture_bytes};
  for (uint32_t idx : v.indices)
    if (idx != kPrimitiveRestart && idx >= nv) throw FormatError(where + "index out of range");
  return v;
}

}  // namespace terrain
