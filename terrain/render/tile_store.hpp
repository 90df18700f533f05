// Where the tiles' GPU data lives. The renderer asks a TileStore which levels of a tile it may
// draw and where their bytes are; ResidentTileStore uploads every tile whole at the start. The
// pager (a fixed pool, LRU with tightest fit, a paging thread) replaces it behind the same
// interface: it answers the coarsest-first residency (vertex blocks are coarse to fine, so a
// tile resident down to level l has vertices [0, block_end_l) and the index lists of levels ≥ l)
// and learns each frame's selection through begin_frame.
#pragma once

#include <glad/gl.h>

#include <cstdint>
#include <vector>

#include "render/mesh_set.hpp"
#include "render/selection.hpp"

namespace terrain::render {

struct TileLocation {
  GLint base_vertex = 0;             // the tile's vertex 0 in vertex_buffer (and its morph bytes in
                                     // morph_buffer at base_vertex · morph_stride)
  std::vector<size_t> index_offset;  // bytes into index_buffer of each level's fans
  GLint texture_layer = 0;           // in texture_array
};

struct StoreCounters {  // the paging columns of the per-frame CSV (all 0 for a resident store)
  uint64_t resident_vertices = 0, upload_bytes = 0, pool_used = 0, pool_free = 0, largest_free = 0,
           evictions = 0, prefetch_hits = 0, prefetch_misses = 0;
};

class TileStore {
 public:
  virtual ~TileStore() = default;
  // Called once a frame before drawing with what selection wants.
  virtual void begin_frame(const Selection& wanted) = 0;
  // The finest level of tile t whose data is on the GPU (every coarser one is too), −1: none.
  virtual int finest_resident(uint32_t t) const = 0;
  virtual const TileLocation& location(uint32_t t) const = 0;
  virtual GLuint vertex_buffer() const = 0;
  virtual GLuint morph_buffer() const = 0;  // morph_stride() bytes a vertex, 16 of padding after
  virtual GLuint index_buffer() const = 0;
  virtual GLuint texture_array() const = 0;  // DXT1 2D array, one layer a tile; 0: no textures
  virtual StoreCounters counters() const = 0;
  uint32_t morph_stride() const { return morph_stride_; }

 protected:
  uint32_t morph_stride_ = 0;
};

// Every tile's every level, uploaded when constructed.
class ResidentTileStore final : public TileStore {
 public:
  ResidentTileStore(const GladGLContext& gl, const MeshSet& meshes);
  ~ResidentTileStore() override;
  ResidentTileStore(const ResidentTileStore&) = delete;
  ResidentTileStore& operator=(const ResidentTileStore&) = delete;

  void begin_frame(const Selection&) override {}
  int finest_resident(uint32_t) const override { return 0; }
  const TileLocation& location(uint32_t t) const override { return locations_[t]; }
  GLuint vertex_buffer() const override { return vertices_; }
  GLuint morph_buffer() const override { return morph_; }
  GLuint index_buffer() const override { return indices_; }
  GLuint texture_array() const override { return texture_; }
  StoreCounters counters() const override { return counters_; }
  float max_anisotropy() const { return anisotropy_; }

 private:
  const GladGLContext& gl_;
  GLuint vertices_ = 0, morph_ = 0, indices_ = 0, texture_ = 0;
  std::vector<TileLocation> locations_;
  StoreCounters counters_;
  float anisotropy_ = 1;
};

bool has_extension(const GladGLContext& gl, const char* name);

}  // namespace terrain::render
