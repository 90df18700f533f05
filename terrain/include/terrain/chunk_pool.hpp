// The GPU pool's bookkeeping (Schneider & Westermann 2006's memory manager), pure CPU so that it
// can be tested without GL: a byte range [0, pool_bytes) carved into chunks of power-of-two size
// classes (min_chunk · 2^k), a buddy system so that freed chunks merge back, and on top of it a
// cache of tiles that evicts by least-recent use mixed with tightest fit. The GL layer
// (gl_tile_pool.hpp) owns one buffer object of pool_bytes and places tiles at these offsets.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

namespace terrain {

struct Chunk {
  uint64_t offset = 0;
  uint64_t bytes = 0;  // min_chunk << size_class
  int size_class = 0;
};

// A buddy allocator over [0, pool_bytes). The pool is rounded down to a multiple of min_chunk
// and split into the binary decomposition of that multiple (the largest power-of-two roots
// first), so any pool size works; buddies merge only inside their root.
class ChunkPool {
 public:
  // min_chunk must be a power of two; throws std::invalid_argument otherwise or when the pool
  // holds no chunk.
  explicit ChunkPool(uint64_t pool_bytes, uint64_t min_chunk = 32 * 1024);

  // The tightest class that holds `bytes` (bytes ≤ largest_class_bytes()).
  int class_for(uint64_t bytes) const;
  uint64_t class_bytes(int size_class) const { return min_chunk_ << size_class; }
  int classes() const { return static_cast<int>(free_.size()); }
  uint64_t largest_class_bytes() const { return class_bytes(classes() - 1); }

  // A free chunk of the tightest class holding `bytes`, splitting the smallest larger free
  // chunk when that class has none (the lowest offset among equals, so runs are repeatable);
  // nullopt when none is free or `bytes` exceeds the largest class.
  std::optional<Chunk> allocate(uint64_t bytes);
  // Returns an allocated chunk, merging it with its free buddies. Throws std::logic_error for a
  // chunk that is not allocated (a double free or a made-up chunk).
  void release(const Chunk& chunk);
  bool is_allocated(const Chunk& chunk) const;
  // Would allocate(bytes) succeed now?
  bool can_allocate(uint64_t bytes) const;

  uint64_t pool_bytes() const { return pool_bytes_; }  // usable: a multiple of min_chunk
  uint64_t min_chunk() const { return min_chunk_; }
  uint64_t used_bytes() const { return used_; }
  uint64_t free_bytes() const { return pool_bytes_ - used_; }
  uint64_t high_water_bytes() const { return high_water_; }
  uint64_t largest_free_chunk() const;
  size_t allocated_chunks() const { return allocated_.size(); }

  // Checks every invariant (free and allocated chunks disjoint, inside the pool and aligned to
  // their size, together tiling the pool exactly, no two free buddies left unmerged, the byte
  // counts); returns the first violation, empty when all hold. O(chunks).
  std::string check() const;

 private:
  struct Root {
    uint64_t offset;
    int size_class;
  };
  const Root& root_of(uint64_t offset) const;

  uint64_t pool_bytes_ = 0;
  uint64_t min_chunk_ = 0;
  std::vector<Root> roots_;
  std::vector<std::set<uint64_t>> free_;         // per class, offsets of free chunks
  std::unordered_map<uint64_t, int> allocated_;  // offset -> class
  uint64_t used_ = 0;
  uint64_t high_water_ = 0;
};

// Tiles resident in a ChunkPool, one chunk each, with the frame each was last used in. Making
// room evicts by LRU mixed with tightest fit: among the tiles not used since `protect_from`,
// the least recently used one whose chunk alone holds the request (the tightest such chunk
// among tiles of the same age); when no single chunk would, the least recently used tile, and
// the search repeats (freed buddies merge into larger chunks).
class TileCache {
 public:
  explicit TileCache(ChunkPool pool) : pool_(std::move(pool)) {}

  struct Acquired {
    std::optional<Chunk> chunk;     // nullopt: no room could be made
    std::vector<uint32_t> evicted;  // tiles whose chunks were taken back, in eviction order
  };
  // A chunk for `tile` (which must hold none; std::logic_error otherwise) of at least `bytes`,
  // used at frame `now`; tiles last used at or after `protect_from` are never evicted. When the
  // free and evictable bytes together fall short nothing is evicted; otherwise evictions may
  // still end without a fitting chunk (buddies of protected tiles stay apart), and are reported.
  Acquired acquire(uint32_t tile, uint64_t bytes, uint64_t now, uint64_t protect_from);
  // Moves `tile` (which must hold a chunk) to a new chunk of at least `bytes`, as acquire()
  // (its current chunk is neither evicted nor reused for it); on success the old chunk is
  // freed and returned in `moved_from`, on failure the tile keeps it.
  struct Moved {
    Acquired acquired;
    Chunk moved_from;
  };
  Moved move(uint32_t tile, uint64_t bytes, uint64_t now, uint64_t protect_from);
  // Marks `tile` used at frame `now`.
  void touch(uint32_t tile, uint64_t now);
  // Frees `tile`'s chunk (no-op for a tile without one).
  void release(uint32_t tile);

  const Chunk* chunk_of(uint32_t tile) const;
  uint64_t last_use(uint32_t tile) const;
  size_t tiles() const { return tiles_.size(); }
  const ChunkPool& pool() const { return pool_; }
  uint64_t evictions() const { return evictions_; }
  // ChunkPool::check(), and that the tiles' chunks are exactly the pool's allocated chunks and
  // the LRU index matches the tiles' time stamps.
  std::string check() const;

 private:
  struct Entry {
    Chunk chunk;
    uint64_t last_use;
  };
  ChunkPool pool_;
  std::unordered_map<uint32_t, Entry> tiles_;
  std::set<std::pair<uint64_t, uint32_t>> lru_;  // (last_use, tile), oldest first
  uint64_t evictions_ = 0;
  uint64_t evictable_bytes(uint64_t protect_from) const;
};

}  // namespace terrain
