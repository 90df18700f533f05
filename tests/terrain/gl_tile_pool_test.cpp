// The memory manager on real data and real GL: pieces of a built .hdrt laid out as the pool
// header says (packed vertex, morph bytes, indices), and the GL layer's buffer read back on EGL
// surfaceless (llvmpipe) equal to them after a run under eviction and a small cap.
#include <glad/gl.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "egl_test_context.hpp"
#include "paging_test_support.hpp"
#include "terrain/build.hpp"
#include "terrain/dem.hpp"
#include "terrain/gl_tile_pool.hpp"
#include "terrain/pager.hpp"

namespace {

using terrain::TileRequest;

std::string built_dataset() {
  const std::string dir = ::testing::TempDir() + "/gl_tile_pool_test";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/terrain.hdrt";
  if (!std::filesystem::exists(path)) {
    terrain::BuildOptions o;
    o.textures = false;
    o.spacing_x = o.spacing_y = 10;
    o.threads = 2;
    terrain::build_dataset(*terrain::generate_fbm(513, 3), o, path);  // 2 × 2 tiles
  }
  return path;
}

// Empty when the pool holds tile d.tile's vertices [0, block_end) and level's indices exactly as
// the file has them (read here from the TileView, not from the pieces).
std::string check_against_file(const std::vector<uint8_t>& pool, const terrain::TileDraw& d,
                               const terrain::Dataset& data) {
  const terrain::TileView v = data.tile(d.tile);
  const uint32_t level = static_cast<uint32_t>(d.level), morphs = v.header->levels - 1;
  if (d.stride != ((4 + morphs + 3) & ~3u)) return "stride " + std::to_string(d.stride);
  for (uint32_t i = 0; i < v.levels[level].block_end; ++i) {
    const uint8_t* p = pool.data() + d.chunk_offset + uint64_t{i} * d.stride;
    terrain::PackedVertex pv;
    std::memcpy(&pv, p, 4);
    if (pv.a != v.vertices[i].a || pv.b != v.vertices[i].b)
      return "tile " + std::to_string(d.tile) + " vertex " + std::to_string(i);
    if (std::memcmp(p + 4, v.morph.data() + size_t{i} * morphs, morphs) != 0)
      return "tile " + std::to_string(d.tile) + " morph of vertex " + std::to_string(i);
    for (uint32_t b = 4 + morphs; b < d.stride; ++b)
      if (p[b] != 0) return "padding";
  }
  const auto idx = v.level_indices(level);
  if (d.index_count != idx.size()) return "index count";
  if (std::memcmp(pool.data() + d.index_offset, idx.data(), idx.size_bytes()) != 0)
    return "tile " + std::to_string(d.tile) + " indices of level " + std::to_string(level);
  return {};
}

// Views of 3 of the 4 tiles that change every 25 frames, in a pool that holds about half of the
// finest data, with a 40 KiB cap; the mirror and, once at the end, the GL buffer hold every drawn
// tile exactly.
TEST(GlTilePool, TheBufferHoldsTheFilesBytes) {
  const terrain::Dataset data = terrain::Dataset::open(built_dataset());
  auto source = std::make_shared<terrain::DatasetSource>(data);
  terrain::PagerOptions o;
  o.pool_bytes = 1 << 20;
  o.min_chunk = 16 * 1024;
  o.upload_cap = 40 * 1024;
  o.prefetch_horizons.clear();
  terrain::Pager pager(source, o);

  terrain_test::EglContext context;
  const GladGLContext& gl = context.gl();
  terrain::GlTilePool gpu(gl, o.pool_bytes);
  paging_test::Mirror mirror(o.pool_bytes);

  uint64_t evictions = 0, moved = 0, checked = 0, uploaded = 0;
  std::vector<terrain::TileDraw> last;
  for (uint64_t f = 1; f <= 400; ++f) {
    std::vector<TileRequest> asks;
    const uint32_t phase = static_cast<uint32_t>(f / 25);
    for (uint32_t t = 0; t < 3; ++t)  // 3 of the 4 tiles, levels 0..8
      asks.push_back({(t + phase) % 4, (t * 5 + phase) % 9});
    const auto plan = pager.frame(f, asks, {});
    ASSERT_LE(plan.stats.upload_bytes, o.upload_cap);
    EXPECT_EQ(gpu.apply(plan.ops), plan.stats.upload_bytes);
    mirror.apply(plan.ops);
    for (const auto& d : plan.draws)
      if (d.level >= 0) {
        ASSERT_EQ(check_against_file(mirror.bytes, d, data), "") << "frame " << f;
        ++checked;
      }
    evictions += plan.stats.evictions;
    moved += plan.stats.moved_bytes;
    uploaded += plan.stats.upload_bytes;
    last = plan.draws;
    pager.wait_idle();
  }
  std::printf(
      "400 frames: %llu tile draws checked, %llu evictions, %llu bytes moved, %llu bytes "
      "uploaded (cap %llu a frame)\n",
      (unsigned long long)checked, (unsigned long long)evictions, (unsigned long long)moved,
      (unsigned long long)uploaded, (unsigned long long)o.upload_cap);
  EXPECT_GT(evictions, 0u);
  EXPECT_GT(moved, 0u);
  EXPECT_GT(checked, 1000u);
  std::vector<uint8_t> back(o.pool_bytes);
  gl.BindBuffer(GL_COPY_READ_BUFFER, gpu.buffer());
  gl.GetBufferSubData(GL_COPY_READ_BUFFER, 0, static_cast<GLsizeiptr>(back.size()), back.data());
  gl.BindBuffer(GL_COPY_READ_BUFFER, 0);
  ASSERT_EQ(gl.GetError(), static_cast<GLenum>(GL_NO_ERROR));
  int drawn = 0;
  for (const auto& d : last)
    if (d.level >= 0) {
      EXPECT_EQ(check_against_file(back, d, data), "");
      ++drawn;
    }
  EXPECT_GT(drawn, 0);
}

}  // namespace
