#include "fixed_function_lighting.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>

#include "programs/lit_sphere.h"

namespace shim_test {
namespace {

using Vec3 = std::array<double, 3>;

double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 normalised(const Vec3& v) {
  const double n = std::sqrt(dot(v, v));
  return {v[0] / n, v[1] / n, v[2] / n};
}

// c = e_cm + a_cm a_cs + sum_i [a_cm a_cli + (n.VP_i)+ d_cm d_cli + f_i (n.h_i)+^s s_cm s_cli]
// for directional lights (attenuation and spotlight factors 1) and no local viewer
// (h_i = VP_i + (0, 0, 1), normalised); f_i = 1 where n.VP_i > 0.
Vec3 lighting(const Vec3& n) {
  Vec3 c{};
  for (int k = 0; k < 3; ++k)
    c[k] = double{kMaterialEmission[k]} + double{kMaterialAmbient[k]} * kSceneAmbient[k];
  for (int i = 0; i < 2; ++i) {
    const Vec3 vp = normalised({kLightPosition[i][0], kLightPosition[i][1], kLightPosition[i][2]});
    const Vec3 h = normalised({vp[0], vp[1], vp[2] + 1.0});
    const double diffuse = std::max(0.0, dot(n, vp));
    const double specular = diffuse > 0 ? std::pow(std::max(0.0, dot(n, h)), kShininess) : 0.0;
    for (int k = 0; k < 3; ++k) {
      c[k] += double{kMaterialAmbient[k]} * kLightAmbient[i][k] +
              diffuse * kMaterialDiffuse[k] * kLightDiffuse[i][k] +
              specular * kMaterialSpecular[k] * kLightSpecular[i][k];
    }
  }
  return c;
}

}  // namespace

tonemap::Image lit_sphere_radiance() {
  tonemap::Image out(kLitSphereSize, kLitSphereSize, 3);
  const double centre = static_cast<int>(kLitSphereSize) / 2.0, r = kLitSphereRadius;
  for (int y = 0; y < kLitSphereSize; ++y) {  // GL's rows, bottom-up
    for (int x = 0; x < kLitSphereSize; ++x) {
      const double nx = (x + 0.5 - centre) / r, ny = (y + 0.5 - centre) / r;
      const double rr = nx * nx + ny * ny;
      if (rr >= 1.0) continue;
      const Vec3 c = lighting({nx, ny, std::sqrt(1.0 - rr)});
      for (int k = 0; k < 3; ++k) out.at(x, kLitSphereSize - 1 - y, k) = static_cast<float>(c[k]);
    }
  }
  return out;
}

void expect_unclamped_lighting(const tonemap::Image& got, int storage_bits,
                               const std::string& what) {
  ASSERT_EQ(got.width, kLitSphereSize) << what;
  ASSERT_EQ(got.height, kLitSphereSize) << what;
  const tonemap::Image want = lit_sphere_radiance();
  // One ulp of the storage's mantissa, 2^-bits relative: llvmpipe rounds towards zero when it
  // writes a float to an fp16 (or 8-bit) render target, which GL allows. Its single-precision
  // evaluation of the equation (a pow of exponent 20 among it) adds a few 1e-6.
  const double relative = std::ldexp(1.0, -storage_bits) + 2e-5;
  int over_one = 0, off = 0;
  double worst = 0;
  for (int y = 0; y < want.height; ++y) {
    for (int x = 0; x < want.width; ++x) {
      for (int k = 0; k < 3; ++k) {
        const double w = want.at(x, y, k), g = got.at(x, y, k);
        if (w > 1.0) ++over_one;
        const double error = std::abs(g - w) / std::max(w, 1e-3);
        worst = std::max(worst, error);
        if (error > relative && off++ < 5)
          ADD_FAILURE() << what << ": pixel " << x << "," << y << " channel " << k << " is " << g
                        << ", the lighting equation gives " << w;
      }
    }
  }
  std::cout << what << ": worst relative error " << worst << " (bound " << relative << ")\n";
  EXPECT_EQ(off, 0) << what << ": worst relative error " << worst;
  EXPECT_GT(over_one, 1000) << "the scene is meant to light far above 1";
}

void expect_clamped_lighting(const tonemap::Image& got) {
  ASSERT_EQ(got.width, kLitSphereSize);
  ASSERT_EQ(got.height, kLitSphereSize);
  const tonemap::Image want = lit_sphere_radiance();
  int saturated = 0, off = 0;
  for (int y = 0; y < want.height; ++y) {
    for (int x = 0; x < want.width; ++x) {
      for (int k = 0; k < 3; ++k) {
        const double w = std::min(1.0, double{want.at(x, y, k)}), g = got.at(x, y, k);
        if (w == 1.0 && g == 1.0f) ++saturated;
        if (std::abs(g - w) > 1.0 / 255 + 1e-5 && off++ < 5)  // rounded either way
          ADD_FAILURE() << "window pixel " << x << "," << y << " channel " << k << " is " << g
                        << ", the lighting clamped at 1 is " << w;
      }
    }
  }
  EXPECT_EQ(off, 0);
  EXPECT_GT(saturated, 1000) << "a real window clamps the lighting at 1";
}

}  // namespace shim_test
