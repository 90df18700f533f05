#include "render/paged_tile_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

namespace terrain::render {

namespace {

PagerOptions pager_options(const PagedStoreOptions& o) {
  PagerOptions p;
  p.pool_bytes = o.pool_bytes;
  p.upload_cap = o.upload_cap;
  if (!o.prefetch) p.prefetch_horizons.clear();
  return p;
}

CameraSample sample_of(const Camera& c, double seconds) {
  CameraSample s;
  s.time = seconds;
  s.position = c.position;
  s.forward = c.forward();
  s.up = glm::dvec3(0, 0, 1);
  return s;
}

}  // namespace

PagedTileStore::PagedTileStore(const GladGLContext& gl, const Dataset& dataset,
                               const MeshSet& meshes, PagedStoreOptions options)
    : gl_(gl),
      meshes_(meshes),
      options_(options),
      pool_(gl, options.pool_bytes),
      pager_(std::make_shared<DatasetSource>(dataset), pager_options(options),
             [this](const CameraSample& at) { return prefetch(at); }) {
  if (meshes.hierarchy() != Hierarchy::nested) {
    throw std::invalid_argument("the paged store pages the data set's nested hierarchy");
  }
  const uint32_t levels = meshes.levels();
  vertex_stride_ = morph_stride_ = (4 + (levels - 1) + 3) & ~3u;  // the pool's (pager.hpp)
  drawable_.assign(meshes.tile_count(), -1);
  locations_.resize(meshes.tile_count());
  if (meshes.texture_size() == 0 || meshes.tile_count() == 0) return;

  texture_bytes_ = dxt1_chain_bytes(meshes.texture_size(), meshes.texture_levels());
  if (options_.upload_cap < 2 * texture_bytes_) {
    throw std::invalid_argument("the upload cap of " + std::to_string(options_.upload_cap) +
                                " bytes holds less than two tile textures (" +
                                std::to_string(2 * texture_bytes_) + " bytes)");
  }
  if (options_.texture_layers == 0) throw std::invalid_argument("no texture layers");
  const GLenum dxt1 = dxt1_ = require_dxt1(gl);
  const GLsizei layers = GLsizei(std::min<size_t>(options_.texture_layers, meshes.tile_count()));
  gl.GenTextures(1, &texture_);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, texture_);
  for (uint32_t level = 0; level < meshes.texture_levels(); ++level) {
    const uint32_t size = std::max(1u, meshes.texture_size() >> level);
    gl.CompressedTexImage3D(GL_TEXTURE_2D_ARRAY, GLint(level), dxt1, GLsizei(size), GLsizei(size),
                            layers, 0, GLsizei(dxt1_bytes(size) * layers), nullptr);
  }
  set_tile_texture_filtering(gl, meshes);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, 0);
  make_fallback();
  if (const GLenum e = gl.GetError(); e != GL_NO_ERROR) {
    gl.DeleteTextures(1, &texture_);
    gl.DeleteTextures(1, &fallback_);
    throw std::runtime_error("the texture cache of " + std::to_string(layers) +
                             " layers could not be allocated (GL error " + std::to_string(e) + ")");
  }
  layer_of_.assign(meshes.tile_count(), -1);
  tile_in_layer_.assign(size_t(layers), -1);
  layer_used_.assign(size_t(layers), 0);
  texture_asked_.assign(meshes.tile_count(), 0);
}

PagedTileStore::~PagedTileStore() {
  if (texture_) gl_.DeleteTextures(1, &texture_);
  if (fallback_) gl_.DeleteTextures(1, &fallback_);
}

// On the paging thread: what selection would want from an extrapolated camera (the last
// frame's lens), in its order.
std::vector<TileRequest> PagedTileStore::prefetch(const CameraSample& at) {
  Camera c;
  {
    std::lock_guard lock(lens_mutex_);
    c = lens_;
  }
  c.position = at.position;
  c.yaw = std::atan2(at.forward.y, at.forward.x);
  c.pitch = std::asin(std::clamp(at.forward.z, -1.0, 1.0));
  std::vector<TileRequest> out;
  for (const TileChoice& t : select_tiles(meshes_, c, options_.tau).tiles)
    out.push_back({t.tile, t.level});
  return out;
}

void PagedTileStore::upload_layer(uint32_t t, size_t layer) {
  const TileMesh& tile = meshes_.tile(t);
  for (uint32_t level = 0; level < meshes_.texture_levels(); ++level) {
    const uint32_t size = std::max(1u, meshes_.texture_size() >> level);
    gl_.CompressedTexSubImage3D(
        GL_TEXTURE_2D_ARRAY, GLint(level), 0, 0, GLint(layer), GLsizei(size), GLsizei(size), 1,
        dxt1_, GLsizei(dxt1_bytes(size)),
        tile.texture.data() + dxt1_chain_bytes(meshes_.texture_size(), level));
  }
  tile_in_layer_[layer] = t;
  layer_of_[t] = int32_t(layer);
  layer_used_[layer] = frame_;
}

int64_t PagedTileStore::take_layer(uint64_t protect_from) {
  const auto free_layer = std::find(tile_in_layer_.begin(), tile_in_layer_.end(), -1);
  if (free_layer != tile_in_layer_.end()) return free_layer - tile_in_layer_.begin();
  const size_t layer =
      size_t(std::min_element(layer_used_.begin(), layer_used_.end()) - layer_used_.begin());
  if (layer_used_[layer] >= protect_from) return -1;
  const auto tile = size_t(tile_in_layer_[layer]);
  layer_of_[tile] = -1;
  texture_asked_[tile] = 0;  // its next want counts as a hit or a miss again
  tile_in_layer_[layer] = -1;
  ++counters_.texture_evictions;
  return int64_t(layer);
}

// The wanted tiles' textures, front to back, within `budget` bytes, taking a free layer or the
// one least recently drawn (never one this frame draws); then, with what the budget leaves, the
// textures of the tiles the paging thread predicts the camera will want (taking only layers
// unused for the pager's protection of frames, so that prefetch does not evict what the view
// has just left). Returns the bytes written.
uint64_t PagedTileStore::upload_textures(const Selection& wanted, uint64_t budget) {
  for (const TileChoice& c : wanted.tiles) {
    const bool has = layer_of_[c.tile] >= 0;
    if (has) layer_used_[size_t(layer_of_[c.tile])] = frame_;
    if (!texture_asked_[c.tile]) {
      texture_asked_[c.tile] = 1;
      ++(has ? counters_.texture_hits : counters_.texture_misses);
    }
  }
  uint64_t written = 0;
  gl_.BindTexture(GL_TEXTURE_2D_ARRAY, texture_);
  for (const TileChoice& c : wanted.tiles) {
    if (layer_of_[c.tile] >= 0) continue;
    if (written + texture_bytes_ > budget) break;
    const int64_t layer = take_layer(frame_);
    if (layer < 0) break;  // every layer is drawn this frame
    upload_layer(c.tile, size_t(layer));
    written += texture_bytes_;
  }
  if (options_.prefetch) {
    const uint64_t protect = pager_.options().prefetch_protect_frames;
    const uint64_t protect_from = frame_ > protect ? frame_ - protect : 1;
    for (const TileRequest& r : pager_.predicted()) {
      if (r.tile >= layer_of_.size() || layer_of_[r.tile] >= 0) continue;
      if (written + texture_bytes_ > budget) break;
      const int64_t layer = take_layer(protect_from);
      if (layer < 0) break;
      upload_layer(r.tile, size_t(layer));
      written += texture_bytes_;
    }
  }
  gl_.BindTexture(GL_TEXTURE_2D_ARRAY, 0);
  return written;
}

// Every tile's chain from 32² (or its whole chain, if smaller) down to the coarsest level
// set_tile_texture_filtering lets the layers use, one layer a tile.
void PagedTileStore::make_fallback() {
  const uint32_t size = meshes_.texture_size(), levels = meshes_.texture_levels();
  const uint32_t last = std::min(levels - 1, 5u);
  while (fallback_first_ < last && (size >> fallback_first_) > 32) ++fallback_first_;
  const GLsizei tiles = GLsizei(meshes_.tile_count());
  gl_.GenTextures(1, &fallback_);
  gl_.BindTexture(GL_TEXTURE_2D_ARRAY, fallback_);
  for (uint32_t level = fallback_first_; level <= last; ++level) {
    const uint32_t s = std::max(1u, size >> level);
    const uint32_t bytes = dxt1_bytes(s);
    std::vector<uint8_t> all(size_t(bytes) * size_t(tiles));
    for (size_t t = 0; t < size_t(tiles); ++t)
      std::memcpy(all.data() + t * bytes,
                  meshes_.tile(uint32_t(t)).texture.data() + dxt1_chain_bytes(size, level), bytes);
    gl_.CompressedTexImage3D(GL_TEXTURE_2D_ARRAY, GLint(level - fallback_first_), dxt1_, GLsizei(s),
                             GLsizei(s), tiles, 0, GLsizei(all.size()), all.data());
    fallback_bytes_ += all.size();
  }
  set_tile_texture_filtering(gl_, meshes_);  // the layers' filtering and anisotropy
  gl_.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, GLint(last - fallback_first_));
  gl_.BindTexture(GL_TEXTURE_2D_ARRAY, 0);
}

void PagedTileStore::begin_frame(const Selection& wanted, const Camera& camera, double seconds) {
  ++frame_;
  {
    std::lock_guard lock(lens_mutex_);
    lens_ = camera;
  }
  counters_ = {};
  // Textures first, within half the cap; the vertices and indices take what is left.
  const uint64_t texture_bytes = texture_ ? upload_textures(wanted, options_.upload_cap / 2) : 0;
  std::vector<TileRequest> requests;
  requests.reserve(wanted.tiles.size());
  for (const TileChoice& c : wanted.tiles) requests.push_back({c.tile, c.level});
  const FramePlan plan = pager_.frame(frame_, requests, sample_of(camera, seconds),
                                      options_.upload_cap - texture_bytes);
  pool_.apply(plan.ops);

  for (uint32_t t : drawable_set_) drawable_[t] = -1;
  drawable_set_.clear();
  for (const TileDraw& d : plan.draws) {
    if (d.resident < 0) continue;
    const Chunk* chunk = pager_.cache().chunk_of(d.tile);
    const TileMesh& tile = meshes_.tile(d.tile);
    TileLocation& loc = locations_[d.tile];
    loc.base_vertex = 0;
    loc.vertex_offset = chunk->offset;
    loc.morph_offset = chunk->offset + 4;
    loc.texture_layer = texture_ ? layer_of_[d.tile] : 0;
    counters_.texture_fallbacks += loc.texture_layer < 0;
    // Level l's indices end where level l+1's begin, the coarsest's at the chunk's end.
    loc.index_offset.assign(tile.levels.size(), 0);
    uint64_t end = chunk->offset + chunk->bytes;
    for (size_t l = tile.levels.size(); l-- > size_t(d.resident);) {
      end -= tile.levels[l].fans.size() * sizeof(uint32_t);
      loc.index_offset[l] = end;
    }
    drawable_[d.tile] = d.resident;
    drawable_set_.push_back(d.tile);
  }

  const PagerFrameStats& st = plan.stats;
  counters_.resident_vertices = st.resident_vertices;
  counters_.upload_bytes = st.upload_bytes + texture_bytes;
  counters_.pool_used = st.pool_used;
  counters_.pool_free = st.pool_free;
  counters_.largest_free = st.largest_free_chunk;
  counters_.high_water = st.high_water;
  counters_.evictions = st.evictions;
  counters_.prefetch_hits = st.prefetch_hits;
  counters_.prefetch_misses = st.prefetch_misses;
}

}  // namespace terrain::render
