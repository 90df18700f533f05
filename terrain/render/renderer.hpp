// Draws a selection: every tile in one call at its level (glDrawElementsBaseVertex over the
// store's buffers, fans with primitive restart), then all stitch triangles in one call from
// duplicated border vertices, into whatever framebuffer is bound (the program's default one:
// linear radiance, which the shim tone-maps).
#pragma once

#include <glad/gl.h>

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "render/camera.hpp"
#include "render/mesh_set.hpp"
#include "render/selection.hpp"
#include "render/stitching.hpp"
#include "render/tile_store.hpp"
#include "terrain/sky.hpp"

namespace terrain {
class SkyPass;
}

namespace terrain::render {

// The radiance model the renderer draws with. With a `sky`: its sky and sun disc behind the
// terrain, the terrain's colour (the pre-lit texture with the build's sun divided out by the
// drawn normal, `texture_sun`) lit by its sun and sky irradiance, through aerial perspective
// (terrain.frag). Without (flat): the pre-lit texture times sun_radiance over one background
// colour, what the crack check draws over its key colour.
struct Lighting {
  const Sky* sky = nullptr;         // not owned; outlives the draw
  glm::dvec3 texture_sun{0, 0, 1};  // towards the sun of the data set's pre-lit texture
  glm::vec3 sun_radiance{
      1.0e4f};                   // flat: a sunlit, pre-lit texel of 1.0; a shadowed slope's is 0.3
  glm::vec3 background{2.0e3f};  // flat: the sky, a key colour for the crack check
  glm::vec3 albedo{0.5f};        // data sets without textures
};

struct DrawCounts {
  uint64_t triangles = 0, stitch_triangles = 0;
  std::vector<uint32_t> tiles_per_level;
  uint32_t missing_levels = 0;  // tiles drawn coarser than selected (data not resident)
};

class Renderer {
 public:
  Renderer(const GladGLContext& gl, const MeshSet& meshes, TileStore& store);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Clears (to the flat background) and draws the terrain, then the sky where depth is 1.
  // `stitches` as stitch() returns them.
  DrawCounts draw(const Selection& s, const std::vector<StitchVertex>& stitches,
                  const Camera& camera, const Lighting& lighting);

 private:
  void upload_tile_table(const Selection& s, const Camera& camera);
  void point_tile_attributes(size_t vertex_offset, size_t morph_offset);
  const GladGLContext& gl_;
  const MeshSet& meshes_;
  TileStore& store_;
  GLuint program_ = 0, tile_vao_ = 0, stitch_vao_ = 0, stitch_buffer_ = 0, table_buffer_ = 0,
         table_texture_ = 0, normal_map_ = 0;
  GLint tile_at_ = -1;
  std::vector<float> table_;
  std::pair<size_t, size_t> pointed_at_{0, 0};  // the tile attributes' vertex and morph offsets
  std::unique_ptr<terrain::SkyPass> sky_pass_;
};

// Pixels of `key` (RGBA8 rows) in a picture drawn over a background of a colour the terrain
// never has, enclosed by terrain: not 4-connected to the background at the picture's edge (the
// holes a crack leaves; terrain-anchors.md §6.2 item 3 without the reference render).
uint64_t crack_pixels(const std::vector<uint8_t>& rgba, int width, int height,
                      const uint8_t key[3]);
std::vector<size_t> crack_pixel_indices(const std::vector<uint8_t>& rgba, int width, int height,
                                        const uint8_t key[3]);

}  // namespace terrain::render
