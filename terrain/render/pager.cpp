#include "terrain/pager.hpp"

#include <algorithm>
#include <cstring>
#include <glm/geometric.hpp>
#include <stdexcept>

namespace terrain {

uint64_t TileShape::index_bytes_before_end(uint32_t level) const {
  uint64_t bytes = 0;
  for (uint32_t l = level; l < levels; ++l) bytes += uint64_t{index_count[l]} * 4;
  return bytes;
}

uint64_t TileShape::bytes_for(uint32_t finest) const {
  return uint64_t{block_end[finest]} * stride + index_bytes_before_end(finest);
}

std::shared_ptr<const TileShape> DatasetSource::shape_of(const TileView& view) {
  auto shape = std::make_shared<TileShape>();
  shape->levels = view.header->levels;
  shape->stride = (4 + (shape->levels - 1) + 3) & ~3u;
  for (const LevelEntry& e : view.levels) {
    shape->block_end.push_back(e.block_end);
    shape->index_count.push_back(e.index_count);
  }
  return shape;
}

LevelPiece DatasetSource::piece_of(const TileView& view, std::shared_ptr<const TileShape> shape,
                                   uint32_t level) {
  LevelPiece piece;
  piece.level = level;
  const uint32_t first = shape->first_new_vertex(level), end = shape->block_end[level];
  const uint32_t morphs = shape->levels - 1, stride = shape->stride;
  piece.vertex_bytes.assign(size_t{end - first} * stride, 0);
  for (uint32_t v = first; v < end; ++v) {
    uint8_t* out = piece.vertex_bytes.data() + size_t{v - first} * stride;
    std::memcpy(out, &view.vertices[v], 4);
    if (morphs) std::memcpy(out + 4, view.morph.data() + size_t{v} * morphs, morphs);
  }
  const auto indices = view.level_indices(level);
  piece.index_bytes.resize(indices.size_bytes());
  std::memcpy(piece.index_bytes.data(), indices.data(), indices.size_bytes());
  piece.shape = std::move(shape);
  return piece;
}

LevelPiece DatasetSource::read_piece(uint32_t tile, uint32_t level) {
  auto it = tiles_.find(tile);
  if (it == tiles_.end()) {
    const TileView view = dataset_.tile(tile);  // checks the checksum and the sections
    it = tiles_.emplace(tile, std::make_pair(view, shape_of(view))).first;
  }
  if (level >= it->second.second->levels)
    throw FormatError("tile " + std::to_string(tile) + " has no level " + std::to_string(level));
  return piece_of(it->second.first, it->second.second, level);
}

Pager::Pager(std::shared_ptr<TileSource> source, PagerOptions options, PrefetchSelection prefetch)
    : source_(std::move(source)),
      options_(std::move(options)),
      prefetch_(std::move(prefetch)),
      levels_(source_->levels()),
      cache_(ChunkPool(options_.pool_bytes, options_.min_chunk)) {
  if (options_.upload_cap == 0) throw std::invalid_argument("the upload cap must be above 0");
  thread_ = std::thread([this] { paging_thread(); });
}

Pager::~Pager() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

std::vector<CameraSample> Pager::extrapolate(std::span<const CameraSample> history,
                                             std::span<const double> horizons) {
  std::vector<CameraSample> out;
  const size_t n = history.size();
  if (n < 2) return out;
  for (double h : horizons) {
    const CameraSample& last = history[n - 1];
    const double t = last.time + h;
    CameraSample c;
    c.time = t;
    if (n == 2) {  // linear
      const CameraSample& a = history[0];
      const double dt = last.time - a.time;
      const double s = dt > 0 ? (t - last.time) / dt : 0;
      c.position = last.position + s * (last.position - a.position);
      c.forward = last.forward + s * (last.forward - a.forward);
      c.up = last.up + s * (last.up - a.up);
    } else {  // the quadratic through the last three (Lagrange)
      const CameraSample &a = history[n - 3], &b = history[n - 2];
      const double t0 = a.time, t1 = b.time, t2 = last.time;
      if (!(t0 < t1 && t1 < t2)) continue;
      const double l0 = (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2));
      const double l1 = (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2));
      const double l2 = (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
      c.position = l0 * a.position + l1 * b.position + l2 * last.position;
      c.forward = l0 * a.forward + l1 * b.forward + l2 * last.forward;
      c.up = l0 * a.up + l1 * b.up + l2 * last.up;
    }
    if (glm::length(c.forward) == 0) c.forward = last.forward;
    c.forward = glm::normalize(c.forward);
    c.up = c.up - glm::dot(c.up, c.forward) * c.forward;
    c.up = glm::length(c.up) > 0 ? glm::normalize(c.up) : last.up;
    out.push_back(c);
  }
  return out;
}

std::shared_ptr<const LevelPiece> Pager::take_piece(uint32_t tile, uint32_t level) {
  std::lock_guard lock(mutex_);
  const auto it = ready_.find({tile, level});
  if (it == ready_.end()) return nullptr;
  auto piece = it->second.piece;
  ready_order_.erase(it->second.order);
  ready_.erase(it);
  ready_bytes_ -= piece->bytes();
  taken_[tile] = level;
  return piece;
}

void Pager::evicted(uint32_t tile) {
  TileState& st = tiles_[tile];
  st.resident = UINT32_MAX;
  st.pending.reset();
  st.partial = 0;
  st.asked = UINT32_MAX;
  evicted_.push_back(tile);
}

bool Pager::grow(uint32_t tile, uint32_t level, uint64_t frame, uint64_t protect_from,
                 FramePlan& plan) {
  TileState& st = tiles_[tile];
  while (st.resident == UINT32_MAX || st.resident > level) {
    const uint32_t l = next_level(st);
    if (!st.pending) {
      st.pending = take_piece(tile, l);
      st.partial = 0;
      if (!st.pending) return true;  // not read yet: the frame goes on without it
      if (st.pending->level != l || !st.pending->shape || st.pending->shape->levels != levels_)
        throw std::logic_error("a piece of the wrong level or shape for tile " +
                               std::to_string(tile));
      st.shape = st.pending->shape;
    }
    const TileShape& shape = *st.shape;
    const uint64_t need = shape.bytes_for(l);
    const Chunk* chunk = cache_.chunk_of(tile);
    if (!chunk || chunk->bytes < need) {
      // Room for the level asked for at once (one move, not one a level), else for l alone.
      std::optional<Chunk> got;
      std::vector<uint32_t> gone;
      std::optional<Chunk> from;
      for (uint64_t bytes : {shape.bytes_for(std::min(level, l)), need}) {
        if (chunk) {
          auto moved = cache_.move(tile, bytes, frame, protect_from);
          gone = std::move(moved.acquired.evicted);
          got = moved.acquired.chunk;
          from = moved.moved_from;
        } else {
          auto acquired = cache_.acquire(tile, bytes, frame, protect_from);
          gone = std::move(acquired.evicted);
          got = acquired.chunk;
        }
        for (uint32_t e : gone) evicted(e);
        plan.stats.evictions += gone.size();
        if (got) break;
      }
      if (!got) return true;  // no room: drawn at what it has
      if (from && st.resident != UINT32_MAX) {
        // The resident levels follow the tile on the GPU; a half-written level starts again.
        const uint64_t vbytes = uint64_t{shape.block_end[st.resident]} * shape.stride;
        const uint64_t ibytes = shape.index_bytes_before_end(st.resident);
        plan.ops.push_back({PoolOp::Copy, got->offset, vbytes, nullptr, nullptr, from->offset});
        plan.ops.push_back({PoolOp::Copy, got->offset + got->bytes - ibytes, ibytes, nullptr,
                            nullptr, from->offset + from->bytes - ibytes});
        plan.stats.moved_bytes += vbytes + ibytes;
      }
      st.partial = 0;
      chunk = cache_.chunk_of(tile);
    }
    const uint64_t left = frame_cap_ - plan.stats.upload_bytes;
    if (left == 0) return false;
    const LevelPiece& piece = *st.pending;
    const uint64_t vdst = chunk->offset + uint64_t{shape.first_new_vertex(l)} * shape.stride;
    const uint64_t idst = chunk->offset + chunk->bytes - shape.index_bytes_before_end(l);
    const uint64_t vsize = piece.vertex_bytes.size(),
                   end = std::min(piece.bytes(), st.partial + left);
    if (st.partial < vsize) {
      const uint64_t n = std::min(end, vsize) - st.partial;
      plan.ops.push_back({PoolOp::Write, vdst + st.partial, n, st.pending,
                          piece.vertex_bytes.data() + st.partial, 0});
    }
    if (end > vsize) {
      const uint64_t from = std::max(st.partial, vsize) - vsize;
      plan.ops.push_back({PoolOp::Write, idst + from, end - vsize - from, st.pending,
                          piece.index_bytes.data() + from, 0});
    }
    plan.stats.upload_bytes += end - st.partial;
    st.partial = end;
    if (st.partial < piece.bytes()) return false;  // the cap is spent mid-level
    st.resident = l;
    st.pending.reset();
    st.partial = 0;
  }
  return true;
}

FramePlan Pager::frame(uint64_t frame, std::span<const TileRequest> wanted,
                       const CameraSample& camera, uint64_t cap) {
  FramePlan plan;
  frame_cap_ = std::min(cap, options_.upload_cap);
  std::vector<TileRequest> prefetched;
  std::unordered_map<uint32_t, bool> failed;
  {
    std::lock_guard lock(mutex_);
    history_.push_back(camera);
    if (history_.size() > 3) history_.erase(history_.begin());
    prefetched = prefetched_;
    plan.stats.read_errors = read_errors_;
    failed = failed_;
  }
  // First asks, before this frame's uploads: resident already means prefetch brought it.
  for (const TileRequest& r : wanted) {
    TileState& st = tiles_[r.tile];
    if (st.asked == UINT32_MAX || st.asked > r.level) {
      if (st.resident != UINT32_MAX && st.resident <= r.level)
        ++plan.stats.prefetch_hits;
      else
        ++plan.stats.prefetch_misses;
      st.asked = r.level;
    }
    cache_.touch(r.tile, frame);
  }
  // Every asked tile's coarsest level first (so that each can be drawn), then the levels asked
  // for, front to back, then prefetch with what the cap leaves.
  bool cap_left = true;
  for (const TileRequest& r : wanted)
    if (cap_left && !failed.count(r.tile)) cap_left = grow(r.tile, levels_ - 1, frame, frame, plan);
  for (const TileRequest& r : wanted)
    if (cap_left && !failed.count(r.tile))
      cap_left = grow(r.tile, std::min(r.level, levels_ - 1), frame, frame, plan);
  const uint64_t protect =
      frame > options_.prefetch_protect_frames ? frame - options_.prefetch_protect_frames : 0;
  for (const TileRequest& r : prefetched)
    if (cap_left && !failed.count(r.tile))
      cap_left =
          grow(r.tile, std::min(r.level, levels_ - 1), frame, std::min(protect, frame), plan);

  // What is drawn, and the pieces still missing for the thread (in the same priority).
  std::vector<TileRequest> missing;
  for (const TileRequest& r : wanted) {
    const TileState& st = tiles_[r.tile];
    TileDraw d;
    d.tile = r.tile;
    d.wanted_level = r.level;
    if (st.resident != UINT32_MAX) {
      const Chunk* chunk = cache_.chunk_of(r.tile);
      const uint32_t l = std::max(st.resident, std::min(r.level, levels_ - 1));
      d.level = static_cast<int32_t>(l);
      d.resident = static_cast<int32_t>(st.resident);
      d.chunk_offset = chunk->offset;
      d.stride = st.shape->stride;
      d.index_offset = chunk->offset + chunk->bytes - st.shape->index_bytes_before_end(l);
      d.index_count = st.shape->index_count[l];
      if (l > r.level) {
        ++plan.stats.missing_levels;
        plan.stats.level_deficit += l - r.level;
      }
    } else {
      ++plan.stats.missing_levels;
      ++plan.stats.undrawable;
      plan.stats.level_deficit += levels_ - r.level;
    }
    plan.draws.push_back(d);
    if (failed.count(r.tile)) continue;
    for (uint32_t l = next_level(st) + 1; l-- > std::min(r.level, levels_ - 1);)
      if (!(st.pending && st.pending->level == l)) missing.push_back({r.tile, l});
  }
  for (const auto& [tile, st] : tiles_)
    if (st.resident != UINT32_MAX) {
      ++plan.stats.resident_tiles;
      plan.stats.resident_vertices += st.shape->block_end[st.resident];
    }
  const ChunkPool& pool = cache_.pool();
  plan.stats.pool_used = pool.used_bytes();
  plan.stats.pool_free = pool.free_bytes();
  plan.stats.largest_free_chunk = pool.largest_free_chunk();
  plan.stats.high_water = pool.high_water_bytes();
  {
    std::lock_guard lock(mutex_);
    demand_ = std::move(missing);
    for (uint32_t e : evicted_) taken_.erase(e);
    ++generation_;
  }
  evicted_.clear();
  wake_.notify_one();
  return plan;
}

// Reads one piece with the lock released (the read is the slow part), publishes it unless the
// frame has meanwhile taken that level or evicted the tile's claim.
void Pager::read_one(std::unique_lock<std::mutex>& lock, uint32_t tile, uint32_t level, uint64_t) {
  lock.unlock();
  std::shared_ptr<const LevelPiece> piece;
  bool failed = false;
  try {
    piece = std::make_shared<const LevelPiece>(source_->read_piece(tile, level));
  } catch (const std::exception&) {
    failed = true;
  }
  lock.lock();
  if (failed) {
    failed_[tile] = true;
    ++read_errors_;
    return;
  }
  if (ready_.count({tile, level})) return;
  ready_.emplace(std::make_pair(tile, level), Staged{piece, staged_count_});
  ready_order_.emplace(staged_count_++, std::make_pair(tile, level));
  ready_bytes_ += piece->bytes();
}

uint64_t Pager::staged_bytes() {
  std::lock_guard lock(mutex_);
  return ready_bytes_;
}

std::vector<TileRequest> Pager::predicted() {
  std::lock_guard lock(mutex_);
  return prefetched_;
}

void Pager::wait_idle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [&] { return stop_ || idle_generation_ == generation_; });
}

void Pager::paging_thread() {
  std::unique_lock lock(mutex_);
  uint64_t seen = 0;
  auto needed = [&](uint32_t tile, uint32_t level) {
    if (failed_.count(tile) || ready_.count({tile, level})) return false;
    const auto t = taken_.find(tile);
    return t == taken_.end() || t->second > level;
  };
  while (true) {
    if (generation_ == seen) {
      idle_generation_ = seen;
      idle_.notify_all();
    }
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    const std::vector<TileRequest> demand = demand_;
    bool fresher = false;
    for (const TileRequest& p : demand) {
      if (stop_) return;
      if (generation_ != seen) {
        fresher = true;
        break;
      }
      if (needed(p.tile, p.level)) read_one(lock, p.tile, p.level, seen);
    }
    if (fresher) continue;
    // Staging holds what the frame has not taken; the oldest of it goes first when full.
    while (ready_bytes_ > options_.staging_bytes && !ready_order_.empty()) {
      const auto it = ready_.find(ready_order_.begin()->second);
      ready_order_.erase(ready_order_.begin());
      ready_bytes_ -= it->second.piece->bytes();
      ready_.erase(it);
    }
    if (!prefetch_ || options_.prefetch_horizons.empty()) continue;
    const std::vector<CameraSample> history = history_;
    lock.unlock();
    std::vector<TileRequest> predicted;
    std::unordered_map<uint32_t, size_t> at;
    for (const CameraSample& c : extrapolate(history, options_.prefetch_horizons)) {
      for (const TileRequest& r : prefetch_(c)) {
        if (r.tile >= source_->tile_count()) continue;
        const auto [it, inserted] = at.emplace(r.tile, predicted.size());
        if (inserted)
          predicted.push_back(r);
        else
          predicted[it->second].level = std::min(predicted[it->second].level, r.level);
      }
    }
    lock.lock();
    prefetched_ = predicted;
    // A full staging of pieces for tiles neither asked for nor predicted any more (the camera
    // went elsewhere) would starve the prediction: the oldest of those go.
    std::unordered_map<uint32_t, bool> current;
    for (const TileRequest& r : predicted) current[r.tile] = true;
    for (const TileRequest& r : demand_) current[r.tile] = true;
    for (auto it = ready_order_.begin();
         ready_bytes_ >= options_.staging_bytes && it != ready_order_.end();) {
      if (current.count(it->second.first)) {
        ++it;
        continue;
      }
      const auto staged = ready_.find(it->second);
      ready_bytes_ -= staged->second.piece->bytes();
      ready_.erase(staged);
      it = ready_order_.erase(it);
    }
    for (const TileRequest& r : predicted) {
      const auto t = taken_.find(r.tile);
      if (t != taken_.end() && t->second == 0) continue;  // the finest is the frame's already
      const uint32_t from = t == taken_.end() ? levels_ - 1 : t->second - 1;
      for (uint32_t l = from + 1; l-- > std::min(r.level, levels_ - 1);) {
        if (stop_ || generation_ != seen || ready_bytes_ >= options_.staging_bytes) break;
        if (needed(r.tile, l)) read_one(lock, r.tile, l, seen);
      }
    }
  }
}

}  // namespace terrain
