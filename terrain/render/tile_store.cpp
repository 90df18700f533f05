#include "render/tile_store.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace terrain::render {

namespace {
constexpr GLenum kDxt1 = 0x83F0;              // GL_COMPRESSED_RGB_S3TC_DXT1_EXT
constexpr GLenum kMaxAnisotropy = 0x84FE;     // GL_TEXTURE_MAX_ANISOTROPY(_EXT)
constexpr GLenum kMaxAnisotropyMax = 0x84FF;  // GL_MAX_TEXTURE_MAX_ANISOTROPY(_EXT)
}  // namespace

bool has_extension(const GladGLContext& gl, const char* name) {
  GLint n = 0;
  gl.GetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i) {
    const char* e = reinterpret_cast<const char*>(gl.GetStringi(GL_EXTENSIONS, GLuint(i)));
    if (e && std::strcmp(e, name) == 0) return true;
  }
  return false;
}

GLenum require_dxt1(const GladGLContext& gl) {
  if (!has_extension(gl, "GL_EXT_texture_compression_s3tc")) {
    throw std::runtime_error("the OpenGL driver lacks GL_EXT_texture_compression_s3tc (DXT1)");
  }
  return kDxt1;
}

float set_tile_texture_filtering(const GladGLContext& gl, const MeshSet& m) {
  // The pre-processor's tiles agree across their sides down to 8² (its margin); the 4², 2²
  // and 1² levels clamp at the tile's edge and would show the tiles' seams where a grazing view
  // minifies the texture that far.
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL,
                   GLint(std::min(m.texture_levels() - 1, 5u)));
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  float anisotropy = 1;
  if (has_extension(gl, "GL_EXT_texture_filter_anisotropic") ||
      has_extension(gl, "GL_ARB_texture_filter_anisotropic")) {
    gl.GetFloatv(kMaxAnisotropyMax, &anisotropy);
    anisotropy = std::min(anisotropy, 8.0f);
    gl.TexParameterf(GL_TEXTURE_2D_ARRAY, kMaxAnisotropy, anisotropy);
  }
  return anisotropy;
}

uint32_t clamp_to_resident(Selection& s, const TileStore& store) {
  uint32_t missing = 0;
  std::vector<TileChoice> kept;
  kept.reserve(s.tiles.size());
  for (TileChoice c : s.tiles) {
    const int resident = store.finest_resident(c.tile);
    if (resident < 0 || uint32_t(resident) > c.level) ++missing;
    if (resident < 0) continue;
    if (uint32_t(resident) > c.level) {
      c.level = uint32_t(resident);
      for (float& k : c.corner) k = std::max(k, float(resident));
    }
    kept.push_back(c);
  }
  s.tiles = std::move(kept);
  std::fill(s.choice_of.begin(), s.choice_of.end(), -1);
  for (size_t i = 0; i < s.tiles.size(); ++i) s.choice_of[s.tiles[i].tile] = int32_t(i);
  return missing;
}

ResidentTileStore::ResidentTileStore(const GladGLContext& gl, const MeshSet& m) : gl_(gl) {
  morph_stride_ = m.levels() > 1 ? m.levels() - 1 : 1;
  size_t vertex_count = 0, index_count = 0;
  for (size_t t = 0; t < m.tile_count(); ++t) {
    vertex_count += m.tile(uint32_t(t)).vertices.size();
    for (const MeshLevel& l : m.tile(uint32_t(t)).levels) index_count += l.fans.size();
  }
  std::vector<PackedVertex> vertices;
  std::vector<int8_t> morph;
  std::vector<uint32_t> indices;
  vertices.reserve(vertex_count);
  morph.reserve(vertex_count * morph_stride_ + 16);
  indices.reserve(index_count);
  locations_.resize(m.tile_count());
  for (size_t t = 0; t < m.tile_count(); ++t) {
    const TileMesh& tile = m.tile(uint32_t(t));
    TileLocation& loc = locations_[t];
    loc.base_vertex = GLint(vertices.size());
    loc.texture_layer = GLint(t);
    vertices.insert(vertices.end(), tile.vertices.begin(), tile.vertices.end());
    if (m.levels() > 1) {
      morph.insert(morph.end(), tile.morph.begin(), tile.morph.end());
    } else {
      morph.resize(morph.size() + tile.vertices.size(), 0);
    }
    for (const MeshLevel& l : tile.levels) {
      loc.index_offset.push_back(indices.size() * sizeof(uint32_t));
      indices.insert(indices.end(), l.fans.begin(), l.fans.end());
    }
  }
  morph.resize(morph.size() + 16, 0);  // the shader reads 16 bytes from every vertex's start
  gl.GenBuffers(1, &vertices_);
  gl.BindBuffer(GL_ARRAY_BUFFER, vertices_);
  gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(PackedVertex)),
                vertices.data(), GL_STATIC_DRAW);
  gl.GenBuffers(1, &morph_);
  gl.BindBuffer(GL_ARRAY_BUFFER, morph_);
  gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(morph.size()), morph.data(), GL_STATIC_DRAW);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);
  gl.GenBuffers(1, &indices_);
  gl.BindBuffer(GL_COPY_WRITE_BUFFER, indices_);
  gl.BufferData(GL_COPY_WRITE_BUFFER, GLsizeiptr(indices.size() * sizeof(uint32_t)), indices.data(),
                GL_STATIC_DRAW);
  gl.BindBuffer(GL_COPY_WRITE_BUFFER, 0);
  counters_.resident_vertices = vertices.size();
  counters_.upload_bytes =
      vertices.size() * sizeof(PackedVertex) + morph.size() + indices.size() * sizeof(uint32_t);
  initial_upload_ = counters_.upload_bytes;

  if (m.texture_size() == 0 || m.tile_count() == 0) return;
  const GLenum dxt1 = require_dxt1(gl);
  const GLsizei layers = GLsizei(m.tile_count());
  gl.GenTextures(1, &texture_);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, texture_);
  for (uint32_t level = 0; level < m.texture_levels(); ++level) {
    const uint32_t size = std::max(1u, m.texture_size() >> level);
    const uint32_t bytes = dxt1_bytes(size);
    std::vector<uint8_t> all(size_t(bytes) * layers);
    for (size_t t = 0; t < m.tile_count(); ++t) {
      const TileMesh& tile = m.tile(uint32_t(t));
      std::memcpy(all.data() + t * bytes,
                  tile.texture.data() + dxt1_chain_bytes(m.texture_size(), level), bytes);
    }
    gl.CompressedTexImage3D(GL_TEXTURE_2D_ARRAY, GLint(level), dxt1, GLsizei(size), GLsizei(size),
                            layers, 0, GLsizei(all.size()), all.data());
    counters_.upload_bytes += all.size();
  }
  anisotropy_ = set_tile_texture_filtering(gl, m);
  initial_upload_ = counters_.upload_bytes;
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, 0);
  if (GLenum e = gl.GetError(); e != GL_NO_ERROR) {
    throw std::runtime_error("uploading the tiles failed (GL error " + std::to_string(e) + ")");
  }
}

ResidentTileStore::~ResidentTileStore() {
  gl_.DeleteBuffers(1, &vertices_);
  gl_.DeleteBuffers(1, &morph_);
  gl_.DeleteBuffers(1, &indices_);
  if (texture_) gl_.DeleteTextures(1, &texture_);
}

}  // namespace terrain::render
