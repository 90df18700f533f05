// What the memory manager's tests share: a synthetic tile source whose every byte is a known
// function of (tile, vertex, byte) or (tile, level, index), a CPU mirror of the pool buffer that
// a plan is applied to, and the check that a draw's bytes in a pool are the tile's.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "terrain/pager.hpp"

namespace paging_test {

// Tiles of `levels` levels; level l of tile t has block_end = base·4^(levels-1-l)·(1 + t%3)
// vertices (so finer levels need larger chunks) and index_count = 3·block_end.
class SyntheticSource : public terrain::TileSource {
 public:
  SyntheticSource(uint32_t tiles, uint32_t levels, uint32_t base_vertices)
      : tiles_(tiles), levels_(levels), base_(base_vertices) {}
  uint32_t tile_count() const override { return tiles_; }
  uint32_t levels() const override { return levels_; }
  terrain::LevelPiece read_piece(uint32_t tile, uint32_t level) override;
  std::shared_ptr<const terrain::TileShape> shape(uint32_t tile) const;
  static uint8_t vertex_byte(uint32_t tile, uint32_t vertex, uint32_t byte);
  static uint32_t index_value(uint32_t tile, uint32_t level, uint32_t i);
  std::atomic<uint64_t> reads{0};

 private:
  uint32_t tiles_, levels_, base_;
};

// A source whose reads wait at a gate until the test opens it.
class GatedSource : public SyntheticSource {
 public:
  using SyntheticSource::SyntheticSource;
  terrain::LevelPiece read_piece(uint32_t tile, uint32_t level) override;
  void open();
  std::atomic<uint64_t> waiting{0};

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool open_ = false;
};

// The pool buffer on the CPU, for plans.
struct Mirror {
  explicit Mirror(uint64_t bytes) : bytes(bytes, 0xCD) {}
  void apply(const std::vector<terrain::PoolOp>& ops);
  std::vector<uint8_t> bytes;
};

// Empty when the draw's vertices [0, block_end[level]) and level's indices in `pool` are
// exactly the synthetic tile's; else the first difference.
std::string check_draw(const std::vector<uint8_t>& pool, const terrain::TileDraw& d,
                       const SyntheticSource& source);

}  // namespace paging_test
