// The sky's double-precision model against values worked out from Preetham et al. 1999's
// formulas apart from the code (python, by hand: the numbers are in the comments), its
// integrals against an independent quadrature, and its physical anchors.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

#include "terrain/sky.hpp"

namespace {

using terrain::Sky;
using terrain::SkyParams;
constexpr double kPi = std::numbers::pi;

glm::dvec3 toward(double zenith_deg, double azimuth_deg) {  // azimuth from +y towards +x
  const double t = zenith_deg * kPi / 180, p = azimuth_deg * kPi / 180;
  return {std::sin(t) * std::sin(p), std::sin(t) * std::cos(p), std::cos(t)};
}

Sky sky_t2_45() {
  SkyParams p;
  p.turbidity = 2;
  p.sun_direction = toward(45, 0);
  return Sky(p);
}

// T = 2, θ_s = 45°: χ = (4/9 − 2/120)(π − π/2) = 0.671952 rad, tan χ = 0.795408;
// Y_z = (4.0453·2 − 4.9710)·0.795408 − 0.2155·2 + 2.4192 = 4.469642 kcd/m²; the chromaticity
// polynomials give x_z = 0.2409519, y_z = 0.2437221.
TEST(Sky, ZenithValuesArePreethamsFormulas) {
  const Sky sky = sky_t2_45();
  EXPECT_NEAR(sky.zenith_luminance(), 4469.641886, 1e-5);
  EXPECT_NEAR(sky.zenith_x(), 0.2409519038, 1e-9);
  EXPECT_NEAR(sky.zenith_y(), 0.2437221188, 1e-9);
  // The distribution is normalised to the zenith: Y(zenith) = Y_z, x and y likewise.
  const glm::dvec3 z = sky.sky_xyY({0, 0, 1});
  EXPECT_NEAR(z.z / sky.zenith_luminance(), 1, 1e-14);
  EXPECT_NEAR(z.x, sky.zenith_x(), 1e-15);
  EXPECT_NEAR(z.y, sky.zenith_y(), 1e-15);
}

// Y = Y_z F(θ, γ) / F(0, θ_s), F = (1 + A e^{B/cos θ})(1 + C e^{Dγ} + E cos²γ) with T = 2's
// A..E = −1.1056, −0.2833, 5.2797, −2.3359, 0.2363: at (θ, γ) = (60°, 15°) 20752.38 cd/m²,
// (60°, 105°) 5531.836, (85°, 45°) 25593.27.
TEST(Sky, DistributionIsPerezsFunction) {
  const Sky sky = sky_t2_45();
  EXPECT_NEAR(sky.sky_xyY(toward(60, 0)).z, 20752.38284, 1e-4);    // γ = 15°
  EXPECT_NEAR(sky.sky_xyY(toward(60, 180)).z, 5531.836158, 1e-4);  // γ = 105°
  // θ = 85°, γ = 45°: azimuth φ with cos γ = cos 85 cos 45 + sin 85 sin 45 cos φ.
  const double c = (std::cos(kPi / 4) - std::cos(85 * kPi / 180) * std::cos(kPi / 4)) /
                   (std::sin(85 * kPi / 180) * std::sin(kPi / 4));
  EXPECT_NEAR(sky.sky_xyY(toward(85, std::acos(c) * 180 / kPi)).z, 25593.26895, 1e-3);
  // Symmetric about the sun's vertical plane; the luminance of RGB is Y.
  const glm::dvec3 a = sky.sky_radiance(toward(70, 40)), b = sky.sky_radiance(toward(70, -40));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], 1e-9 * a[i]);
  EXPECT_NEAR(terrain::luminance_of(a) / sky.sky_xyY(toward(70, 40)).z, 1, 1e-6);
}

// The sun at the zenith, T = 2: L0 = 133800 lx / (π (4.6531e-3)²) = 1.967077e9 cd/m², air mass
// 0.99971, optical depths 0.008735 λ^-4.08 + 0.04630 λ^-1.3 at 0.610 / 0.550 / 0.465 µm, the
// channels' transmittances weighted by 0.2126729 / 0.7151522 / 0.0721750: 1.612313e9 cd/m².
TEST(Sky, SunDiscIsItsRadianceThroughTheAtmosphere) {
  SkyParams p;
  p.turbidity = 2;
  p.sun_direction = {0, 0, 1};
  const Sky sky(p);
  EXPECT_NEAR(sky.sun_luminance(), 1.612312921e9, 10);
  EXPECT_NEAR(terrain::air_mass(0), 0.99971, 1e-5);
  EXPECT_NEAR(terrain::air_mass(kPi / 3), 1.9942, 1e-3);  // Kasten & Young's table: 1.994 at 60°
  // Inside the disc the radiance is sky + sun; just outside it, sky alone.
  const glm::dvec3 in = toward(0.9 * terrain::kSunAngularRadius * 180 / kPi, 0);
  const glm::dvec3 out = toward(1.1 * terrain::kSunAngularRadius * 180 / kPi, 0);
  EXPECT_NEAR(terrain::luminance_of(sky.radiance(in) - sky.sky_radiance(in)), sky.sun_luminance(),
              1);
  EXPECT_EQ(sky.radiance(out), sky.sky_radiance(out));
  // Lower suns are dimmer and redder; a sun below the horizon is dark.
  p.sun_direction = toward(80, 0);
  const Sky low(p);
  EXPECT_LT(low.sun_luminance(), 0.5 * sky.sun_luminance());
  EXPECT_GT(low.sun_radiance().r / low.sun_radiance().b,
            sky.sun_radiance().r / sky.sun_radiance().b);
  p.sun_direction = toward(95, 0);
  EXPECT_EQ(Sky(p).sun_luminance(), 0);
}

// The irradiance against a quadrature written here (midpoint in cos θ and φ, 400 × 800): the
// sky over the upper hemisphere plus the ground, a Lambertian of albedo ρ lit by the horizontal
// E, as ρE/π radiance over the lower one. The two quadrature rules differ by O(h²) ≈ 1e-5
// relative; the bound is 1e-4.
TEST(Sky, IrradianceIsTheCosineWeightedIntegral) {
  const Sky sky = sky_t2_45();
  auto upper = [&](const glm::dvec3& n) {
    glm::dvec3 e(0);
    const int nt = 400, np = 800;
    for (int i = 0; i < nt; ++i) {
      const double ct = (i + 0.5) / nt, st = std::sqrt(1 - ct * ct);
      for (int j = 0; j < np; ++j) {
        const double ph = 2 * kPi * (j + 0.5) / np;
        const glm::dvec3 w(st * std::cos(ph), st * std::sin(ph), ct);
        e += sky.sky_radiance(w) * std::max(0.0, glm::dot(n, w)) * (2 * kPi / (double(nt) * np));
      }
    }
    return e;
  };
  const glm::dvec3 up(0, 0, 1);
  const glm::dvec3 ground = 0.2 / kPi * (upper(up) + sky.sun_irradiance(up));
  for (const glm::dvec3& n : {up, glm::normalize(glm::dvec3(0, -1, 1)), glm::dvec3(1, 0, 0),
                              glm::normalize(glm::dvec3(0.3, 0.4, -1))}) {
    glm::dvec3 lower(0);  // ∫ over the lower hemisphere of max(0, n·ω) dω, by the same rule
    {
      const int nt = 400, np = 800;
      for (int i = 0; i < nt; ++i) {
        const double ct = -(i + 0.5) / nt, st = std::sqrt(1 - ct * ct);
        for (int j = 0; j < np; ++j) {
          const double ph = 2 * kPi * (j + 0.5) / np;
          lower +=
              glm::dvec3(std::max(0.0, glm::dot(n, {st * std::cos(ph), st * std::sin(ph), ct})) *
                         (2 * kPi / (double(nt) * np)));
        }
      }
    }
    const glm::dvec3 want = upper(n) + ground * lower;
    const glm::dvec3 got = sky.sky_irradiance(n);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got[c] / want[c], 1, 1e-4) << "normal " << n.x << "," << n.y << "," << n.z;
  }
  // The sun's beam: L Ω cos i; horizontal at θ_s = 45°: 1.6e9-class L × 6.8e-5 sr × 0.7071.
  const double omega = kPi * terrain::kSunAngularRadius * terrain::kSunAngularRadius;
  EXPECT_NEAR(terrain::luminance_of(sky.sun_irradiance(up)),
              sky.sun_luminance() * omega * std::sqrt(0.5), 1e-6);
  EXPECT_EQ(terrain::luminance_of(sky.sun_irradiance({0, -1, 0})), 0);
}

// The GPU's SH irradiance against the quadrature over a sphere of normals: order-2 SH of the
// clamped cosine leave at most a few per cent (Ramamoorthi & Hanrahan 2001 find under 3 % on
// average for their maps); the bound here is 3 %, 1.3 × the largest error measured (2.27 %).
TEST(Sky, ShIrradianceIsCloseToTheIntegral) {
  const Sky sky = sky_t2_45();
  double worst = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 8; ++j) {
      const glm::dvec3 n = toward(15 + 30 * i, 45 * j);
      const glm::dvec3 a = sky.sky_irradiance(n), b = sky.sky_irradiance_sh(n);
      worst = std::max(worst, std::abs(terrain::luminance_of(b) / terrain::luminance_of(a) - 1));
    }
  std::printf("SH irradiance, largest relative luminance error over 48 normals: %.4f\n", worst);
  EXPECT_LT(worst, 0.03);
}

// The anchors of the issue: the sun disc against a slope in shadow lit by the sky alone
// (albedo 0.2, facing away from the sun at 30°): about 10^5 or more; and a clear sky's
// horizontal diffuse illuminance with the sun at 45° in the 10–25 klx of measured clear skies.
TEST(Sky, SunIsOrdersOfMagnitudeAboveAShadowedSlope) {
  const Sky sky = sky_t2_45();
  const glm::dvec3 slope = toward(30, 180);
  const double shadowed = 0.2 / kPi * terrain::luminance_of(sky.sky_irradiance(slope));
  const double ratio = sky.sun_luminance() / shadowed;
  const double diffuse = terrain::luminance_of(sky.sky_irradiance({0, 0, 1}));
  std::printf(
      "sun %.4g cd/m2, shadowed slope %.4g cd/m2, ratio %.3g; horizontal sky %.4g lx, sun %.4g "
      "lx\n",
      sky.sun_luminance(), shadowed, ratio, diffuse,
      terrain::luminance_of(sky.sun_irradiance({0, 0, 1})));
  EXPECT_GT(ratio, 1e5);
  EXPECT_LT(ratio, 1e8);
  EXPECT_GT(diffuse, 5e3);
  EXPECT_LT(diffuse, 4e4);
}

// T = 2 at 0.55 µm: β = 0.008735·0.55^-4.08/8000 + 0.04630·0.55^-1.3/1200 = 9.644893e-5 /m at
// sea level; along 5 km at sea level (the horizontal ray: camera and point at one height)
// 0.6173960 of the surface's light remains.
TEST(Sky, AerialPerspectiveBlendsTowardsTheHorizon) {
  const Sky sky = sky_t2_45();
  EXPECT_NEAR(sky.extinction().g, 9.644892606e-05, 1e-14);
  const glm::dvec3 level = glm::normalize(glm::dvec3(0.2, 0.9, 0));
  const glm::dvec3 horizon = sky.sky_radiance(level);
  const glm::dvec3 surface(100, 200, 300);
  EXPECT_EQ(sky.aerial_perspective(surface, 0, 0, level), surface);
  const glm::dvec3 far = sky.aerial_perspective(surface, 0, 5000, level);
  EXPECT_NEAR(far.g, 200 * 0.6173960095 + horizon.g * (1 - 0.6173960095), 1e-6 * far.g);
  const glm::dvec3 very = sky.aerial_perspective(surface, 0, 1e7, level);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(very[c], horizon[c], 1e-9 * horizon[c]);
}

// The optical depth along a sloping ray by Simpson's rule over the two densities
// β e^{−h(s)/H} (2000 intervals: its error, about d⁵ β / (180 n⁴ H⁴), below 10⁻¹⁴ in T on these
// rays), against the closed form: upwards, downwards, horizontal at altitude, a ray a hair off
// horizontal (the closed form's limit, where (1 − e^{−x})/x would divide by zero), below sea
// level.
TEST(Sky, AerialPerspectiveThinsWithHeight) {
  const Sky sky = sky_t2_45();
  auto depth_by_quadrature = [&](double h0, double d, const glm::dvec3& dir, int c) {
    const int n = 2000;
    auto beta = [&](double s) {
      const double h = h0 + s * dir.z;
      return sky.rayleigh_extinction()[c] * std::exp(-h / Sky::kRayleighScaleHeight) +
             sky.aerosol_extinction()[c] * std::exp(-h / Sky::kAerosolScaleHeight);
    };
    double sum = beta(0) + beta(d);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * beta(d * i / n);
    return sum * d / (3 * n);
  };
  struct Ray {
    double h0, d;
    glm::dvec3 dir;
  };
  for (const Ray& r : {Ray{0, 8000, glm::normalize(glm::dvec3(0.3, 0.8, 0.2))},
                       Ray{3000, 9000, glm::normalize(glm::dvec3(-0.5, 0.4, -0.3))},
                       Ray{1500, 20000, glm::dvec3(0.6, 0.8, 0)},
                       Ray{1500, 20000, glm::normalize(glm::dvec3(0.6, 0.8, 1e-12))},
                       Ray{-200, 3000, glm::normalize(glm::dvec3(0, 1, -0.05))}}) {
    const glm::dvec3 t = sky.transmittance(r.h0, r.d, r.dir);
    for (int c = 0; c < 3; ++c) {
      const double want = std::exp(-depth_by_quadrature(r.h0, r.d, r.dir, c));
      EXPECT_NEAR(t[c], want, 1e-13) << "from " << r.h0 << " m, channel " << c;
    }
  }
  // Higher air is thinner: the same 10 km horizontal view keeps more light at 3 km than at sea
  // level, by e^{−d β_a (1 − e^{−3000/1200})} and the Rayleigh factor.
  const glm::dvec3 level(0, 1, 0);
  const double low = sky.transmittance(0, 10000, level).b,
               high = sky.transmittance(3000, 10000, level).b;
  const double ratio = std::exp(10000 * (sky.rayleigh_extinction().b * -std::expm1(-3000 / 8000.0) +
                                         sky.aerosol_extinction().b * -std::expm1(-3000 / 1200.0)));
  EXPECT_NEAR(high / low, ratio, 1e-12 * ratio);
  EXPECT_GT(high, low);
  // The world's z = 0 placed 2 km above sea level: a camera at z = 1 km sees through the air
  // of 3 km.
  SkyParams p = sky.params();
  p.altitude = 2000;
  EXPECT_EQ(Sky(p).transmittance(1000, 10000, level), sky.transmittance(3000, 10000, level));
}

TEST(Sky, BadParametersAreRefused) {
  SkyParams p;
  p.turbidity = 1;
  EXPECT_THROW(Sky{p}, std::invalid_argument);
  p.turbidity = 3;
  p.sun_direction = {0, 1, 1};
  EXPECT_THROW(Sky{p}, std::invalid_argument);
  p.sun_direction = {0, 0, 1};
  p.ground_albedo = 2;
  EXPECT_THROW(Sky{p}, std::invalid_argument);
}

}  // namespace
