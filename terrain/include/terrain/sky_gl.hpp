// The sky on the GPU: sky.glsl's uniforms from the double-precision model (sky.hpp), and the
// full-screen background pass (shaders/terrain/sky.vert + sky.frag).
#pragma once

#include <glm/mat4x4.hpp>
#include <string>

#include "terrain/sky.hpp"

struct GladGLContext;

namespace terrain {

// Sets sky.glsl's uniforms in `program` (made current with glUseProgram by the caller) from
// `sky`; uniforms the program does not use are skipped. Call when the sun or turbidity change.
void set_sky_uniforms(const GladGLContext& gl, unsigned program, const Sky& sky);

class SkyPass {
 public:
  // Builds the program in the current context (GL 3.3 core, or `header` for another version);
  // throws ShaderError.
  explicit SkyPass(const GladGLContext& gl, const std::string& header = "#version 330 core\n");
  ~SkyPass();  // the same context current
  SkyPass(const SkyPass&) = delete;
  SkyPass& operator=(const SkyPass&) = delete;

  void set_sky(const Sky& sky);
  // Draws the sky over the bound framebuffer's viewport (x, y, w, h): depth test and writes as
  // the caller set them (the triangle lies at the far plane, z = w). inverse_view_projection is
  // inverse(projection × view without its translation); near_ndc_z -1 for GL's default depth
  // range, 1 under reversed Z (glClipControl with a reversed projection).
  void draw(const glm::dmat4& inverse_view_projection, const int viewport[4],
            float near_ndc_z = -1);
  unsigned program() const { return program_; }

 private:
  const GladGLContext& gl_;
  unsigned program_ = 0, vao_ = 0;
};

}  // namespace terrain
