// G7's paging half: uploads within the cap, the bytes in the pool always the tile's own, the
// frame never waiting for a slow reader, prefetch along the extrapolated path.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "paging_test_support.hpp"
#include "terrain/pager.hpp"

namespace {

using paging_test::GatedSource;
using paging_test::Mirror;
using paging_test::SyntheticSource;
using terrain::CameraSample;
using terrain::Pager;
using terrain::PagerOptions;
using terrain::TileRequest;

constexpr uint64_t KiB = 1024;

CameraSample at(double t, glm::dvec3 p) {
  CameraSample c;
  c.time = t;
  c.position = p;
  return c;
}

// Random asks over 40 tiles of 4 levels (finest 8–24 K vertices × 8 B) in a 1.5 MiB pool with a
// 24 KiB cap: evictions, moves and levels split over frames. Every frame: the ops write at most
// the cap, the pool stays within its size, and every drawn tile's bytes in the mirror are the
// tile's own at the drawn level.
TEST(Pager, UploadsStayWithinTheCapAndTheBytesAreTheTiles) {
  auto source = std::make_shared<SyntheticSource>(40, 4, 128);
  PagerOptions o;
  o.pool_bytes = 1536 * KiB;
  o.min_chunk = 4 * KiB;
  o.upload_cap = 24 * KiB;
  o.prefetch_horizons.clear();
  Pager pager(source, o);
  Mirror mirror(o.pool_bytes);
  std::mt19937 rng(7);
  uint64_t evictions = 0, moved = 0, split_frames = 0, drawn = 0, max_upload = 0;
  std::vector<TileRequest> asks;
  for (uint64_t f = 1; f <= 3000; ++f) {
    if (f % 40 == 1) {  // a new view every 40 frames: 6..14 tiles at random levels
      asks.clear();
      const int n = 6 + static_cast<int>(rng() % 9);
      for (int i = 0; i < n; ++i) {
        const uint32_t t = rng() % 40;
        bool dup = false;
        for (const auto& a : asks) dup |= a.tile == t;
        if (!dup) asks.push_back({t, static_cast<uint32_t>(rng() % 4)});
      }
    }
    const auto plan = pager.frame(f, asks, at(f / 60.0, {0, 0, 0}));
    uint64_t written = 0;
    for (const auto& op : plan.ops)
      if (op.kind == terrain::PoolOp::Write) written += op.bytes;
    ASSERT_EQ(written, plan.stats.upload_bytes);
    ASSERT_LE(plan.stats.upload_bytes, o.upload_cap) << "frame " << f;
    ASSERT_LE(plan.stats.high_water, o.pool_bytes);
    ASSERT_EQ(plan.stats.pool_used + plan.stats.pool_free, o.pool_bytes);
    max_upload = std::max(max_upload, plan.stats.upload_bytes);
    mirror.apply(plan.ops);
    for (const auto& d : plan.draws) {
      if (d.level < 0) continue;
      ASSERT_GE(static_cast<uint32_t>(d.level), d.wanted_level);
      ASSERT_EQ(paging_test::check_draw(mirror.bytes, d, *source), "") << "frame " << f;
      ++drawn;
    }
    evictions += plan.stats.evictions;
    moved += plan.stats.moved_bytes;
    if (plan.stats.upload_bytes == o.upload_cap) ++split_frames;
    pager.wait_idle();  // the reads of this frame done: the run does not depend on timing
  }
  EXPECT_EQ(max_upload, o.upload_cap);
  EXPECT_GT(evictions, 100u);
  EXPECT_GT(moved, 0u);
  EXPECT_GT(split_frames, 100u);
  EXPECT_GT(drawn, 10000u);
  EXPECT_EQ(pager.cache().check(), "");
}

// Once the asks stop changing, everything asked becomes resident at the level asked.
TEST(Pager, AStillViewBecomesResident) {
  auto source = std::make_shared<SyntheticSource>(16, 5, 64);
  PagerOptions o;
  o.pool_bytes = 64 << 20;
  o.upload_cap = 64 * KiB;
  o.prefetch_horizons.clear();
  Pager pager(source, o);
  std::vector<TileRequest> asks;
  for (uint32_t t = 0; t < 16; ++t) asks.push_back({t, t % 5});
  terrain::PagerFrameStats last;
  for (uint64_t f = 1; f <= 2000; ++f) {
    last = pager.frame(f, asks, at(f / 60.0, {})).stats;
    if (last.missing_levels == 0) break;
    pager.wait_idle();
  }
  EXPECT_EQ(last.missing_levels, 0u);
  EXPECT_EQ(last.resident_tiles, 16u);
  EXPECT_EQ(last.evictions, 0u);
}

// The frame with a reader that does not return: 100 frames go by, each tile undrawable and
// counted; then the reader is let go and the tiles arrive. A frame that waited for the reader
// would hang here (ctest's timeout fails it).
TEST(Pager, TheFrameNeverWaitsForTheReader) {
  auto source = std::make_shared<GatedSource>(8, 3, 64);
  PagerOptions o;
  o.prefetch_horizons.clear();
  Pager pager(source, o);
  std::vector<TileRequest> asks;
  for (uint32_t t = 0; t < 8; ++t) asks.push_back({t, 0});
  for (uint64_t f = 1; f <= 100; ++f) {
    const auto plan = pager.frame(f, asks, at(f / 60.0, {}));
    ASSERT_EQ(plan.stats.undrawable, 8u);
    ASSERT_EQ(plan.stats.missing_levels, 8u);
    ASSERT_EQ(plan.stats.level_deficit, 8u * 3);
    ASSERT_TRUE(plan.ops.empty());
    for (const auto& d : plan.draws) ASSERT_EQ(d.level, -1);
    if (f == 1) {
      while (source->waiting == 0) std::this_thread::yield();  // the thread is in the reader
    }
  }
  EXPECT_EQ(source->waiting, 1u);  // one read in flight, the rest queued behind it
  EXPECT_EQ(source->reads, 0u);
  source->open();
  uint64_t missing = 8;
  for (uint64_t f = 101; f <= 5000 && missing; ++f) {
    missing = pager.frame(f, asks, at(f / 60.0, {})).stats.missing_levels;
    pager.wait_idle();
  }
  EXPECT_EQ(missing, 0u);
}

// Quadratic motion is extrapolated exactly from three samples, linear from two.
TEST(Pager, ExtrapolationIsExactForQuadraticPaths) {
  auto p = [](double t) { return glm::dvec3(3 + 2 * t + 0.5 * t * t, -1 + 4 * t, 7 - t * t); };
  const std::vector<CameraSample> h = {at(1.0, p(1.0)), at(1.5, p(1.5)), at(2.25, p(2.25))};
  const std::vector<double> horizons = {0.25, 1.0};
  const auto e = Pager::extrapolate(h, horizons);
  ASSERT_EQ(e.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const glm::dvec3 want = p(2.25 + horizons[i]);
    EXPECT_NEAR(e[i].time, 2.25 + horizons[i], 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(e[i].position[k], want[k], 1e-12);
  }
  const std::vector<CameraSample> two = {at(0, {0, 0, 0}), at(0.5, {1, 2, 0})};
  const auto l = Pager::extrapolate(two, horizons);
  EXPECT_NEAR(l[1].position.x, 3, 1e-12);
  EXPECT_NEAR(l[1].position.y, 6, 1e-12);
  EXPECT_TRUE(Pager::extrapolate(std::span(two).first(1), horizons).empty());
}

// A camera flying along a row of 64 tiles at 2 tiles a second, asking for the tiles within 3
// tiles ahead and behind (finest at its own tile, one level coarser per tile of distance). With
// prefetch along the extrapolated path the tiles entering the view are mostly resident when
// first asked for; without it every one is a miss.
TEST(Pager, PrefetchAlongThePathTurnsMissesIntoHits) {
  auto select = [](const CameraSample& c) {
    std::vector<TileRequest> r;
    const int here = static_cast<int>(std::floor(c.position.x));
    for (int t = here - 3; t <= here + 3; ++t)
      if (t >= 0 && t < 64) r.push_back({uint32_t(t), uint32_t(std::min(3, std::abs(t - here)))});
    return r;
  };
  auto run = [&](bool prefetch) {
    auto source = std::make_shared<SyntheticSource>(64, 4, 64);
    PagerOptions o;
    o.pool_bytes = 8 << 20;
    o.upload_cap = 256 * KiB;
    if (!prefetch) o.prefetch_horizons.clear();
    Pager pager(source, o, select);
    terrain::PagerFrameStats total;
    for (uint64_t f = 1; f <= 1500; ++f) {
      const CameraSample c = at(f / 60.0, {2.0 * f / 60.0, 0.5, 100});
      const auto plan = pager.frame(f, select(c), c);
      total.prefetch_hits += plan.stats.prefetch_hits;
      total.prefetch_misses += plan.stats.prefetch_misses;
      total.missing_levels += plan.stats.missing_levels;
      pager.wait_idle();
    }
    return total;
  };
  const auto with = run(true), without = run(false);
  EXPECT_EQ(without.prefetch_hits, 0u);
  EXPECT_GT(without.prefetch_misses, 100u);
  EXPECT_GT(with.prefetch_hits, 4 * with.prefetch_misses);
  EXPECT_LT(with.missing_levels, without.missing_levels / 4);
  std::printf(
      "prefetch on: %llu hits, %llu misses, %llu missing-level tile frames; off: %llu, %llu, "
      "%llu\n",
      (unsigned long long)with.prefetch_hits, (unsigned long long)with.prefetch_misses,
      (unsigned long long)with.missing_levels, (unsigned long long)without.prefetch_hits,
      (unsigned long long)without.prefetch_misses, (unsigned long long)without.missing_levels);
}

// Prefetch of tiles the frame never asks for stops at the staging budget: what is read and not
// taken stays within it and one piece (the largest here: 3 K vertices × 8 B + 3 × 3 K × 4 B);
// when the prediction moves on, the stale pieces make room for the new ones.
TEST(Pager, StagingStaysWithinItsBudget) {
  auto source = std::make_shared<SyntheticSource>(64, 4, 16);
  PagerOptions o;
  o.staging_bytes = 256 * KiB;
  o.upload_cap = 1;  // the frame takes almost nothing from staging
  uint32_t shift = 0;
  auto elsewhere = [&shift](const CameraSample&) {
    std::vector<TileRequest> r;
    for (uint32_t t = 0; t < 16; ++t) r.push_back({(t + shift) % 64, 0});
    return r;
  };
  Pager pager(source, o, elsewhere);
  const uint64_t largest_piece = 3 * 1024 * 8 + 3 * 3 * 1024 * 4;
  uint64_t most = 0, reads_before_last_move = 0;
  for (uint64_t f = 1; f <= 200; ++f) {
    shift = static_cast<uint32_t>(f / 10 * 16);  // the thread is idle: no race on shift
    if (f == 190) reads_before_last_move = source->reads;
    pager.frame(f, {}, at(f / 60.0, {double(f), 0, 0}));
    pager.wait_idle();
    most = std::max(most, pager.staged_bytes());
    ASSERT_LE(pager.staged_bytes(), o.staging_bytes + largest_piece) << "frame " << f;
  }
  EXPECT_GT(most, o.staging_bytes / 2);  // prefetch did fill it
  EXPECT_GT(source->reads, reads_before_last_move);
}

}  // namespace
