#include "render/renderer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

#include "render/normal_map.hpp"
#include "terrain/shader_program.hpp"
#include "terrain/sky_gl.hpp"

namespace terrain::render {

namespace {

struct StitchGpuVertex {
  PackedVertex packed;
  uint32_t tile, owner;
  int8_t morph[16];
};
static_assert(sizeof(StitchGpuVertex) == 28);

void morph_attributes(const GladGLContext& gl, GLsizei stride, size_t first) {
  for (GLuint k = 0; k < 4; ++k) {
    gl.EnableVertexAttribArray(1 + k);
    gl.VertexAttribIPointer(1 + k, 4, GL_BYTE, stride,
                            reinterpret_cast<const void*>(first + 4 * size_t(k)));
  }
}

}  // namespace

Renderer::Renderer(const GladGLContext& gl, const MeshSet& meshes, TileStore& store)
    : gl_(gl), meshes_(meshes), store_(store) {
  program_ = build_program(gl, "terrain.vert", "terrain.frag");
  sky_pass_ = std::make_unique<SkyPass>(gl);
  normal_map_ = make_normal_map(gl, meshes);

  // Tiles: the store's buffers, the tile and owner as constant attributes set per draw.
  gl.GenVertexArrays(1, &tile_vao_);
  gl.BindVertexArray(tile_vao_);
  point_tile_attributes(0, 0);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, store.index_buffer());

  gl.GenBuffers(1, &stitch_buffer_);
  gl.GenVertexArrays(1, &stitch_vao_);
  gl.BindVertexArray(stitch_vao_);
  gl.BindBuffer(GL_ARRAY_BUFFER, stitch_buffer_);
  constexpr GLsizei kStride = sizeof(StitchGpuVertex);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribIPointer(0, 2, GL_UNSIGNED_SHORT, kStride, nullptr);
  morph_attributes(gl, kStride, offsetof(StitchGpuVertex, morph));
  gl.EnableVertexAttribArray(5);
  gl.VertexAttribIPointer(5, 1, GL_UNSIGNED_INT, kStride,
                          reinterpret_cast<const void*>(offsetof(StitchGpuVertex, tile)));
  gl.EnableVertexAttribArray(6);
  gl.VertexAttribIPointer(6, 1, GL_UNSIGNED_INT, kStride,
                          reinterpret_cast<const void*>(offsetof(StitchGpuVertex, owner)));
  gl.BindVertexArray(0);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);

  gl.GenBuffers(1, &table_buffer_);
  gl.BindBuffer(GL_TEXTURE_BUFFER, table_buffer_);
  gl.BufferData(GL_TEXTURE_BUFFER, GLsizeiptr(meshes.tile_count() * 6 * 4 * sizeof(float)), nullptr,
                GL_DYNAMIC_DRAW);
  gl.GenTextures(1, &table_texture_);
  gl.BindTexture(GL_TEXTURE_BUFFER, table_texture_);
  gl.TexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, table_buffer_);
  gl.BindTexture(GL_TEXTURE_BUFFER, 0);
  gl.BindBuffer(GL_TEXTURE_BUFFER, 0);
  table_.assign(meshes.tile_count() * 24, 0.0f);
  if (GLenum e = gl.GetError(); e != GL_NO_ERROR) {
    throw std::runtime_error("setting up the terrain renderer failed (GL error " +
                             std::to_string(e) + ")");
  }
}

Renderer::~Renderer() {
  gl_.DeleteProgram(program_);
  gl_.DeleteVertexArrays(1, &tile_vao_);
  gl_.DeleteVertexArrays(1, &stitch_vao_);
  gl_.DeleteBuffers(1, &stitch_buffer_);
  gl_.DeleteBuffers(1, &table_buffer_);
  gl_.DeleteTextures(1, &table_texture_);
  gl_.DeleteTextures(1, &normal_map_);
}

// The tile vertex array's attributes at a tile's bytes (a paged store's chunks), where the last
// tile's were not (the resident store's tiles share offset 0 and differ in base vertex).
void Renderer::point_tile_attributes(size_t vertex_offset, size_t morph_offset) {
  gl_.BindBuffer(GL_ARRAY_BUFFER, store_.vertex_buffer());
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribIPointer(0, 2, GL_UNSIGNED_SHORT, GLsizei(store_.vertex_stride()),
                           reinterpret_cast<const void*>(vertex_offset));
  gl_.BindBuffer(GL_ARRAY_BUFFER, store_.morph_buffer());
  morph_attributes(gl_, GLsizei(store_.morph_stride()), morph_offset);
  gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
  pointed_at_ = {vertex_offset, morph_offset};
}

void Renderer::upload_tile_table(const Selection& s, const Camera& camera) {
  const double cx = std::floor(camera.position.x / meshes_.spacing_x());
  const double cy = std::floor(-camera.position.y / meshes_.spacing_y());
  for (const TileChoice& c : s.tiles) {
    const TileMesh& tile = meshes_.tile(c.tile);
    float* row = &table_[size_t(c.tile) * 24];
    row[0] = float(double(tile.tile_x) * kTileCells - cx);
    row[1] = float(double(tile.tile_y) * kTileCells - cy);
    row[2] = float(tile.base);
    row[3] = float(tile.step);
    for (int k = 0; k < 4; ++k) row[4 + k] = c.corner[k];
    for (uint32_t j = 1; j < tile.levels.size(); ++j) row[8 + j - 1] = tile.levels[j].morph_unit;
    row[23] = float(store_.location(c.tile).texture_layer);
  }
  gl_.BindBuffer(GL_TEXTURE_BUFFER, table_buffer_);
  gl_.BufferSubData(GL_TEXTURE_BUFFER, 0, GLsizeiptr(table_.size() * sizeof(float)), table_.data());
  gl_.BindBuffer(GL_TEXTURE_BUFFER, 0);
}

DrawCounts Renderer::draw(const Selection& s, const std::vector<StitchVertex>& stitches,
                          const Camera& camera, const Lighting& lighting) {
  DrawCounts counts;
  counts.tiles_per_level.assign(meshes_.levels(), 0);
  upload_tile_table(s, camera);
  const double cx = std::floor(camera.position.x / meshes_.spacing_x());
  const double cy = std::floor(-camera.position.y / meshes_.spacing_y());
  const glm::vec3 fraction(float(camera.position.x - cx * meshes_.spacing_x()),
                           float(-camera.position.y - cy * meshes_.spacing_y()),
                           float(camera.position.z));

  gl_.Viewport(0, 0, camera.width, camera.height);
  gl_.ClearColor(lighting.background.r, lighting.background.g, lighting.background.b, 1.0f);
  gl_.ClearDepth(1.0);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.DepthFunc(GL_LESS);
  gl_.Disable(GL_CULL_FACE);  // stitch walls face either way
  gl_.Enable(GL_PRIMITIVE_RESTART);
  gl_.PrimitiveRestartIndex(kPrimitiveRestart);

  gl_.UseProgram(program_);
  const GLuint p = program_;
  const glm::mat4 vp(camera.relative_view_projection());
  gl_.UniformMatrix4fv(gl_.GetUniformLocation(p, "u_view_projection"), 1, GL_FALSE,
                       glm::value_ptr(vp));
  gl_.Uniform2f(gl_.GetUniformLocation(p, "u_spacing"), float(meshes_.spacing_x()),
                float(meshes_.spacing_y()));
  gl_.Uniform3fv(gl_.GetUniformLocation(p, "u_camera_fraction"), 1, glm::value_ptr(fraction));
  gl_.Uniform1f(gl_.GetUniformLocation(p, "u_height_unit"), float(meshes_.height_unit()));
  gl_.Uniform1i(gl_.GetUniformLocation(p, "u_levels"), GLint(meshes_.levels()));
  gl_.Uniform3fv(gl_.GetUniformLocation(p, "u_flat_radiance"), 1,
                 glm::value_ptr(lighting.sun_radiance));
  gl_.Uniform3fv(gl_.GetUniformLocation(p, "u_albedo"), 1, glm::value_ptr(lighting.albedo));
  gl_.Uniform1i(gl_.GetUniformLocation(p, "u_sky_lit"), lighting.sky != nullptr);
  if (lighting.sky) {
    set_sky_uniforms(gl_, p, *lighting.sky);
    const glm::vec3 texture_sun(lighting.texture_sun);
    gl_.Uniform3fv(gl_.GetUniformLocation(p, "u_texture_sun"), 1, glm::value_ptr(texture_sun));
  }
  gl_.Uniform1i(gl_.GetUniformLocation(p, "u_textured"), store_.texture_array() != 0);
  gl_.Uniform1i(gl_.GetUniformLocation(p, "u_tiles"), 0);
  gl_.Uniform1i(gl_.GetUniformLocation(p, "u_texture"), 1);
  gl_.Uniform1i(gl_.GetUniformLocation(p, "u_normals"), 2);
  gl_.Uniform1i(gl_.GetUniformLocation(p, "u_fallback"), 3);
  gl_.Uniform1i(gl_.GetUniformLocation(p, "u_normal_map"), normal_map_ != 0);
  gl_.ActiveTexture(GL_TEXTURE3);
  gl_.BindTexture(GL_TEXTURE_2D_ARRAY, store_.fallback_texture_array());
  gl_.ActiveTexture(GL_TEXTURE2);
  gl_.BindTexture(GL_TEXTURE_2D_ARRAY, normal_map_);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_BUFFER, table_texture_);
  gl_.ActiveTexture(GL_TEXTURE1);
  gl_.BindTexture(GL_TEXTURE_2D_ARRAY, store_.texture_array());

  gl_.BindVertexArray(tile_vao_);
  for (const TileChoice& c : s.tiles) {
    const int resident = store_.finest_resident(c.tile);
    if (resident < 0) continue;
    uint32_t level = c.level;
    if (int(level) < resident) {
      level = uint32_t(resident);
      ++counts.missing_levels;
    }
    const TileLocation& loc = store_.location(c.tile);
    if (pointed_at_ != std::pair(loc.vertex_offset, loc.morph_offset))
      point_tile_attributes(loc.vertex_offset, loc.morph_offset);
    const MeshLevel& l = meshes_.tile(c.tile).levels[level];
    gl_.VertexAttribI1ui(5, c.tile);
    gl_.VertexAttribI1ui(6, c.tile);
    gl_.DrawElementsBaseVertex(GL_TRIANGLE_FAN, GLsizei(l.fans.size()), GL_UNSIGNED_INT,
                               reinterpret_cast<const void*>(loc.index_offset[level]),
                               loc.base_vertex);
    counts.triangles += l.triangles;
    ++counts.tiles_per_level[level];
  }

  // Stitches: each vertex a byte copy of its tile's packed vertex and morph offsets.
  std::vector<StitchGpuVertex> gpu(stitches.size());
  const uint32_t stride = meshes_.levels() - 1;
  for (size_t i = 0; i < stitches.size(); ++i) {
    const TileMesh& tile = meshes_.tile(stitches[i].tile);
    StitchGpuVertex& g = gpu[i];
    g.packed = tile.vertices[stitches[i].vertex];
    g.tile = stitches[i].tile;
    g.owner = stitches[i - i % 3].tile;
    std::fill(std::begin(g.morph), std::end(g.morph), int8_t{0});
    for (uint32_t k = 0; k < stride; ++k)
      g.morph[k] = tile.morph[size_t(stitches[i].vertex) * stride + k];
  }
  if (!gpu.empty()) {
    gl_.BindVertexArray(stitch_vao_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, stitch_buffer_);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(gpu.size() * sizeof(StitchGpuVertex)), gpu.data(),
                   GL_STREAM_DRAW);
    gl_.DrawArrays(GL_TRIANGLES, 0, GLsizei(gpu.size()));
    gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
  }
  counts.stitch_triangles = stitches.size() / 3;
  gl_.BindVertexArray(0);
  if (lighting.sky) {  // at the far plane, where no terrain is
    sky_pass_->set_sky(*lighting.sky);
    gl_.DepthFunc(GL_LEQUAL);
    gl_.DepthMask(GL_FALSE);
    const int viewport[4] = {0, 0, camera.width, camera.height};
    sky_pass_->draw(glm::inverse(glm::dmat4(vp)), viewport);
    gl_.DepthMask(GL_TRUE);
    gl_.DepthFunc(GL_LESS);
  }
  gl_.UseProgram(0);
  return counts;
}

uint64_t crack_pixels(const std::vector<uint8_t>& rgba, int w, int h, const uint8_t key[3]) {
  return crack_pixel_indices(rgba, w, h, key).size();
}

std::vector<size_t> crack_pixel_indices(const std::vector<uint8_t>& rgba, int w, int h,
                                        const uint8_t key[3]) {
  // Key pixels that the background reaching the picture's edge does not reach (4-connected):
  // holes enclosed by terrain. A dip in the silhouette is open to the sky and not counted.
  const size_t n = size_t(w) * h;
  std::vector<uint8_t> state(n, 0);  // 1: key, 2: key reached from the edge
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = &rgba[i * 4];
    state[i] = p[0] == key[0] && p[1] == key[1] && p[2] == key[2];
  }
  std::vector<size_t> stack;
  auto reach = [&](size_t i) {
    if (state[i] == 1) state[i] = 2, stack.push_back(i);
  };
  for (int x = 0; x < w; ++x) reach(size_t(x)), reach(size_t(h - 1) * w + x);
  for (int y = 0; y < h; ++y) reach(size_t(y) * w), reach(size_t(y) * w + w - 1);
  while (!stack.empty()) {
    const size_t i = stack.back();
    stack.pop_back();
    const int x = int(i % w), y = int(i / w);
    if (x > 0) reach(i - 1);
    if (x + 1 < w) reach(i + 1);
    if (y > 0) reach(i - w);
    if (y + 1 < h) reach(i + w);
  }
  std::vector<size_t> holes;
  for (size_t i = 0; i < n; ++i) {
    if (state[i] == 1) holes.push_back(i);
  }
  return holes;
}

}  // namespace terrain::render
