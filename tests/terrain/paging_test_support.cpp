#include "paging_test_support.hpp"

#include <cstring>

namespace paging_test {

std::shared_ptr<const terrain::TileShape> SyntheticSource::shape(uint32_t tile) const {
  auto s = std::make_shared<terrain::TileShape>();
  s->levels = levels_;
  s->stride = (4 + (levels_ - 1) + 3) & ~3u;
  for (uint32_t l = 0; l < levels_; ++l) {
    const uint32_t n = base_ * (1u << 2 * (levels_ - 1 - l)) * (1 + tile % 3);
    s->block_end.push_back(n);
    s->index_count.push_back(3 * n);
  }
  return s;
}

uint8_t SyntheticSource::vertex_byte(uint32_t tile, uint32_t vertex, uint32_t byte) {
  return static_cast<uint8_t>((tile * 131u + vertex * 7u + byte * 29u) ^ (vertex >> 8));
}

uint32_t SyntheticSource::index_value(uint32_t tile, uint32_t level, uint32_t i) {
  return tile * 1000003u + level * 7919u + i * 2654435761u;
}

terrain::LevelPiece SyntheticSource::read_piece(uint32_t tile, uint32_t level) {
  ++reads;
  terrain::LevelPiece p;
  p.shape = shape(tile);
  p.level = level;
  const uint32_t first = p.shape->first_new_vertex(level), end = p.shape->block_end[level];
  const uint32_t stride = p.shape->stride;
  for (uint32_t v = first; v < end; ++v)
    for (uint32_t b = 0; b < stride; ++b) p.vertex_bytes.push_back(vertex_byte(tile, v, b));
  for (uint32_t i = 0; i < p.shape->index_count[level]; ++i) {
    const uint32_t x = index_value(tile, level, i);
    const auto* bytes = reinterpret_cast<const uint8_t*>(&x);
    p.index_bytes.insert(p.index_bytes.end(), bytes, bytes + 4);
  }
  return p;
}

terrain::LevelPiece GatedSource::read_piece(uint32_t tile, uint32_t level) {
  {
    std::unique_lock lock(mutex_);
    ++waiting;
    cv_.wait(lock, [&] { return open_; });
  }
  return SyntheticSource::read_piece(tile, level);
}

void GatedSource::open() {
  {
    std::lock_guard lock(mutex_);
    open_ = true;
  }
  cv_.notify_all();
}

void Mirror::apply(const std::vector<terrain::PoolOp>& ops) {
  for (const terrain::PoolOp& op : ops) {
    if (op.kind == terrain::PoolOp::Write)
      std::memcpy(bytes.data() + op.dst, op.data, op.bytes);
    else
      std::memmove(bytes.data() + op.dst, bytes.data() + op.src, op.bytes);
  }
}

std::string check_draw(const std::vector<uint8_t>& pool, const terrain::TileDraw& d,
                       const SyntheticSource& source) {
  const auto shape = source.shape(d.tile);
  const uint32_t level = static_cast<uint32_t>(d.level);
  if (d.stride != shape->stride) return "stride";
  if (d.index_count != shape->index_count[level]) return "index count";
  for (uint32_t v = 0; v < shape->block_end[level]; ++v)
    for (uint32_t b = 0; b < shape->stride; ++b)
      if (pool[d.chunk_offset + uint64_t{v} * shape->stride + b] !=
          SyntheticSource::vertex_byte(d.tile, v, b))
        return "tile " + std::to_string(d.tile) + " vertex " + std::to_string(v) + " byte " +
               std::to_string(b);
  for (uint32_t i = 0; i < d.index_count; ++i) {
    uint32_t x;
    std::memcpy(&x, pool.data() + d.index_offset + uint64_t{i} * 4, 4);
    if (x != SyntheticSource::index_value(d.tile, level, i))
      return "tile " + std::to_string(d.tile) + " level " + std::to_string(level) + " index " +
             std::to_string(i);
  }
  return {};
}

}  // namespace paging_test
