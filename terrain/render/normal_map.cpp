#include "render/normal_map.hpp"

#include <glad/gl.h>

#include <algorithm>

namespace terrain::render {

std::vector<float> tile_slopes(const MeshSet& m, uint32_t t) {
  const TileMesh& tile = m.tile(t);
  const int64_t last_x = int64_t(m.tiles_x()) * kTileCells,
                last_y = int64_t(m.tiles_y()) * kTileCells;
  // The height in metres at global sample (gx, gy), clamped to the data set.
  auto height = [&](int64_t gx, int64_t gy) {
    gx = std::clamp<int64_t>(gx, 0, last_x);
    gy = std::clamp<int64_t>(gy, 0, last_y);
    const uint32_t tx = uint32_t(std::min<int64_t>(gx / kTileCells, m.tiles_x() - 1));
    const uint32_t ty = uint32_t(std::min<int64_t>(gy / kTileCells, m.tiles_y() - 1));
    const std::vector<double>& full = m.full_resolution(ty * m.tiles_x() + tx);
    return full[size_t(gy - ty * kTileCells) * kTileSamples + size_t(gx - tx * kTileCells)] *
           m.height_unit();
  };
  std::vector<float> out(size_t(kTileSamples) * kTileSamples * 2);
  for (uint32_t sy = 0; sy < kTileSamples; ++sy)
    for (uint32_t sx = 0; sx < kTileSamples; ++sx) {
      const int64_t gx = int64_t(tile.tile_x) * kTileCells + sx;
      const int64_t gy = int64_t(tile.tile_y) * kTileCells + sy;
      const int64_t w = std::max<int64_t>(gx - 1, 0), e = std::min(gx + 1, last_x);
      const int64_t n = std::max<int64_t>(gy - 1, 0), s = std::min(gy + 1, last_y);
      float* p = &out[(size_t(sy) * kTileSamples + sx) * 2];
      p[0] = float((height(e, gy) - height(w, gy)) / (double(e - w) * m.spacing_x()));
      // Rows run south: north is −y in samples, +y in the world.
      p[1] = float((height(gx, n) - height(gx, s)) / (double(s - n) * m.spacing_y()));
    }
  return out;
}

unsigned make_normal_map(const GladGLContext& gl, const MeshSet& m) {
  GLint max_layers = 0;
  gl.GetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
  if (m.tile_count() > size_t(max_layers)) return 0;
  GLuint texture = 0;
  gl.GenTextures(1, &texture);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, texture);
  gl.TexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RG32F, kTileSamples, kTileSamples,
                GLsizei(m.tile_count()), 0, GL_RG, GL_FLOAT, nullptr);
  for (uint32_t t = 0; t < m.tile_count(); ++t) {
    const std::vector<float> slopes = tile_slopes(m, t);
    gl.TexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, GLint(t), kTileSamples, kTileSamples, 1, GL_RG,
                     GL_FLOAT, slopes.data());
  }
  gl.GenerateMipmap(GL_TEXTURE_2D_ARRAY);  // far away, the mean slope of what a pixel covers
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, 0);
  return texture;
}

}  // namespace terrain::render
