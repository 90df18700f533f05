// Where the tiles' GPU data lives. The renderer asks a TileStore which levels of a tile it may
// draw and where their bytes are; ResidentTileStore uploads every tile whole at the start,
// PagedTileStore (paged_tile_store.hpp: a fixed pool, LRU with tightest fit, a paging thread)
// pages them behind the same interface: it answers the coarsest-first residency (vertex blocks
// are coarse to fine, so a tile resident down to level l has vertices [0, block_end_l) and the
// index lists of levels ≥ l) and learns each frame's selection and camera through begin_frame.
#pragma once

#include <glad/gl.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "render/camera.hpp"
#include "render/mesh_set.hpp"
#include "render/selection.hpp"

namespace terrain::render {

struct TileLocation {
  // The tile's vertex 0: its packed vertex at vertex_offset + base_vertex · vertex_stride() bytes
  // into vertex_buffer, its morph bytes at morph_offset + base_vertex · morph_stride() into
  // morph_buffer. (A pool's chunks need not lie at a multiple of the stride: the renderer points
  // its attributes at the offsets, and base_vertex is 0 there.)
  GLint base_vertex = 0;
  size_t vertex_offset = 0, morph_offset = 0;
  std::vector<size_t> index_offset;  // bytes into index_buffer of each level's fans
  // In texture_array; −1: not there yet, the tile's layer of fallback_texture_array is drawn.
  GLint texture_layer = 0;
};

struct StoreCounters {  // the paging columns of the per-frame CSV, for the last begin_frame
  uint64_t resident_vertices = 0;
  uint64_t upload_bytes = 0;  // written this frame: vertices, indices and textures
  uint64_t pool_used = 0, pool_free = 0, largest_free = 0, high_water = 0;  // the vertex pool
  uint64_t evictions = 0, texture_evictions = 0;                            // this frame
  uint64_t prefetch_hits = 0, prefetch_misses = 0;  // the vertex pool's tile levels
  // Texture layers: tiles first wanted (since their layer was last taken) that had it already
  // (prefetched, or kept), those that had not; tiles drawn from the fallback texture.
  uint64_t texture_hits = 0, texture_misses = 0, texture_fallbacks = 0;
};

class TileStore {
 public:
  virtual ~TileStore() = default;
  // Called once a frame before drawing with what selection wants, the camera it was made for
  // and the frame's time in seconds (prefetch extrapolates the camera's path).
  virtual void begin_frame(const Selection& wanted, const Camera& camera, double seconds) = 0;
  // The finest level of tile t whose data is on the GPU (every coarser one is too), −1: none.
  virtual int finest_resident(uint32_t t) const = 0;
  virtual const TileLocation& location(uint32_t t) const = 0;
  virtual GLuint vertex_buffer() const = 0;
  virtual GLuint morph_buffer() const = 0;  // morph_stride() bytes a vertex, 16 of padding after
  virtual GLuint index_buffer() const = 0;
  virtual GLuint texture_array() const = 0;  // DXT1 2D array, one layer a tile; 0: no textures
  // Always resident: every tile's texture at a coarse mip (layer = tile index), drawn where the
  // tile has no texture_array layer yet; 0: every drawn tile has its layer.
  virtual GLuint fallback_texture_array() const { return 0; }
  virtual StoreCounters counters() const = 0;
  uint32_t vertex_stride() const { return vertex_stride_; }
  uint32_t morph_stride() const { return morph_stride_; }

 protected:
  uint32_t vertex_stride_ = sizeof(PackedVertex), morph_stride_ = 0;
};

// Every tile's every level, uploaded when constructed.
class ResidentTileStore final : public TileStore {
 public:
  ResidentTileStore(const GladGLContext& gl, const MeshSet& meshes);
  ~ResidentTileStore() override;
  ResidentTileStore(const ResidentTileStore&) = delete;
  ResidentTileStore& operator=(const ResidentTileStore&) = delete;

  void begin_frame(const Selection&, const Camera&, double) override {
    counters_.upload_bytes = std::exchange(initial_upload_, 0);
  }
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
  uint64_t initial_upload_ = 0;  // reported by the first frame
  float anisotropy_ = 1;
};

bool has_extension(const GladGLContext& gl, const char* name);
// Filtering of the bound GL_TEXTURE_2D_ARRAY of tile textures (mipmaps, anisotropy where the
// driver has it); returns the anisotropy set (1: none).
float set_tile_texture_filtering(const GladGLContext& gl, const MeshSet& meshes);
// The DXT1 format's enum (GL_COMPRESSED_RGB_S3TC_DXT1_EXT); throws std::runtime_error when the
// driver lacks it.
GLenum require_dxt1(const GladGLContext& gl);

// Selection clamped to what `store` holds after its begin_frame: each tile at no finer level
// (mesh and corners) than its finest resident one, tiles with nothing resident left out. What
// is drawn, stitched and measured. Returns the tiles drawn coarser than selected or not at all.
uint32_t clamp_to_resident(Selection& s, const TileStore& store);

}  // namespace terrain::render
