// G7's allocator half: the buddy pool and the LRU/tightest-fit tile cache, on the CPU alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "terrain/chunk_pool.hpp"

namespace {

using terrain::Chunk;
using terrain::ChunkPool;
using terrain::TileCache;

constexpr uint64_t KiB = 1024;

TEST(ChunkPool, ClassesAreTightestPowersOfTwo) {
  ChunkPool pool(1024 * KiB, 32 * KiB);  // 32 units: one root of class 5
  EXPECT_EQ(pool.classes(), 6);
  EXPECT_EQ(pool.class_for(1), 0);
  EXPECT_EQ(pool.class_for(32 * KiB), 0);
  EXPECT_EQ(pool.class_for(32 * KiB + 1), 1);
  EXPECT_EQ(pool.class_for(100 * KiB), 2);  // 128 KiB
  const auto a = pool.allocate(100 * KiB);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->bytes, 128 * KiB);
  EXPECT_EQ(a->offset, 0u);
  // The split left free chunks of 128, 256 and 512 KiB; a 32 KiB request splits the 128.
  const auto b = pool.allocate(1);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->offset, 128 * KiB);
  EXPECT_EQ(pool.largest_free_chunk(), 512 * KiB);
  EXPECT_EQ(pool.used_bytes(), 160 * KiB);
  EXPECT_EQ(pool.check(), "");
  pool.release(*a);
  pool.release(*b);
  EXPECT_EQ(pool.largest_free_chunk(), 1024 * KiB);  // all merged back
  EXPECT_EQ(pool.high_water_bytes(), 160 * KiB);
  EXPECT_EQ(pool.check(), "");
  EXPECT_THROW(pool.release(*b), std::logic_error);  // double free
  EXPECT_FALSE(pool.allocate(1024 * KiB + 1));
}

TEST(ChunkPool, AnyPoolSizeIsCarvedIntoRoots) {
  ChunkPool pool(7 * 32 * KiB + 100, 32 * KiB);  // 7 units: roots of 4, 2 and 1
  EXPECT_EQ(pool.pool_bytes(), 7 * 32 * KiB);
  EXPECT_EQ(pool.largest_free_chunk(), 4 * 32 * KiB);
  std::vector<Chunk> all;
  while (auto c = pool.allocate(1)) all.push_back(*c);
  EXPECT_EQ(all.size(), 7u);
  EXPECT_EQ(pool.free_bytes(), 0u);
  for (const Chunk& c : all) pool.release(c);
  EXPECT_EQ(pool.check(), "");
  EXPECT_EQ(pool.largest_free_chunk(), 4 * 32 * KiB);  // roots never merge with each other
  EXPECT_THROW(ChunkPool(100, 32 * KiB), std::invalid_argument);
  EXPECT_THROW(ChunkPool(1 << 20, 3000), std::invalid_argument);
}

TEST(TileCache, EvictsLeastRecentlyUsedThenTightest) {
  TileCache cache(ChunkPool(8 * 32 * KiB, 32 * KiB));  // 8 units
  // Tiles 1..4 of 2 units each fill the pool at frames 1, 2, 3, 4.
  for (uint32_t t = 1; t <= 4; ++t) ASSERT_TRUE(cache.acquire(t, 64 * KiB, t, t).chunk);
  cache.touch(1, 5);  // tile 2 is now the oldest
  auto a = cache.acquire(9, 64 * KiB, 6, 6);
  ASSERT_TRUE(a.chunk);
  EXPECT_EQ(a.evicted, std::vector<uint32_t>{2});
  // 4 units: no single chunk holds them; the oldest (3, then 4, which is 3's buddy) go.
  auto b = cache.acquire(10, 128 * KiB, 7, 7);
  ASSERT_TRUE(b.chunk);
  EXPECT_EQ(b.evicted, (std::vector<uint32_t>{3, 4}));
  // Everything is in use at frame 7 or later: nothing may go and nothing does.
  auto c = cache.acquire(11, 32 * KiB, 8, 5);
  EXPECT_FALSE(c.chunk);
  EXPECT_TRUE(c.evicted.empty());
  EXPECT_EQ(cache.check(), "");
}

TEST(TileCache, SameAgePrefersTheTightestChunk) {
  TileCache cache(ChunkPool(8 * 32 * KiB, 32 * KiB));
  ASSERT_TRUE(cache.acquire(1, 128 * KiB, 1, 1).chunk);  // 4 units
  ASSERT_TRUE(cache.acquire(2, 64 * KiB, 1, 1).chunk);   // 2 units
  ASSERT_TRUE(cache.acquire(3, 64 * KiB, 1, 1).chunk);   // 2 units
  auto a = cache.acquire(4, 50 * KiB, 2, 2);             // 2 units: tile 2, not tile 1
  ASSERT_TRUE(a.chunk);
  EXPECT_EQ(a.evicted, std::vector<uint32_t>{2});
  EXPECT_EQ(cache.check(), "");
}

// G7: 10^6 random acquires, touches, moves and releases over a small pool under pressure;
// every 10^4 operations the pool's own check and an independent one (the chunks the test was
// given: inside the pool, disjoint, adding up to the used bytes); protected tiles are never
// evicted; at the end everything released leaves the pool whole.
TEST(TileCache, SoakOfAMillionOperations) {
  const uint64_t pool_bytes = 4096 * KiB + 3 * 4 * KiB;  // not a power of two: 3 roots
  TileCache cache(ChunkPool(pool_bytes, 4 * KiB));
  std::mt19937_64 rng(20061);
  std::map<uint32_t, Chunk> mine;  // what the test was handed, kept apart from the cache
  std::map<uint32_t, uint64_t> used_at;
  uint64_t frame = 1, failed = 0, evicted = 0, moves = 0;
  auto size = [&] {  // log-uniform 1 B .. 512 KiB
    return std::max<uint64_t>(1,
                              uint64_t(std::exp2(std::uniform_real_distribution(0.0, 19.0)(rng))));
  };
  auto independent_check = [&]() -> std::string {
    std::vector<Chunk> chunks;
    uint64_t bytes = 0;
    for (const auto& [t, c] : mine) {
      chunks.push_back(c);
      bytes += c.bytes;
    }
    std::sort(chunks.begin(), chunks.end(),
              [](const Chunk& a, const Chunk& b) { return a.offset < b.offset; });
    for (size_t i = 0; i < chunks.size(); ++i) {
      if (chunks[i].offset + chunks[i].bytes > cache.pool().pool_bytes()) return "outside";
      if (i && chunks[i - 1].offset + chunks[i - 1].bytes > chunks[i].offset) return "overlap";
    }
    if (bytes != cache.pool().used_bytes()) return "leak: used bytes differ from the chunks";
    if (cache.pool().high_water_bytes() > cache.pool().pool_bytes()) return "high water";
    return {};
  };
  auto took = [&](uint32_t tile, const TileCache::Acquired& a, uint64_t protect_from) {
    for (uint32_t e : a.evicted) {
      EXPECT_LT(used_at.at(e), protect_from) << "evicted a protected tile " << e;
      mine.erase(e);
      ++evicted;
    }
    if (a.chunk) {
      EXPECT_GE(a.chunk->bytes, 1u);
      mine[tile] = *a.chunk;
      used_at[tile] = frame;
    }
  };
  for (int op = 0; op < 1'000'000; ++op) {
    if (op % 50 == 0) ++frame;
    const uint32_t tile = static_cast<uint32_t>(rng() % 3000);
    const uint64_t protect_from = frame - rng() % 4;
    const int kind = static_cast<int>(rng() % 10);
    if (kind < 4) {  // acquire or move
      const uint64_t bytes = size();
      if (mine.count(tile)) {
        const Chunk before = mine[tile];
        auto m = cache.move(tile, bytes, frame, protect_from);
        took(tile, m.acquired, protect_from);
        if (m.acquired.chunk) {
          EXPECT_EQ(m.moved_from.offset, before.offset);
          ++moves;
        } else {
          ++failed;
        }
        ASSERT_GE(mine[tile].bytes, m.acquired.chunk ? bytes : 0);
      } else {
        const auto a = cache.acquire(tile, bytes, frame, protect_from);
        took(tile, a, protect_from);
        if (a.chunk)
          ASSERT_GE(a.chunk->bytes, bytes);
        else
          ++failed;
      }
    } else if (kind < 8) {
      if (mine.count(tile)) {
        cache.touch(tile, frame);
        used_at[tile] = frame;
      }
    } else {
      cache.release(tile);
      mine.erase(tile);
    }
    if (op % 10'000 == 0) {
      ASSERT_EQ(cache.check(), "") << "after " << op << " operations";
      ASSERT_EQ(independent_check(), "") << "after " << op << " operations";
      ASSERT_EQ(cache.tiles(), mine.size());
    }
  }
  ASSERT_EQ(cache.check(), "");
  ASSERT_EQ(independent_check(), "");
  EXPECT_GT(evicted, 10'000u);  // the pool was under pressure
  EXPECT_GT(moves, 10'000u);
  EXPECT_GT(failed, 0u);
  for (const auto& [t, c] : mine) cache.release(t);
  EXPECT_EQ(cache.pool().used_bytes(), 0u);
  EXPECT_EQ(cache.pool().allocated_chunks(), 0u);
  EXPECT_EQ(cache.pool().largest_free_chunk(), 4096 * KiB);
  EXPECT_EQ(cache.check(), "");
  EXPECT_EQ(cache.evictions(), evicted);
}

}  // namespace
