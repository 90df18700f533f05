// sky.frag on llvmpipe (EGL surfaceless) against the double-precision model, pixel by pixel:
// the sky over a wide view towards the sun and a narrow one over the disc, read back from a
// float framebuffer. The bound is derived per pixel and channel from float rounding (below).
#include <glad/gl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <numbers>
#include <vector>

#include "egl_test_context.hpp"
#include "terrain/shader_program.hpp"
#include "terrain/sky.hpp"
#include "terrain/sky_gl.hpp"

namespace {

constexpr double kEps = 0x1p-24;  // float's unit roundoff
constexpr int kWidth = 96, kHeight = 64;

struct View {
  const char* name;
  glm::dvec3 forward;
  double fov_deg;
};

// The bound on |GPU − reference| of channel i at unit d, whose direction the GPU has within
// the angle `dang` (direction_error). Then per Perez
// channel: its exponentials' arguments are rounded (relative 2ε|arg| each, plus 32ε for the
// dozen operations), cos θ and γ move by that angle (γ by 16ε more: sky.glsl takes it from the
// rounded cross and dot products, its Newton step cancelling atan's error), each through ∂ ln F;
// xyY → XYZ → RGB multiplies the relative errors by the conversion's |M||XYZ| over the result
// (cancellation in blue and red).
glm::dvec3 bound(const terrain::Sky& sky, const glm::dvec3& d, double dang) {
  const double c = std::max(d.z, terrain::Sky::kMinCosTheta);
  const double cg = std::clamp(glm::dot(d, sky.params().sun_direction), -1.0, 1.0);
  const double g = std::acos(cg), sg = std::sqrt(std::max(0.0, 1 - cg * cg));
  const double dg = dang + 16 * kEps;  // sky.glsl's angle from the rounded cross and dot
  double rel[3];
  for (int k = 0; k < 3; ++k) {
    const terrain::Perez& p = sky.perez(k);
    const double a = p.A * std::exp(p.B / c), e = p.C * std::exp(p.D * g);
    const double dlnc = std::abs(a * p.B / (c * c) / (1 + a));
    const double dlng = std::abs((e * p.D - 2 * p.E * cg * sg) / (1 + e + p.E * cg * cg));
    rel[k] =
        32 * kEps + 2 * kEps * (std::abs(p.B / c) + std::abs(p.D * g)) + dlnc * dang + dlng * dg;
  }
  const glm::dvec3 xyY = sky.sky_xyY(d);
  const double x = xyY.x, y = xyY.y, Y = xyY.z;
  const double X = x / y * Y, Z = (1 - x - y) / y * Y;
  const double rx = rel[0] + rel[1] + rel[2] + 4 * kEps;  // Y, x, y
  const double rz = (x * rel[1] + y * rel[2]) / (1 - x - y) + rel[2] + rel[0] + 4 * kEps;
  const double m[3][3] = {{3.2404542, 1.5371385, 0.4985314},
                          {0.9692660, 1.8760108, 0.0415560},
                          {0.0556434, 0.2040259, 1.0572252}};
  glm::dvec3 b;
  for (int i = 0; i < 3; ++i) {
    const double mx = m[i][0] * X, my = m[i][1] * Y, mz = m[i][2] * Z;
    b[i] = mx * rx + my * (rel[0] + 4 * kEps) + mz * rz + 4 * kEps * (mx + my + mz);
  }
  return b;
}

// The angle by which the GPU's direction may miss: the pixel's NDC rounded (ε each), the float
// matrix times it (a 4-term sum: 4ε Σ|M_ij v_j| per component), the division by w and the
// normalisation (4ε).
double direction_error(const glm::dmat4& m, const glm::dvec4& v) {
  double err[4] = {0, 0, 0, 0}, val[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      val[i] += m[j][i] * v[j];
      err[i] += std::abs(m[j][i] * v[j]) * (j < 2 ? 5 : 4) * kEps;
    }
  const double len = std::sqrt(val[0] * val[0] + val[1] * val[1] + val[2] * val[2]);
  return std::sqrt(err[0] * err[0] + err[1] * err[1] + err[2] * err[2]) / len +
         err[3] / std::abs(val[3]) + 4 * kEps;
}

TEST(SkyGl, FragmentShaderMatchesTheReference) {
  terrain_test::EglContext context;
  const GladGLContext& gl = context.gl();
  terrain::SkyParams params;
  params.turbidity = 3;
  params.sun_direction = glm::normalize(glm::dvec3(0.3, 0.8, 0.5));
  const terrain::Sky sky(params);
  terrain::SkyPass pass(gl);
  pass.set_sky(sky);

  GLuint texture = 0, fbo = 0;
  gl.GenTextures(1, &texture);
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, kWidth, kHeight, 0, GL_RGBA, GL_FLOAT, nullptr);
  gl.GenFramebuffers(1, &fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  ASSERT_EQ(gl.CheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
  const int viewport[4] = {0, 0, kWidth, kHeight};
  gl.Viewport(0, 0, kWidth, kHeight);

  const View views[] = {{"wide, the sun and horizon", {0.2, 1, 0.05}, 120},
                        {"narrow, over the disc", params.sun_direction, 1.2}};
  for (const View& v : views) {
    const glm::dmat4 proj =
        glm::perspective(v.fov_deg * std::numbers::pi / 180, double(kWidth) / kHeight, 1.0, 1e5);
    const glm::dmat4 view = glm::lookAt(glm::dvec3(0), glm::normalize(v.forward), {0, 0, 1});
    // What the shader gets is the float matrix: the reference uses the same one.
    const glm::dmat4 inverse = glm::dmat4(glm::mat4(glm::inverse(proj * view)));
    pass.draw(inverse, viewport);
    std::vector<float> pixels(size_t{kWidth} * kHeight * 4);
    gl.ReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_FLOAT, pixels.data());
    ASSERT_EQ(gl.GetError(), GLenum(GL_NO_ERROR));
    double worst = 0;
    int disc = 0, compared = 0;
    for (int j = 0; j < kHeight; ++j)
      for (int i = 0; i < kWidth; ++i) {
        const glm::dvec4 ndc(2 * (i + 0.5) / kWidth - 1, 2 * (j + 0.5) / kHeight - 1, -1, 1);
        const glm::dvec4 p = inverse * ndc;
        const glm::dvec3 d = glm::normalize(glm::dvec3(p) / p.w);
        const double edge =
            glm::dot(d, params.sun_direction) - std::cos(terrain::kSunAngularRadius);
        if (std::abs(edge) < 64 * kEps) continue;  // on the disc's rim either answer is right
        const glm::dvec3 want = sky.radiance(d);
        glm::dvec3 b = bound(sky, d, direction_error(inverse, ndc));
        if (edge > 0) {
          b += 2 * kEps * sky.sun_radiance();
          ++disc;
        }
        const float* got = &pixels[(size_t(j) * kWidth + i) * 4];
        for (int c = 0; c < 3; ++c) {
          const double ratio = std::abs(got[c] - want[c]) / b[c];
          worst = std::max(worst, ratio);
          ASSERT_LE(ratio, 1) << v.name << ": pixel " << i << "," << j << " channel " << c
                              << " GPU " << got[c] << " reference " << want[c] << " bound " << b[c];
        }
        ++compared;
      }
    std::printf("%s: %d pixels (%d on the disc), largest error / bound %.3f\n", v.name, compared,
                disc, worst);
    EXPECT_GT(compared, kWidth * kHeight * 9 / 10);
    if (v.fov_deg < 2) {
      EXPECT_GT(disc, 100);
    }
  }
  gl.DeleteFramebuffers(1, &fbo);
  gl.DeleteTextures(1, &texture);
}

TEST(SkyGl, EveryTerrainShaderIsEmbedded) {
  for (const char* name : {"sky.glsl", "sky.vert", "sky.frag"})
    EXPECT_FALSE(terrain::shader_source(name).empty()) << name;
  terrain_test::EglContext context;
  EXPECT_THROW(terrain::build_program(context.gl(), "sky.vert", "missing.frag"),
               terrain::ShaderError);
}

}  // namespace
