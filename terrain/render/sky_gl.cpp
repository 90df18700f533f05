#include "terrain/sky_gl.hpp"

#include <glad/gl.h>

#include <glm/gtc/type_ptr.hpp>

#include "terrain/shader_program.hpp"

namespace terrain {

void set_sky_uniforms(const GladGLContext& gl, unsigned program, const Sky& sky) {
  auto vec3 = [&](const char* name, const glm::dvec3& v) {
    const GLint at = gl.GetUniformLocation(program, name);
    if (at >= 0) gl.Uniform3f(at, float(v.x), float(v.y), float(v.z));
  };
  const Perez &Y = sky.perez(0), &x = sky.perez(1), &y = sky.perez(2);
  vec3("u_sky_A", {Y.A, x.A, y.A});
  vec3("u_sky_B", {Y.B, x.B, y.B});
  vec3("u_sky_C", {Y.C, x.C, y.C});
  vec3("u_sky_D", {Y.D, x.D, y.D});
  vec3("u_sky_E", {Y.E, x.E, y.E});
  const double theta_s = sky.sun_zenith_angle();
  vec3("u_sky_zenith_over_f0", {sky.zenith_luminance() / Y(1, theta_s),
                                sky.zenith_x() / x(1, theta_s), sky.zenith_y() / y(1, theta_s)});
  vec3("u_sun_direction", sky.params().sun_direction);
  vec3("u_sun_radiance", sky.sun_radiance());
  vec3("u_sun_illuminance", sky.sun_irradiance(sky.params().sun_direction));
  vec3("u_sky_rayleigh", sky.rayleigh_extinction());
  vec3("u_sky_aerosol", sky.aerosol_extinction());
  if (const GLint at = gl.GetUniformLocation(program, "u_sky_scale_heights"); at >= 0)
    gl.Uniform2f(at, float(Sky::kRayleighScaleHeight), float(Sky::kAerosolScaleHeight));
  if (const GLint at = gl.GetUniformLocation(program, "u_sky_altitude"); at >= 0)
    gl.Uniform1f(at, float(sky.params().altitude));
  if (const GLint at = gl.GetUniformLocation(program, "u_sun_cos_radius"); at >= 0)
    gl.Uniform1f(at, float(std::cos(kSunAngularRadius)));
  if (const GLint at = gl.GetUniformLocation(program, "u_sky_sh"); at >= 0) {
    float sh[27];
    for (int i = 0; i < 9; ++i)
      for (int c = 0; c < 3; ++c) sh[3 * i + c] = float(sky.irradiance_sh()[i][c]);
    gl.Uniform3fv(at, 9, sh);
  }
}

SkyPass::SkyPass(const GladGLContext& gl, const std::string& header)
    : gl_(gl), program_(build_program(gl, "sky.vert", "sky.frag", header)) {
  gl_.GenVertexArrays(1, &vao_);
}

SkyPass::~SkyPass() {
  gl_.DeleteVertexArrays(1, &vao_);
  gl_.DeleteProgram(program_);
}

void SkyPass::set_sky(const Sky& sky) {
  GLint previous = 0;
  gl_.GetIntegerv(GL_CURRENT_PROGRAM, &previous);
  gl_.UseProgram(program_);
  set_sky_uniforms(gl_, program_, sky);
  gl_.UseProgram(static_cast<GLuint>(previous));
}

void SkyPass::draw(const glm::dmat4& inverse_view_projection, const int viewport[4],
                   float near_ndc_z) {
  gl_.UseProgram(program_);
  const glm::mat4 m(inverse_view_projection);
  gl_.UniformMatrix4fv(gl_.GetUniformLocation(program_, "u_inverse_view_projection"), 1, GL_FALSE,
                       glm::value_ptr(m));
  gl_.Uniform4f(gl_.GetUniformLocation(program_, "u_viewport"), float(viewport[0]),
                float(viewport[1]), float(viewport[2]), float(viewport[3]));
  gl_.Uniform1f(gl_.GetUniformLocation(program_, "u_near_ndc_z"), near_ndc_z);
  gl_.BindVertexArray(vao_);
  gl_.DrawArrays(GL_TRIANGLES, 0, 3);
  gl_.BindVertexArray(0);
}

}  // namespace terrain
