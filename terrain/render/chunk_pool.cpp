#include "terrain/chunk_pool.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace terrain {

ChunkPool::ChunkPool(uint64_t pool_bytes, uint64_t min_chunk) : min_chunk_(min_chunk) {
  if (min_chunk == 0 || !std::has_single_bit(min_chunk))
    throw std::invalid_argument("the pool's smallest chunk must be a power of two, not " +
                                std::to_string(min_chunk) + " bytes");
  const uint64_t units = pool_bytes / min_chunk;
  if (units == 0)
    throw std::invalid_argument("a pool of " + std::to_string(pool_bytes) +
                                " bytes holds no chunk of " + std::to_string(min_chunk));
  pool_bytes_ = units * min_chunk;
  const int classes = std::bit_width(units);
  free_.resize(classes);
  uint64_t offset = 0;
  for (int k = classes - 1; k >= 0; --k) {
    if (!(units >> k & 1)) continue;
    roots_.push_back({offset, k});
    free_[k].insert(offset);
    offset += class_bytes(k);
  }
}

int ChunkPool::class_for(uint64_t bytes) const {
  const uint64_t units = std::max<uint64_t>(1, (bytes + min_chunk_ - 1) / min_chunk_);
  return std::bit_width(units - 1);  // ceil(log2(units))
}

const ChunkPool::Root& ChunkPool::root_of(uint64_t offset) const {
  // Roots are in increasing offset: the last one starting at or before `offset`.
  auto it = std::upper_bound(roots_.begin(), roots_.end(), offset,
                             [](uint64_t o, const Root& r) { return o < r.offset; });
  return *(it - 1);
}

bool ChunkPool::can_allocate(uint64_t bytes) const {
  if (bytes > largest_class_bytes()) return false;
  for (int k = class_for(bytes); k < classes(); ++k)
    if (!free_[k].empty()) return true;
  return false;
}

std::optional<Chunk> ChunkPool::allocate(uint64_t bytes) {
  if (bytes > largest_class_bytes()) return std::nullopt;
  const int c = class_for(bytes);
  int k = c;
  while (k < classes() && free_[k].empty()) ++k;
  if (k == classes()) return std::nullopt;
  const uint64_t offset = *free_[k].begin();
  free_[k].erase(free_[k].begin());
  while (k > c) {  // split: keep the lower half, free the upper
    --k;
    free_[k].insert(offset + class_bytes(k));
  }
  allocated_.emplace(offset, c);
  used_ += class_bytes(c);
  high_water_ = std::max(high_water_, used_);
  return Chunk{offset, class_bytes(c), c};
}

void ChunkPool::release(const Chunk& chunk) {
  const auto it = allocated_.find(chunk.offset);
  if (it == allocated_.end() || it->second != chunk.size_class)
    throw std::logic_error("release of a chunk that is not allocated: offset " +
                           std::to_string(chunk.offset) + ", class " +
                           std::to_string(chunk.size_class));
  allocated_.erase(it);
  used_ -= class_bytes(chunk.size_class);
  const Root& root = root_of(chunk.offset);
  uint64_t offset = chunk.offset;
  int k = chunk.size_class;
  while (k < root.size_class) {
    const uint64_t buddy = root.offset + ((offset - root.offset) ^ class_bytes(k));
    const auto b = free_[k].find(buddy);
    if (b == free_[k].end()) break;
    free_[k].erase(b);
    offset = std::min(offset, buddy);
    ++k;
  }
  free_[k].insert(offset);
}

bool ChunkPool::is_allocated(const Chunk& chunk) const {
  const auto it = allocated_.find(chunk.offset);
  return it != allocated_.end() && it->second == chunk.size_class &&
         chunk.bytes == class_bytes(chunk.size_class);
}

uint64_t ChunkPool::largest_free_chunk() const {
  for (int k = classes() - 1; k >= 0; --k)
    if (!free_[k].empty()) return class_bytes(k);
  return 0;
}

std::string ChunkPool::check() const {
  struct Piece {
    uint64_t offset;
    int size_class;
    bool free;
  };
  std::vector<Piece> pieces;
  uint64_t used = 0;
  for (int k = 0; k < classes(); ++k)
    for (uint64_t o : free_[k]) pieces.push_back({o, k, true});
  for (const auto& [o, k] : allocated_) {
    pieces.push_back({o, k, false});
    used += class_bytes(k);
  }
  std::sort(pieces.begin(), pieces.end(),
            [](const Piece& a, const Piece& b) { return a.offset < b.offset; });
  uint64_t next = 0;
  for (const Piece& p : pieces) {
    const std::string at =
        "chunk at " + std::to_string(p.offset) + " of class " + std::to_string(p.size_class);
    if (p.offset != next)
      return at + (p.offset < next ? " overlaps the one before" : " leaves a gap before it");
    const Root& root = root_of(p.offset);
    const uint64_t end = p.offset + class_bytes(p.size_class);
    if (p.size_class > root.size_class || end > root.offset + class_bytes(root.size_class) ||
        (p.offset - root.offset) % class_bytes(p.size_class) != 0)
      return at + " is not a buddy block of its root";
    if (p.free && p.size_class < root.size_class) {
      const uint64_t buddy = root.offset + ((p.offset - root.offset) ^ class_bytes(p.size_class));
      if (free_[p.size_class].count(buddy)) return at + " and its free buddy were not merged";
    }
    next = end;
  }
  if (next != pool_bytes_)
    return "the chunks end at " + std::to_string(next) + ", the pool at " +
           std::to_string(pool_bytes_);
  if (used != used_)
    return "used bytes " + std::to_string(used_) + " but the allocated chunks hold " +
           std::to_string(used);
  if (high_water_ < used_ || high_water_ > pool_bytes_)
    return "high water " + std::to_string(high_water_) + " outside [used, pool]";
  return {};
}

TileCache::Acquired TileCache::acquire(uint32_t tile, uint64_t bytes, uint64_t now,
                                       uint64_t protect_from) {
  if (tiles_.count(tile))
    throw std::logic_error("tile " + std::to_string(tile) + " already holds a chunk");
  Acquired out;
  if (bytes > pool_.largest_class_bytes()) return out;
  const int c = pool_.class_for(bytes);
  if (!pool_.can_allocate(bytes) &&
      pool_.free_bytes() + evictable_bytes(protect_from) < pool_.class_bytes(c))
    return out;
  while (!pool_.can_allocate(bytes)) {
    // The oldest age holding a chunk of class >= c, and there the tightest such chunk.
    auto victim = lru_.end();
    for (auto it = lru_.begin(); it != lru_.end() && it->first < protect_from; ++it) {
      if (victim != lru_.end() && it->first != victim->first) break;
      const int k = tiles_.at(it->second).chunk.size_class;
      if (k >= c && (victim == lru_.end() || k < tiles_.at(victim->second).chunk.size_class))
        victim = it;
    }
    if (victim == lru_.end()) {  // no single chunk holds it: the oldest goes, buddies may merge
      if (lru_.empty() || lru_.begin()->first >= protect_from) return out;
      victim = lru_.begin();
    }
    const uint32_t evicted = victim->second;
    release(evicted);
    out.evicted.push_back(evicted);
    ++evictions_;
  }
  out.chunk = pool_.allocate(bytes);
  tiles_.emplace(tile, Entry{*out.chunk, now});
  lru_.emplace(now, tile);
  return out;
}

uint64_t TileCache::evictable_bytes(uint64_t protect_from) const {
  uint64_t total = 0;
  for (auto it = lru_.begin(); it != lru_.end() && it->first < protect_from; ++it)
    total += tiles_.at(it->second).chunk.bytes;
  return total;
}

TileCache::Moved TileCache::move(uint32_t tile, uint64_t bytes, uint64_t now,
                                 uint64_t protect_from) {
  auto it = tiles_.find(tile);
  if (it == tiles_.end())
    throw std::logic_error("tile " + std::to_string(tile) + " holds no chunk to move");
  const Entry old = it->second;
  // Out of the index while the new chunk is found, so that it is neither evicted nor counted.
  lru_.erase({old.last_use, tile});
  tiles_.erase(it);
  Moved out{acquire(tile, bytes, now, protect_from), old.chunk};
  if (out.acquired.chunk) {
    pool_.release(old.chunk);
  } else {
    tiles_.emplace(tile, old);
    lru_.emplace(old.last_use, tile);
  }
  return out;
}

void TileCache::touch(uint32_t tile, uint64_t now) {
  auto it = tiles_.find(tile);
  if (it == tiles_.end() || it->second.last_use == now) return;
  lru_.erase({it->second.last_use, tile});
  it->second.last_use = now;
  lru_.emplace(now, tile);
}

void TileCache::release(uint32_t tile) {
  auto it = tiles_.find(tile);
  if (it == tiles_.end()) return;
  pool_.release(it->second.chunk);
  lru_.erase({it->second.last_use, tile});
  tiles_.erase(it);
}

const Chunk* TileCache::chunk_of(uint32_t tile) const {
  auto it = tiles_.find(tile);
  return it == tiles_.end() ? nullptr : &it->second.chunk;
}

uint64_t TileCache::last_use(uint32_t tile) const {
  auto it = tiles_.find(tile);
  return it == tiles_.end() ? 0 : it->second.last_use;
}

std::string TileCache::check() const {
  if (std::string e = pool_.check(); !e.empty()) return e;
  if (tiles_.size() != pool_.allocated_chunks())
    return std::to_string(tiles_.size()) + " tiles but " +
           std::to_string(pool_.allocated_chunks()) + " allocated chunks";
  if (lru_.size() != tiles_.size()) return "the LRU index and the tiles differ in size";
  uint64_t bytes = 0;
  for (const auto& [tile, e] : tiles_) {
    if (!pool_.is_allocated(e.chunk))
      return "tile " + std::to_string(tile) + "'s chunk is not allocated in the pool";
    if (!lru_.count({e.last_use, tile}))
      return "tile " + std::to_string(tile) + " is missing from the LRU index";
    bytes += e.chunk.bytes;
  }
  if (bytes != pool_.used_bytes()) return "the tiles' chunks do not add up to the used bytes";
  return {};
}

}  // namespace terrain
