// The memory manager's frame side and its paging thread (Schneider & Westermann 2006): tiles
// live in one GPU pool (chunk_pool.hpp) with only the levels they need, grown progressively
// (a finer level's vertex block extends its coarser one's, so growing uploads only the new
// block and the new level's indices); the uploads of a frame stay within a byte cap; a paging
// thread reads the mapped data set and prepares those uploads, and speculatively prefetches
// along the camera path extrapolated from the last positions. The frame never waits for it: a
// level not yet prepared is drawn at the finest level resident and counted as missing.
//
// GL-free: a frame's result is a plan of buffer writes and copies that gl_tile_pool.hpp applies.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <thread>
#include <unordered_map>
#include <vector>

#include "terrain/chunk_pool.hpp"
#include "terrain/tile_format.hpp"

namespace terrain {

// A tile's level table, as the pool lays it out. Levels are 0 (finest) .. levels-1 (coarsest).
struct TileShape {
  uint32_t levels = 0;
  uint32_t stride = 0;                // bytes per vertex in the pool: see PoolLayout
  std::vector<uint32_t> block_end;    // level l draws vertices [0, block_end[l])
  std::vector<uint32_t> index_count;  // uint32 indices of level l's fans

  // Pool bytes of the tile with levels `finest` .. levels-1 resident: their vertices, then
  // (from the chunk's end backwards) their index ranges.
  uint64_t bytes_for(uint32_t finest) const;
  // The index range of level l, in bytes from the end of the tile's chunk: level levels-1 ends
  // at the chunk's end, each finer level just before the next coarser one.
  uint64_t index_bytes_before_end(uint32_t level) const;
  // Level l's new vertices: [first_new_vertex(l), block_end[l]).
  uint32_t first_new_vertex(uint32_t level) const {
    return level + 1 < levels ? block_end[level + 1] : 0;
  }
};

// Where a tile's data lies in the pool buffer (one buffer object for vertices and indices):
//   vertex v at chunk_offset + v·stride: bytes 0..3 the PackedVertex (a, b; uint16 each),
//     bytes 4 .. 4+levels-2 its int8 morph offsets to levels 1..levels-1 (TileView::morph's
//     order), zeros up to the stride (4 + levels-1 rounded up to 4: 12 for 9 levels);
//   level l's indices (uint32, tile-local, fans with kPrimitiveRestart) at index_offset[l].
struct TileDraw {
  uint32_t tile = 0;
  uint32_t wanted_level = 0;  // what selection asked for
  int32_t level = -1;         // what is resident and is to be drawn; -1: nothing yet
  int32_t resident = -1;      // the finest level resident (finer than `level` when not wanted)
  uint64_t chunk_offset = 0;  // bytes into the pool buffer
  uint32_t stride = 0;
  uint64_t index_offset = 0;  // bytes into the pool buffer, of `level`'s indices
  uint32_t index_count = 0;
};

// One piece of upload: level `level` of a tile, i.e. its new vertex block (laid out as in the
// pool) and its indices. Immutable once the paging thread publishes it.
struct LevelPiece {
  std::shared_ptr<const TileShape> shape;
  uint32_t level = 0;
  std::vector<uint8_t> vertex_bytes;  // vertices [first_new_vertex, block_end) × stride
  std::vector<uint8_t> index_bytes;   // index_count[level] × 4
  uint64_t bytes() const { return vertex_bytes.size() + index_bytes.size(); }
};

// Where pieces come from; read_piece runs on the paging thread only.
class TileSource {
 public:
  virtual ~TileSource() = default;
  virtual uint32_t tile_count() const = 0;
  virtual uint32_t levels() const = 0;  // of every tile (the data set's header)
  // Throws on unreadable or damaged data (the pager counts it and retries no more).
  virtual LevelPiece read_piece(uint32_t tile, uint32_t level) = 0;
};

// Pieces from a mapped .hdrt (its tiles 0 .. tile_count-1 in the file's order); a tile's
// checksum is checked the first time it is read.
class DatasetSource : public TileSource {
 public:
  explicit DatasetSource(const Dataset& dataset) : dataset_(dataset) {}
  uint32_t tile_count() const override { return dataset_.header().tile_count; }
  uint32_t levels() const override { return dataset_.header().levels; }
  LevelPiece read_piece(uint32_t tile, uint32_t level) override;
  static std::shared_ptr<const TileShape> shape_of(const TileView& view);
  static LevelPiece piece_of(const TileView& view, std::shared_ptr<const TileShape> shape,
                             uint32_t level);

 private:
  const Dataset& dataset_;
  // Tiles checked once: their views and shapes (the paging thread's alone).
  std::unordered_map<uint32_t, std::pair<TileView, std::shared_ptr<const TileShape>>> tiles_;
};

struct TileRequest {
  uint32_t tile = 0;
  uint32_t level = 0;  // the level selection wants, 0 finest
};

// The camera at one frame (world metres, the same frame as selection's), for prefetch.
struct CameraSample {
  double time = 0;  // seconds (simulated time: frame × dt)
  glm::dvec3 position{0};
  glm::dvec3 forward{0, 1, 0};
  glm::dvec3 up{0, 0, 1};
};

// What the renderer's selection would ask for at a camera: called on the paging thread with
// extrapolated cameras, so it must be safe to call while the frame runs (a pure function of
// the camera and the data set's header, as the Jacobian selection is).
using PrefetchSelection = std::function<std::vector<TileRequest>(const CameraSample&)>;

struct PagerOptions {
  uint64_t pool_bytes = 256ull << 20;
  uint64_t min_chunk = 32 * 1024;    // the paper's smallest chunk
  uint64_t upload_cap = 4ull << 20;  // bytes written to the pool per frame
  // Prepared pieces the paging thread may hold (CPU memory) before prefetch stops.
  uint64_t staging_bytes = 64ull << 20;
  // Prefetch looks at the camera extrapolated this far ahead (seconds); empty: no prefetch.
  std::vector<double> prefetch_horizons{0.25, 0.5, 1.0};
  // Prefetch evicts only tiles unused for this many frames.
  uint64_t prefetch_protect_frames = 30;
};

// A buffer operation of the frame's plan, applied in order.
struct PoolOp {
  enum Kind { Write, Copy } kind = Write;
  uint64_t dst = 0;  // bytes into the pool buffer
  uint64_t bytes = 0;
  // Write: from data (kept alive by piece).
  std::shared_ptr<const LevelPiece> piece;
  const uint8_t* data = nullptr;
  // Copy: from src in the same buffer (a tile moving to a larger chunk).
  uint64_t src = 0;
};

// The §9 CSV columns of the memory manager, for one frame.
struct PagerFrameStats {
  uint64_t pool_used = 0, pool_free = 0, largest_free_chunk = 0, high_water = 0;
  uint64_t evictions = 0;        // tiles evicted this frame
  uint64_t upload_bytes = 0;     // written to the pool this frame (≤ upload_cap)
  uint64_t moved_bytes = 0;      // copied inside the pool (tiles moved to a larger chunk)
  uint64_t prefetch_hits = 0;    // tile levels first asked for this frame, resident by prefetch
  uint64_t prefetch_misses = 0;  // tile levels first asked for this frame, not resident
  uint64_t missing_levels = 0;   // tiles drawn coarser than asked (or not at all) this frame
  uint64_t level_deficit = 0;    // the sum over those of (drawn − asked) levels; levels if none
  uint64_t undrawable = 0;       // asked tiles with no level resident
  uint64_t resident_tiles = 0, resident_vertices = 0;
  uint64_t read_errors = 0;  // tiles the source could not read (total so far)
};

struct FramePlan {
  std::vector<TileDraw> draws;  // one per request, in the request order
  std::vector<PoolOp> ops;      // apply before drawing
  PagerFrameStats stats;
};

class Pager {
 public:
  // Starts the paging thread.
  Pager(std::shared_ptr<TileSource> source, PagerOptions options, PrefetchSelection prefetch = {});
  ~Pager();  // stops and joins the paging thread
  Pager(const Pager&) = delete;
  Pager& operator=(const Pager&) = delete;

  // The frame thread, once a frame: `wanted` in priority order (front to back). Never waits
  // on the paging thread (a mutex held only for queue and hand-over bookkeeping). `cap` lowers
  // this frame's upload cap (a caller that spends part of it on other uploads, as textures).
  FramePlan frame(uint64_t frame, std::span<const TileRequest> wanted, const CameraSample& camera,
                  uint64_t cap = UINT64_MAX);

  // Waits until the paging thread has done all it can for the last frame (its reads and its
  // prefetch). For tests and benchmarks that need runs that do not depend on thread timing;
  // a renderer never calls it.
  void wait_idle();

  // Bytes of pieces read and not yet taken by the frame (≤ staging_bytes + one piece once
  // the thread is idle).
  uint64_t staged_bytes();

  const PagerOptions& options() const { return options_; }
  const TileCache& cache() const { return cache_; }
  // What the paging thread last predicted from the extrapolated cameras (tiles at the finest
  // level any horizon wants, in its order): what the frame prefetches, for the caller's own
  // caches to follow (the texture layers).
  std::vector<TileRequest> predicted();
  // The cameras prefetch would look at after the given history (oldest first): quadratic
  // extrapolation through the last three samples, linear with two, none with fewer.
  static std::vector<CameraSample> extrapolate(std::span<const CameraSample> history,
                                               std::span<const double> horizons);

 private:
  struct TileState {
    std::shared_ptr<const TileShape> shape;
    uint32_t resident = UINT32_MAX;             // finest resident level; UINT32_MAX: none
    std::shared_ptr<const LevelPiece> pending;  // level resident-1, being written
    uint64_t partial = 0;                       // its bytes written so far
    uint32_t asked = UINT32_MAX;  // finest level asked for since the tile became resident
  };
  uint32_t next_level(const TileState& st) const {
    return st.resident == UINT32_MAX ? levels_ - 1 : st.resident - 1;
  }
  void evicted(uint32_t tile);
  void read_one(std::unique_lock<std::mutex>& lock, uint32_t tile, uint32_t level,
                uint64_t generation);
  void paging_thread();
  // Grows `tile` towards `level` within the cap; returns false when the cap is spent.
  bool grow(uint32_t tile, uint32_t level, uint64_t frame, uint64_t protect_from, FramePlan& plan);
  std::shared_ptr<const LevelPiece> take_piece(uint32_t tile, uint32_t level);

  std::shared_ptr<TileSource> source_;
  PagerOptions options_;
  PrefetchSelection prefetch_;
  uint32_t levels_ = 0;
  TileCache cache_;
  std::unordered_map<uint32_t, TileState> tiles_;  // frame thread only
  std::vector<uint32_t> evicted_;                  // this frame's, for the thread
  uint64_t frame_cap_ = 0;                         // this frame's upload cap

  // Shared with the paging thread, under mutex_.
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::vector<TileRequest> demand_;    // this frame's missing pieces, in priority order
  std::vector<CameraSample> history_;  // the last cameras
  uint64_t generation_ = 0;            // bumps with each frame
  uint64_t idle_generation_ = 0;       // the last generation the thread finished
  std::condition_variable idle_;
  struct Staged {
    std::shared_ptr<const LevelPiece> piece;
    uint64_t order;  // its key in ready_order_
  };
  std::map<std::pair<uint32_t, uint32_t>, Staged> ready_;          // (tile, level)
  std::map<uint64_t, std::pair<uint32_t, uint32_t>> ready_order_;  // oldest staged first
  uint64_t staged_count_ = 0;
  uint64_t ready_bytes_ = 0;
  std::unordered_map<uint32_t, uint32_t> taken_;  // tile -> finest piece the frame took
  std::unordered_map<uint32_t, bool> failed_;     // tiles the source could not read
  std::vector<TileRequest> prefetched_;           // the thread's latest prefetch set, for the frame
  uint64_t read_errors_ = 0;
  std::thread thread_;
};

}  // namespace terrain
