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

TEST(PagedTileStore, RefusesWhatCannotWork) {
  terrain_test::EglContext context;
  PagedStoreOptions o;
  o.upload_cap = 64 * 1024;  // below two 256² DXT1 chains (2 × 43704 bytes)
  EXPECT_THROW(PagedTileStore(context.gl(), dataset(), meshes(), o), std::invalid_argument);
  const MeshSet grid(dataset(), Hierarchy::grid);
  EXPECT_THROW(PagedTileStore(context.gl(), dataset(), grid, PagedStoreOptions{}),
               std::invalid_argument);
}
