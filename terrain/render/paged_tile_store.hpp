// The memory manager behind the renderer's TileStore (Schneider & Westermann 2006; docs/
// terrain_runtime.md "Memory manager"): the tiles' vertices and indices live in one fixed GPU
// pool (GlTilePool) at the chunks the Pager chooses (power-of-two sizes, LRU mixed with tightest
// fit, only a resident tile's missing levels uploaded, a paging thread, prefetch along the
// extrapolated camera path), and their DXT1 textures in a fixed number of texture-array layers
// used as an LRU cache, filled for the wanted tiles and then for the tiles prefetch predicts.
// Each frame's uploads (vertices, indices and textures together) stay within a byte cap, and
// the frame never waits for the paging thread: what is not resident yet is drawn at the finest
// level that is (clamp_to_resident), or not at all; a tile without its texture layer yet is
// drawn with its coarse mip from a small array that holds every tile's (uploaded at the start).
#pragma once

#include <glad/gl.h>

#include <cstdint>
#include <mutex>
#include <vector>

#include "render/tile_store.hpp"
#include "terrain/gl_tile_pool.hpp"
#include "terrain/pager.hpp"

namespace terrain::render {

struct PagedStoreOptions {
  uint64_t pool_bytes = 64ull << 20;  // the vertex and index pool
  uint64_t upload_cap = 1ull << 20;   // bytes written a frame: vertices, indices, textures
  uint32_t texture_layers = 256;      // the texture cache (a tile's layer: 256² DXT1, 43.7 KB)
  double tau = 1;                     // prefetch selects as the renderer does, at this τ
  bool prefetch = true;
};

class PagedTileStore final : public TileStore {
 public:
  // `meshes` must be the data set's nested hierarchy (what the pager reads from the file);
  // throws std::invalid_argument for options that cannot work (a cap below two textures, no
  // texture layer, a pool below one chunk), std::runtime_error when GL cannot allocate them.
  PagedTileStore(const GladGLContext& gl, const Dataset& dataset, const MeshSet& meshes,
                 PagedStoreOptions options);
  ~PagedTileStore() override;
  PagedTileStore(const PagedTileStore&) = delete;
  PagedTileStore& operator=(const PagedTileStore&) = delete;

  void begin_frame(const Selection& wanted, const Camera& camera, double seconds) override;
  // Answered for this frame's wanted tiles (−1 for others).
  int finest_resident(uint32_t t) const override { return drawable_[t]; }
  const TileLocation& location(uint32_t t) const override { return locations_[t]; }
  GLuint vertex_buffer() const override { return pool_.buffer(); }
  GLuint morph_buffer() const override { return pool_.buffer(); }
  GLuint index_buffer() const override { return pool_.buffer(); }
  GLuint texture_array() const override { return texture_; }
  GLuint fallback_texture_array() const override { return fallback_; }
  StoreCounters counters() const override { return counters_; }

  // Waits until the paging thread has read all the last frame asked for and prefetched: for
  // tests that need runs independent of thread timing. A renderer never calls it.
  void wait_idle() { pager_.wait_idle(); }

  // The fallback's mip levels of the tile texture chain: [first, last], 32² down to 8² for the
  // pre-processor's 256² tiles (the coarsest levels that agree across tile sides, as
  // set_tile_texture_filtering's limit); its bytes, uploaded when constructed (outside the cap).
  uint32_t fallback_first_level() const { return fallback_first_; }
  uint64_t fallback_bytes() const { return fallback_bytes_; }

 private:
  std::vector<TileRequest> prefetch(const CameraSample& at);
  uint64_t upload_textures(const Selection& wanted, uint64_t budget);
  void upload_layer(uint32_t tile, size_t layer);
  // A layer for a tile: a free one, else the least recently used unless it was used at or
  // after frame `protect_from`; -1: none.
  int64_t take_layer(uint64_t protect_from);
  void make_fallback();
  const GladGLContext& gl_;
  const MeshSet& meshes_;
  PagedStoreOptions options_;
  // The camera's lens, for prefetch's selections on the paging thread (before pager_, which
  // reads it until it is destroyed).
  std::mutex lens_mutex_;
  Camera lens_;
  GlTilePool pool_;
  Pager pager_;
  uint64_t frame_ = 0;
  std::vector<int> drawable_;           // per tile, for this frame's wanted tiles; -1 otherwise
  std::vector<uint32_t> drawable_set_;  // the tiles drawable_ was set for
  std::vector<TileLocation> locations_;
  StoreCounters counters_;
  // The texture cache: a layer per cached tile, the frame each layer was last used in.
  GLuint texture_ = 0;
  GLenum dxt1_ = 0;
  uint64_t texture_bytes_ = 0;          // one layer's mip chain
  std::vector<int32_t> layer_of_;       // per tile, −1: none
  std::vector<int64_t> tile_in_layer_;  // per layer, −1: free
  std::vector<uint64_t> layer_used_;    // per layer, the frame it was last drawn in
  std::vector<uint8_t> texture_asked_;  // per tile: wanted since its layer was last taken
  GLuint fallback_ = 0;                 // every tile's coarse mips, layer = tile
  uint32_t fallback_first_ = 0;
  uint64_t fallback_bytes_ = 0;
};

}  // namespace terrain::render
