// The renderer lit by the sky (terrain.frag, sky.frag through Renderer::draw) against the
// double-precision reference (terrain/sky.hpp), pixel by pixel, on llvmpipe (EGL surfaceless)
// into a float framebuffer. The terrain is a tilted plane (heights 2x + y units on a 10 m grid:
// every level of it is the plane, so the drawn normal is known): each pixel's ray is cut with
// it in double and the reference gives albedo/π · (sun + sky SH irradiance) through aerial
// perspective; rays that miss it (or leave the data set) see the reference sky.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>

#include "egl_test_context.hpp"
#include "render/camera.hpp"
#include "render/mesh_set.hpp"
#include "render/offscreen_target.hpp"
#include "render/renderer.hpp"
#include "render/selection.hpp"
#include "render/stitching.hpp"
#include "render/tile_store.hpp"
#include "terrain/build.hpp"
#include "terrain/dem.hpp"
#include "terrain/sky.hpp"

using namespace terrain::render;

namespace {

constexpr int kSize = 513, kWidth = 96, kHeight = 64;
constexpr double kSpacing = 10, kDzDx = 2 / kSpacing, kDzDy = 1 / kSpacing;  // per metre

// z = 2x + y in units (x east, y rows south): in world metres z = 0.2 X − 0.1 Y.
class Plane final : public terrain::DemSource {
 public:
  int width() const override { return kSize; }
  int height() const override { return kSize; }
  void read(int x0, int y0, int w, int h, float* out) const override {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) out[y * w + x] = float(2 * (x0 + x) + (y0 + y));
  }
  double spacing_x() const override { return kSpacing; }
  double spacing_y() const override { return kSpacing; }
  std::string description() const override { return "a tilted plane"; }
};

double plane_z(double x, double y) {
  return kDzDx * x - kDzDy * y;
}

const terrain::Dataset& dataset() {
  static const terrain::Dataset d = [] {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("hdrterrain-test-" + std::to_string(::getpid())) / "sky";
    std::filesystem::create_directories(dir);
    terrain::BuildOptions o;
    o.textures = false;
    const std::string path = (dir / "plane.hdrt").string();
    terrain::build_dataset(Plane(), o, path);
    return terrain::Dataset::open(path);
  }();
  return d;
}

struct Worst {
  double terrain = 0, sky = 0;
  int terrain_pixels = 0, sky_pixels = 0;
};

// Relative error allowed per channel. The GPU works in float (ε = 6e-8): the plane's slopes
// (0.2, −0.1) are exact in the normal map, the Perez terms, the SH sum, the exponentials and
// the distance each lose a few ε to ~10⁻⁶ relative (sky_gl_test.cpp bounds the sky alone per
// pixel). 10⁻⁵ is about ten times the worst this test measures (it prints it: 1.3e-6).
constexpr double kRelative = 1e-5;

Worst compare(const GladGLContext& gl, const MeshSet& meshes, ResidentTileStore& store,
              Renderer& renderer, const terrain::Sky& sky, const Camera& camera) {
  const Selection s = select_tiles(meshes, camera, 1.0);
  const std::vector<StitchVertex> stitches = stitch(meshes, s);
  store.begin_frame(s, camera, 0.0);
  Lighting lighting;
  lighting.sky = &sky;
  lighting.albedo = glm::vec3(0.3f, 0.5f, 0.7f);
  renderer.draw(s, stitches, camera, lighting);
  std::vector<float> pixels(size_t{kWidth} * kHeight * 4);
  gl.ReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_FLOAT, pixels.data());
  EXPECT_EQ(gl.GetError(), GLenum(GL_NO_ERROR));

  const glm::dmat4 inverse = glm::inverse(glm::dmat4(glm::mat4(camera.relative_view_projection())));
  const glm::dvec3 n = glm::normalize(glm::dvec3(-kDzDx, kDzDy, 1));
  const glm::dvec3 albedo(0.3, 0.5, 0.7);
  const glm::dvec3 lit =
      albedo / std::numbers::pi * (sky.sun_irradiance(n) + sky.sky_irradiance_sh(n));
  const double extent = (kSize - 1) * kSpacing;
  Worst worst;
  for (int j = 0; j < kHeight; ++j)
    for (int i = 0; i < kWidth; ++i) {
      const glm::dvec4 ndc(2 * (i + 0.5) / kWidth - 1, 2 * (j + 0.5) / kHeight - 1, -1, 1);
      const glm::dvec4 p = inverse * ndc;
      const glm::dvec3 d = glm::normalize(glm::dvec3(p) / p.w);
      // The plane relative to the camera: z − z_plane(x, y) = 0 along c + t d.
      const glm::dvec3 c = camera.position;
      const double above = c.z - plane_z(c.x, c.y);
      const double rate = d.z - (kDzDx * d.x - kDzDy * d.y);
      const double t = rate < 0 ? above / -rate : -1;
      const glm::dvec3 hit = c + t * d;
      const double margin = 2 * kSpacing;  // the far plane and the data set's edge: skipped
      const bool inside =
          hit.x > margin && hit.x < extent - margin && -hit.y > margin && -hit.y < extent - margin;
      glm::dvec3 want;
      bool is_terrain = false;
      if (t > 0 && inside && t < 0.9 * camera.far_plane) {
        want = sky.aerial_perspective(lit, c.z, t, d);
        is_terrain = true;
      } else if (t < 0 && d.z > 0.01) {  // open sky, clear of the data set's edge
        want = sky.radiance(d);
        const double rim =
            glm::dot(d, sky.params().sun_direction) - std::cos(terrain::kSunAngularRadius);
        if (std::abs(rim) < 1e-5) continue;
      } else {
        continue;
      }
      const float* got = &pixels[(size_t(j) * kWidth + i) * 4];
      double e = 0;
      for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(got[k] - want[k]) / want[k]);
      EXPECT_LE(e, kRelative) << (is_terrain ? "terrain" : "sky") << " pixel " << i << "," << j
                              << " GPU " << got[0] << " " << got[1] << " " << got[2]
                              << " reference " << want.r << " " << want.g << " " << want.b;
      if (is_terrain) {
        worst.terrain = std::max(worst.terrain, e);
        ++worst.terrain_pixels;
      } else {
        worst.sky = std::max(worst.sky, e);
        ++worst.sky_pixels;
      }
    }
  return worst;
}

}  // namespace

TEST(SkyLighting, TerrainAndSkyPixelsAreTheReferences) {
  terrain_test::EglContext context;
  const GladGLContext& gl = context.gl();
  const MeshSet meshes(dataset(), Hierarchy::nested);
  ResidentTileStore store(gl, meshes);
  Renderer renderer(gl, meshes, store);
  const OffscreenTarget target(gl, kWidth, kHeight, GL_RGBA32F);
  gl.BindFramebuffer(GL_FRAMEBUFFER, target.framebuffer());
  ASSERT_EQ(gl.CheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));

  terrain::SkyParams params;
  params.sun_direction = glm::normalize(glm::dvec3(-0.6, 0.3, 0.25));  // low, over the slope
  struct View {
    const char* name;
    double yaw_deg, pitch_deg, above, altitude;
  };
  // Down onto the slope; and along it with the horizon and the sky, the sun in view; that with
  // the plane's z = 0 placed 1.5 km above sea level (thinner air, u_sky_altitude).
  for (const View& v : {View{"down", 200, -40, 300, 0}, View{"horizon", 150, 5, 80, 0},
                        View{"horizon 1.5 km up", 150, 5, 80, 1500}}) {
    params.altitude = v.altitude;
    const terrain::Sky sky(params);
    Camera camera;
    camera.width = kWidth;
    camera.height = kHeight;
    camera.position = {2560, -2560, 0};
    camera.position.z = plane_z(camera.position.x, camera.position.y) + v.above;
    camera.yaw = glm::radians(v.yaw_deg);
    camera.pitch = glm::radians(v.pitch_deg);
    camera.near_plane = 1;
    camera.far_plane = 2e4;
    const Worst w = compare(gl, meshes, store, renderer, sky, camera);
    std::printf("%s: %d terrain pixels (largest relative error %.2g), %d sky (%.2g)\n", v.name,
                w.terrain_pixels, w.terrain, w.sky_pixels, w.sky);
    EXPECT_GT(w.terrain_pixels, kWidth * kHeight / 10) << v.name;
    if (v.pitch_deg > 0) {
      EXPECT_GT(w.sky_pixels, kWidth * kHeight / 4) << v.name;
    }
  }
}
