// The renderer on the memory manager (G7 in the renderer, terrain-anchors.md §9): PagedTileStore
// under a small pool and a small upload cap over the camera paths, on llvmpipe (EGL
// surfaceless). Each frame's uploads stay within the cap, the pool's high water within the pool,
// levels not yet resident are counted and later resolved, and once everything wanted is
// resident the screen-space error is within τ (G3) and the picture is the resident store's,
// byte for byte; while some are drawn coarser than wanted, the picture has no cracks (G4).
#include <glad/gl.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <memory>

#include "egl_test_context.hpp"
#include "render/camera_path.hpp"
#include "render/mesh_set.hpp"
#include "render/paged_tile_store.hpp"
#include "render/renderer.hpp"
#include "render/selection.hpp"
#include "render/stitching.hpp"
#include "render/surface_error.hpp"
#include "terrain/build.hpp"
#include "terrain/dem.hpp"

using namespace terrain::render;

namespace {

constexpr int kWidth = 320, kHeight = 240;
constexpr double kTau = 1;
const uint8_t kKey[3] = {255, 0, 255};  // the background, which no texel is

// A generated 1025² fBm data set (4 × 4 tiles) with textures, built once.
const terrain::Dataset& dataset() {
  static const terrain::Dataset d = [] {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("hdrterrain-paged-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    terrain::BuildOptions o;
    o.threads = 2;
    const std::string path = (dir / "fbm1025.hdrt").string();
    terrain::build_dataset(*terrain::generate_fbm(1025, 7), o, path);
    return terrain::Dataset::open(path);
  }();
  return d;
}

const MeshSet& meshes() {
  static const MeshSet m(dataset(), Hierarchy::nested);
  return m;
}

// An RGBA8 + depth target, the renderer's frames read back from it.
class Target {
 public:
  explicit Target(const GladGLContext& gl) : gl_(gl) {
    gl.GenFramebuffers(1, &fbo_);
    gl.GenRenderbuffers(2, rb_);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb_[0]);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, kWidth, kHeight);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb_[1]);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, kWidth, kHeight);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_[0]);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_[1]);
  }
  ~Target() {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl_.DeleteFramebuffers(1, &fbo_);
    gl_.DeleteRenderbuffers(2, rb_);
  }
  std::vector<uint8_t> pixels() const {
    std::vector<uint8_t> out(size_t(kWidth) * kHeight * 4);
    gl_.ReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
    return out;
  }

 private:
  const GladGLContext& gl_;
  GLuint fbo_ = 0, rb_[2] = {};
};

// One frame as hdrterrain render draws it: select, page, clamp to what is resident, stitch,
// draw. Plain reflectance, so that the 8-bit picture shows the texture.
struct Frame {
  Selection drawn;
  uint32_t missing = 0;
  StoreCounters counters;
};
Frame draw_frame(TileStore& store, Renderer& renderer, const Camera& camera, double seconds) {
  Frame f;
  f.drawn = select_tiles(meshes(), camera, kTau);
  store.begin_frame(f.drawn, camera, seconds);
  f.missing = clamp_to_resident(f.drawn, store);
  f.counters = store.counters();
  Lighting plain;
  plain.sun_radiance = glm::vec3(1);
  plain.background = glm::vec3(1, 0, 1);
  renderer.draw(f.drawn, stitch(meshes(), f.drawn), camera, plain);
  return f;
}

Camera camera_at(PathKind path, int frame) {
  return camera_on_path(path, meshes(), frame * kFrameSeconds, kWidth, kHeight);
}

}  // namespace

// Over the paths' first 240 frames (4 s), with a pool of a quarter of the data set (16 MB: its
// 16 tiles whole take 4 MB chunks) and a cap of 128 KB, the paging thread running (as in
// the program, but waited for after each frame so that the run does not depend on thread
// timing): every frame's uploads within the cap and the cap reached, the pool's high water
// within the pool, evictions where the view turns, missing levels counted.
TEST(PagedTileStore, CapAndPoolHoldOverThePaths) {
  terrain_test::EglContext context;
  const GladGLContext& gl = context.gl();
  Target target(gl);
  for (PathKind path : {PathKind::yaw, PathKind::flyover, PathKind::grazing}) {
    PagedStoreOptions o;
    o.pool_bytes = 16ull << 20;
    o.upload_cap = 128 * 1024;
    o.texture_layers = 12;
    PagedTileStore store(gl, dataset(), meshes(), o);
    Renderer renderer(gl, meshes(), store);
    uint64_t evictions = 0, missing_frames = 0, uploaded = 0, largest = 0;
    for (int i = 0; i < 240; ++i) {
      const Frame f = draw_frame(store, renderer, camera_at(path, i), i * kFrameSeconds);
      EXPECT_LE(f.counters.upload_bytes, o.upload_cap) << path_name(path) << " frame " << i;
      EXPECT_LE(f.counters.high_water, o.pool_bytes) << path_name(path) << " frame " << i;
      EXPECT_EQ(f.counters.pool_used + f.counters.pool_free, o.pool_bytes);
      evictions += f.counters.evictions + f.counters.texture_evictions;
      missing_frames += f.missing > 0;
      uploaded += f.counters.upload_bytes;
      largest = std::max(largest, f.counters.upload_bytes);
      store.wait_idle();
    }
    EXPECT_EQ(gl.GetError(), GLenum(GL_NO_ERROR));
    EXPECT_GT(missing_frames, 0u) << path_name(path);  // the first frames cannot have it all
    std::printf("%-8s: %llu evictions, %llu frames with missing levels, %.2f MB uploaded\n",
                path_name(path), (unsigned long long)evictions, (unsigned long long)missing_frames,
                double(uploaded) / (1 << 20));
    EXPECT_EQ(largest, o.upload_cap) << path_name(path);  // there was more to upload
    if (path == PathKind::yaw) {
      EXPECT_GT(evictions, 0u);  // it turns all the way round
    }
  }
}

// The paging thread made deterministic (wait_idle after each frame): frames of a path, each held
// until nothing wanted is missing. Missing levels are counted at first and resolve within the
// frames the cap allows (the data wanted over the cap, and some); meanwhile the tiles drawn
// coarser than wanted are stitched without cracks; once resolved, G3 holds on what is drawn
// and the picture equals the resident store's.
TEST(PagedTileStore, MissingLevelsResolveToTheResidentPicture) {
  terrain_test::EglContext context;
  const GladGLContext& gl = context.gl();
  Target target(gl);
  ResidentTileStore resident(gl, meshes());
  Renderer resident_renderer(gl, meshes(), resident);
  PagedStoreOptions o;
  o.pool_bytes = 64ull << 20;  // what any view wants fits
  o.upload_cap = 128 * 1024;
  o.texture_layers = 16;
  PagedTileStore paged(gl, dataset(), meshes(), o);
  Renderer paged_renderer(gl, meshes(), paged);
  int frame = 0, clamped_frames = 0;
  for (const auto& [path, at] :
       {std::pair{PathKind::yaw, 0}, std::pair{PathKind::yaw, 300},
        std::pair{PathKind::flyover, 120}, std::pair{PathKind::grazing, 400}}) {
    const Camera camera = camera_at(path, at);
    const std::string where = std::string(path_name(path)) + " frame " + std::to_string(at);
    const Frame want = draw_frame(resident, resident_renderer, camera, 0);
    ASSERT_EQ(want.missing, 0u);
    const std::vector<uint8_t> expected = target.pixels();
    // A bound on the frames it takes: textures get up to half the cap (whole layers), the
    // vertices and indices at least the other half, and the wanted tiles whole are more than
    // they need; a few frames more for the paging thread's hand-over.
    uint64_t geometry_bytes = 0;
    for (const TileChoice& c : want.drawn.tiles) {
      const TileMesh& t = meshes().tile(c.tile);
      geometry_bytes += t.vertices.size() * paged.vertex_stride();
      for (const MeshLevel& l : t.levels) geometry_bytes += l.fans.size() * 4;
    }
    const uint64_t layers_a_frame = o.upload_cap / 2 / meshes().tile(0).texture.size();
    const int limit =
        int(want.drawn.tiles.size() / layers_a_frame + geometry_bytes / (o.upload_cap / 2)) + 8;
    Frame f;
    int frames = 0;
    for (; frames < limit; ++frames) {
      f = draw_frame(paged, paged_renderer, camera, ++frame * kFrameSeconds);
      if (frame == 1) {
        EXPECT_GT(f.missing, 0u) << where;  // a fresh store has nothing
      }
      // Every wanted tile drawn, some coarser than wanted: still watertight (G4) over the key.
      if (f.drawn.tiles.size() == want.drawn.tiles.size()) {
        EXPECT_EQ(crack_pixels(target.pixels(), kWidth, kHeight, kKey), 0u) << where;
        clamped_frames += f.missing > 0;
      }
      if (f.missing == 0) break;
      EXPECT_LE(f.counters.upload_bytes, o.upload_cap);
      paged.wait_idle();
    }
    ASSERT_EQ(f.missing, 0u) << where << ": still missing after " << frames << " frames";
    EXPECT_EQ(f.drawn.tiles.size(), want.drawn.tiles.size()) << where;
    const ErrorStats e = screen_space_error(meshes(), f.drawn, camera);
    EXPECT_LE(e.max_px, kTau + 1e-3) << where;
    EXPECT_EQ(target.pixels(), expected) << where;
    std::printf("%s: resident after %d frames, SSE %.4f px\n", where.c_str(), frames, e.max_px);
  }
  EXPECT_GT(clamped_frames, 0);
  EXPECT_EQ(gl.GetError(), GLenum(GL_NO_ERROR));
}

std::vector<uint8_t> draw_selection(Renderer& renderer, const Target& target, const Selection& s,
                                    const Camera& camera) {
  Lighting plain;
  plain.sun_radiance = glm::vec3(1);
  plain.background = glm::vec3(1, 0, 1);
  renderer.draw(s, stitch(meshes(), s), camera, plain);
  return target.pixels();
}

// Three texture layers for a view of more tiles: once the geometry is resident, the tiles
// without a layer are drawn and counted, and every pixel is either the resident store's (a tile
// with its layer) or the resident store's with its texture chain cut to levels 3 (32²) and
// coarser (GL_TEXTURE_BASE_LEVEL: what the fallback must be, from the data set's own mips; a
// far tile samples those levels anyway and looks the same either way): no pixel of the
// background, of an unfilled layer, or of a fallback that is not the tile's coarse mips.
TEST(PagedTileStore, TilesWithoutTheirLayerDrawTheCoarseMip) {
  terrain_test::EglContext context;
  const GladGLContext& gl = context.gl();
  Target target(gl);
  ResidentTileStore resident(gl, meshes());
  Renderer resident_renderer(gl, meshes(), resident);
  PagedStoreOptions o;
  o.pool_bytes = 64ull << 20;
  o.upload_cap = 1ull << 20;
  o.texture_layers = 3;
  PagedTileStore paged(gl, dataset(), meshes(), o);
  Renderer paged_renderer(gl, meshes(), paged);
  ResidentTileStore coarse(gl, meshes());
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, coarse.texture_array());
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_BASE_LEVEL, 3);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, 0);
  Renderer coarse_renderer(gl, meshes(), coarse);
  // 32², 16², 8² of DXT1 (512 + 128 + 32 bytes) a tile.
  EXPECT_EQ(paged.fallback_first_level(), 3u);
  EXPECT_EQ(paged.fallback_bytes(), 672u * meshes().tile_count());
  int frame = 0;
  size_t coarse_pixels = 0;  // where the fallback differs from the layer: near tiles
  for (const auto& [path, at] :
       {std::pair{PathKind::flyover, 120}, std::pair{PathKind::grazing, 400}}) {
    const Camera camera = camera_at(path, at);
    const std::string where = std::string(path_name(path)) + " frame " + std::to_string(at);
    Frame f;
    for (int i = 0; i < 60; ++i) {
      f = draw_frame(paged, paged_renderer, camera, ++frame * kFrameSeconds);
      if (f.missing == 0) break;
      paged.wait_idle();
    }
    ASSERT_EQ(f.missing, 0u) << where;
    ASSERT_GT(f.drawn.tiles.size(), size_t{o.texture_layers}) << where;
    EXPECT_EQ(f.counters.texture_fallbacks, f.drawn.tiles.size() - o.texture_layers) << where;
    const std::vector<uint8_t> got = target.pixels();
    const std::vector<uint8_t> full = draw_selection(resident_renderer, target, f.drawn, camera);
    const std::vector<uint8_t> coarse = draw_selection(coarse_renderer, target, f.drawn, camera);
    size_t as_full = 0, as_coarse = 0, neither = 0;
    for (size_t i = 0; i < got.size(); i += 4) {
      const bool is_full = std::equal(&got[i], &got[i + 4], &full[i]);
      const bool is_coarse = std::equal(&got[i], &got[i + 4], &coarse[i]);
      as_full += is_full && !is_coarse;
      as_coarse += is_coarse && !is_full;
      neither += !is_full && !is_coarse;
    }
    EXPECT_EQ(neither, 0u) << where;
    EXPECT_GT(as_full, 0u) << where;
    coarse_pixels += as_coarse;
    std::printf(
        "%s: %zu tiles, %llu from the fallback; pixels: %zu the layers', %zu the fallback's\n",
        where.c_str(), f.drawn.tiles.size(), (unsigned long long)f.counters.texture_fallbacks,
        as_full, as_coarse);
  }
  EXPECT_GT(coarse_pixels, 0u);
  EXPECT_EQ(gl.GetError(), GLenum(GL_NO_ERROR));
}

// Texture layers follow the same prediction as the vertex pool: over the yaw path (which turns
// all the way round) and the flyover, fewer tiles are first wanted without their layer when
// prefetch uploads the predicted tiles' textures with what the frame's texture budget leaves.
// (Counts, not times: the paging thread waited for after each frame.)
TEST(PagedTileStore, TexturePrefetchLowersTextureMisses) {
  terrain_test::EglContext context;
  const GladGLContext& gl = context.gl();
  for (PathKind path : {PathKind::yaw, PathKind::flyover}) {
    uint64_t misses[2] = {}, hits[2] = {}, fallbacks[2] = {};  // fallbacks: tile-frames
    for (bool prefetch : {false, true}) {
      PagedStoreOptions o;
      o.pool_bytes = 64ull << 20;
      o.upload_cap = 128 * 1024;  // a texture layer a frame
      o.prefetch = prefetch;
      PagedTileStore store(gl, dataset(), meshes(), o);
      for (int i = 0; i < 240; ++i) {
        const Camera camera = camera_at(path, i);
        store.begin_frame(select_tiles(meshes(), camera, kTau), camera, i * kFrameSeconds);
        const StoreCounters c = store.counters();
        misses[prefetch] += c.texture_misses;
        hits[prefetch] += c.texture_hits;
        fallbacks[prefetch] += c.texture_fallbacks;
        store.wait_idle();
      }
    }
    std::printf(
        "%-8s: texture misses %llu / hits %llu / fallback tile-frames %llu without "
        "prefetch, %llu / %llu / %llu with\n",
        path_name(path), (unsigned long long)misses[0], (unsigned long long)hits[0],
        (unsigned long long)fallbacks[0], (unsigned long long)misses[1],
        (unsigned long long)hits[1], (unsigned long long)fallbacks[1]);
    EXPECT_EQ(hits[0], 0u) << path_name(path);  // nothing is evicted: every first want a miss
    EXPECT_LT(misses[1], misses[0]) << path_name(path);
    EXPECT_GT(hits[1], 0u) << path_name(path);
  }
  EXPECT_EQ(gl.GetError(), GLenum(GL_NO_ERROR));
}

TEST(PagedTileStore, RefusesWhatCannotWork) {
  terrain_test::EglContext context;
  PagedStoreOptions o;
  o.upload_cap = 64 * 1024;  // below two 256² DXT1 chains (2 × 43704 bytes)
  EXPECT_THROW(PagedTileStore(context.gl(), dataset(), meshes(), o), std::invalid_argument);
  const MeshSet grid(dataset(), Hierarchy::grid);
  EXPECT_THROW(PagedTileStore(context.gl(), dataset(), grid, PagedStoreOptions{}),
               std::invalid_argument);
}
