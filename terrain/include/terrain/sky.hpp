// The renderer's light: Preetham, Shirley & Smits 1999's analytic daylight sky ("A practical
// analytic model for daylight", SIGGRAPH 99), the sun disc at its radiance through the
// atmosphere, the illuminance they give a surface of any normal, and aerial perspective.
// Double precision: the reference the GLSL (shaders/terrain/sky.glsl) is tested against.
//
// Units: linear Rec. 709 / sRGB-primaries RGB scaled so that luminance
// Y = 0.2126729 R + 0.7151522 G + 0.0721750 B (sRGB's Y row) is in cd/m² (radiance) or lux
// (illuminance). A diffuse surface of albedo ρ under illuminance E has luminance ρ E / π.
//
// World frame: z up (the zenith), directions are unit vectors; the sun's direction points from
// the ground towards the sun.
#pragma once

#include <array>
#include <glm/vec3.hpp>

namespace terrain {

struct SkyParams {
  double turbidity = 3;  // Preetham's fit holds for 2..10 (1.7 is the clearest he tabulates)
  glm::dvec3 sun_direction{0, 0.70710678118654752, 0.70710678118654752};
  double ground_albedo = 0.2;  // the ground below the horizon, for the irradiance of slopes
  // Metres above sea level of the world's z = 0 (a data set's height zero), where aerial
  // perspective's air has its sea-level density.
  double altitude = 0;
};

// F(θ, γ) = (1 + A e^{B / cos θ}) (1 + C e^{D γ} + E cos² γ): θ the view's zenith angle, γ its
// angle to the sun.
struct Perez {
  double A, B, C, D, E;
  double operator()(double cos_theta, double gamma) const;
};

// The sun's angular radius (0.2666°, the mean apparent radius) and solid angle π r² (6.80e-5 sr).
inline constexpr double kSunAngularRadius = 4.6531e-3;
// The solar illuminance at normal incidence outside the atmosphere, lux (133.8 klx: Darula,
// Kittler & Gueymard 2005's solar luminous constant).
inline constexpr double kSolarIlluminanceConstant = 133800;
// Per RGB channel the wavelength its extinction is evaluated at, µm.
inline constexpr std::array<double, 3> kChannelWavelengths{0.610, 0.550, 0.465};

class Sky {
 public:
  // Throws std::invalid_argument for a turbidity outside [1.7, 10] or a sun direction that is
  // not a unit vector.
  explicit Sky(const SkyParams& params);
  const SkyParams& params() const { return params_; }

  // Preetham's distribution coefficients of Y, x and y (Appendix A.2), and his zenith values:
  // Y_z in cd/m² (his kcd/m² × 1000), x_z and y_z chromaticity; θ_s clamped to 90°.
  const Perez& perez(int channel) const { return perez_[channel]; }  // 0 Y, 1 x, 2 y
  double zenith_luminance() const { return zenith_[0]; }
  double zenith_x() const { return zenith_[1]; }
  double zenith_y() const { return zenith_[2]; }
  double sun_zenith_angle() const { return theta_s_; }

  // The sky alone (no disc) towards `direction`, as xyY (Y in cd/m²) and as RGB. Below the
  // horizon the horizon's value at that azimuth (cos θ clamped to kMinCosTheta).
  glm::dvec3 sky_xyY(const glm::dvec3& direction) const;
  glm::dvec3 sky_radiance(const glm::dvec3& direction) const;
  // The sun disc's RGB radiance (uniform over the disc; zero once the sun is below the horizon)
  // and its luminance, cd/m².
  const glm::dvec3& sun_radiance() const { return sun_rgb_; }
  double sun_luminance() const;
  // sky_radiance plus the disc where `direction` is within kSunAngularRadius of the sun.
  glm::dvec3 radiance(const glm::dvec3& direction) const;

  // Illuminance (lux, RGB as above) on a surface of unit normal n: the sun's direct beam
  // L_sun Ω cos i, and the sky's ∫ L max(0, n·ω) dω over the upper hemisphere (the disc
  // excluded) plus the ground below the horizon as a Lambertian reflector of ground_albedo lit
  // by the horizontal sun and sky. The sky term is a double-precision quadrature (slow: for
  // references and for building the SH below).
  glm::dvec3 sun_irradiance(const glm::dvec3& n) const;
  glm::dvec3 sky_irradiance(const glm::dvec3& n) const;
  // The same sky term from the 9 spherical-harmonic coefficients of the sky and ground radiance
  // (Ramamoorthi & Hanrahan 2001's irradiance environment map), what the GPU evaluates.
  const std::array<glm::dvec3, 9>& irradiance_sh() const { return sh_; }
  glm::dvec3 sky_irradiance_sh(const glm::dvec3& n) const;

  // Aerial perspective: radiance `surface` seen from a camera at `camera_height` metres (the
  // world's z; params().altitude above sea level more) through `distance` metres of air towards
  // unit `direction`: L T + L_horizon (1 − T), the in-scattered light the sky's own radiance at the
  // horizon in that azimuth. T per channel is exp(−τ), τ the optical depth of Rayleigh and
  // turbidity's aerosol extinction (Preetham's zenith τ over scale heights of 8 km and 1.2 km:
  // sea-level β = τ / H) with densities falling as exp(−h / H), integrated along the straight ray
  // from the camera's height to the point's: τ = Σ β d e^{−h0/H} (1 − e^{−x}) / x, x = d ·
  // direction.z / H (→ 1 as x → 0, the horizontal ray).
  glm::dvec3 extinction() const { return beta_rayleigh_ + beta_aerosol_; }  // per metre, sea level
  const glm::dvec3& rayleigh_extinction() const { return beta_rayleigh_; }
  const glm::dvec3& aerosol_extinction() const { return beta_aerosol_; }
  glm::dvec3 transmittance(double camera_height, double distance,
                           const glm::dvec3& direction) const;
  glm::dvec3 aerial_perspective(const glm::dvec3& surface, double camera_height, double distance,
                                const glm::dvec3& direction) const;
  static constexpr double kRayleighScaleHeight = 8000, kAerosolScaleHeight = 1200;  // metres

  static constexpr double kMinCosTheta = 1e-3;

 private:
  glm::dvec3 sky_irradiance_upper(const glm::dvec3& n) const;  // the sky's part alone
  SkyParams params_;
  double theta_s_ = 0;
  Perez perez_[3];
  double zenith_[3];
  double denominators_[3];  // F(0, θ_s) per channel
  glm::dvec3 sun_rgb_{0};
  glm::dvec3 beta_rayleigh_{0}, beta_aerosol_{0};  // sea level, per metre
  std::array<glm::dvec3, 9> sh_{};
};

// Rec. 709 RGB of CIE xyY (Y kept as the luminance), and luminance of RGB.
glm::dvec3 rgb_of_xyY(const glm::dvec3& xyY);
double luminance_of(const glm::dvec3& rgb);
// Optical depth of air along a path at zenith angle z (Kasten & Young 1989's air mass).
double air_mass(double zenith_angle);

}  // namespace terrain
