#include "terrain/sky.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <numbers>
#include <stdexcept>
#include <string>

namespace terrain {

namespace {

constexpr double kPi = std::numbers::pi;

// Preetham 1999, Appendix A.2: the zenith chromaticities as T² (·), T (·), 1 (·) rows of
// θ_s³, θ_s², θ_s, 1.
constexpr double kZenithX[3][4] = {{0.00166, -0.00375, 0.00209, 0},
                                   {-0.02903, 0.06377, -0.03202, 0.00394},
                                   {0.11693, -0.21196, 0.06052, 0.25886}};
constexpr double kZenithY[3][4] = {{0.00275, -0.00610, 0.00317, 0},
                                   {-0.04214, 0.08970, -0.04153, 0.00516},
                                   {0.15346, -0.26756, 0.06670, 0.26688}};

double zenith_chromaticity(const double (&m)[3][4], double t, double theta_s) {
  const double th[4] = {theta_s * theta_s * theta_s, theta_s * theta_s, theta_s, 1};
  double row[3] = {0, 0, 0};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) row[r] += m[r][c] * th[c];
  return t * t * row[0] + t * row[1] + row[2];
}

// Extinction optical depths at zenith, Preetham's Appendix A.3 forms: Rayleigh
// 0.008735 λ^-4.08, and Ångström's aerosol β λ^-α with α = 1.3, β = 0.04608 T − 0.04586.
double rayleigh_depth(double lambda_um) {
  return 0.008735 * std::pow(lambda_um, -4.08);
}
double aerosol_depth(double lambda_um, double turbidity) {
  return (0.04608 * turbidity - 0.04586) * std::pow(lambda_um, -1.3);
}

// The real spherical harmonics of bands 0..2 at unit n.
std::array<double, 9> sh_basis(const glm::dvec3& n) {
  return {0.282094791773878,
          0.488602511902920 * n.y,
          0.488602511902920 * n.z,
          0.488602511902920 * n.x,
          1.092548430592079 * n.x * n.y,
          1.092548430592079 * n.y * n.z,
          0.315391565252520 * (3 * n.z * n.z - 1),
          1.092548430592079 * n.x * n.z,
          0.546274215296040 * (n.x * n.x - n.y * n.y)};
}

// Midpoint quadrature over the upper hemisphere in (θ, φ): f(ω) dω.
constexpr int kThetaSteps = 256, kPhiSteps = 512;
void upper_hemisphere(const std::function<void(const glm::dvec3&, double)>& f) {
  const double dt = 0.5 * kPi / kThetaSteps, dp = 2 * kPi / kPhiSteps;
  for (int i = 0; i < kThetaSteps; ++i) {
    const double t = (i + 0.5) * dt, st = std::sin(t), ct = std::cos(t);
    for (int j = 0; j < kPhiSteps; ++j) {
      const double p = (j + 0.5) * dp;
      f({st * std::cos(p), st * std::sin(p), ct}, st * dt * dp);
    }
  }
}

}  // namespace

double Perez::operator()(double cos_theta, double gamma) const {
  const double cg = std::cos(gamma);
  return (1 + A * std::exp(B / cos_theta)) * (1 + C * std::exp(D * gamma) + E * cg * cg);
}

glm::dvec3 rgb_of_xyY(const glm::dvec3& c) {
  const double X = c.x / c.y * c.z, Y = c.z, Z = (1 - c.x - c.y) / c.y * c.z;
  // XYZ to linear sRGB (IEC 61966-2-1, D65).
  return {3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z,
          -0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z,
          0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z};
}

double luminance_of(const glm::dvec3& rgb) {
  return 0.2126729 * rgb.r + 0.7151522 * rgb.g + 0.0721750 * rgb.b;  // Y's row of RGB → XYZ
}

double air_mass(double zenith_angle) {
  const double z = std::min(zenith_angle, kPi / 2);
  return 1 / (std::cos(z) + 0.50572 * std::pow(96.07995 - z * 180 / kPi, -1.6364));
}

Sky::Sky(const SkyParams& params) : params_(params) {
  const double t = params.turbidity;
  if (!(t >= 1.7 && t <= 10))
    throw std::invalid_argument("turbidity " + std::to_string(t) +
                                " is outside Preetham's fit (1.7 .. 10)");
  const glm::dvec3 s = params.sun_direction;
  if (!(std::abs(glm::length(s) - 1) < 1e-6))
    throw std::invalid_argument("the sun direction is not a unit vector");
  if (!(params.ground_albedo >= 0 && params.ground_albedo <= 1))
    throw std::invalid_argument("the ground albedo must be in [0, 1]");
  if (!std::isfinite(params.altitude)) throw std::invalid_argument("the altitude is not finite");
  theta_s_ = std::acos(std::clamp(s.z, 0.0, 1.0));  // the sky model stops at the horizon

  perez_[0] = {0.1787 * t - 1.4630, -0.3554 * t + 0.4275, -0.0227 * t + 5.3251, 0.1206 * t - 2.5771,
               -0.0670 * t + 0.3703};
  perez_[1] = {-0.0193 * t - 0.2592, -0.0665 * t + 0.0008, -0.0004 * t + 0.2125,
               -0.0641 * t - 0.8989, -0.0033 * t + 0.0452};
  perez_[2] = {-0.0167 * t - 0.2608, -0.0950 * t + 0.0092, -0.0079 * t + 0.2102,
               -0.0441 * t - 1.6537, -0.0109 * t + 0.0529};
  const double chi = (4.0 / 9 - t / 120) * (kPi - 2 * theta_s_);
  zenith_[0] = 1000 * ((4.0453 * t - 4.9710) * std::tan(chi) - 0.2155 * t + 2.4192);
  zenith_[1] = zenith_chromaticity(kZenithX, t, theta_s_);
  zenith_[2] = zenith_chromaticity(kZenithY, t, theta_s_);
  for (int c = 0; c < 3; ++c) denominators_[c] = perez_[c](1, theta_s_);

  const double elevation = std::asin(std::clamp(s.z, -1.0, 1.0));
  const double m = air_mass(kPi / 2 - std::max(elevation, 0.0));
  const double l0 = kSolarIlluminanceConstant / (kPi * kSunAngularRadius * kSunAngularRadius);
  for (int c = 0; c < 3; ++c) {
    const double lambda = kChannelWavelengths[c];
    const double tau_r = rayleigh_depth(lambda), tau_a = aerosol_depth(lambda, t);
    // The extraterrestrial sun taken as white (RGB 1, 1, 1 of luminance 1) times L0.
    sun_rgb_[c] = elevation > -kSunAngularRadius ? l0 * std::exp(-m * (tau_r + tau_a)) : 0;
    beta_rayleigh_[c] = tau_r / kRayleighScaleHeight;
    beta_aerosol_[c] = tau_a / kAerosolScaleHeight;
  }

  // The sky and ground radiance's SH, premultiplied by the clamped-cosine kernel's bands
  // (π, 2π/3, π/4) so that E(n) = Σ sh_i Y_i(n).
  const glm::dvec3 ground =
      params.ground_albedo / kPi * (sun_irradiance({0, 0, 1}) + sky_irradiance_upper({0, 0, 1}));
  std::array<glm::dvec3, 9> lm{};
  upper_hemisphere([&](const glm::dvec3& w, double dw) {
    const glm::dvec3 up = sky_radiance(w);
    const auto yu = sh_basis(w), yd = sh_basis({w.x, w.y, -w.z});
    for (int i = 0; i < 9; ++i) lm[i] += (up * yu[i] + ground * yd[i]) * dw;
  });
  const double band[9] = {kPi,     2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4,
                          kPi / 4, kPi / 4,     kPi / 4,     kPi / 4};
  for (int i = 0; i < 9; ++i) sh_[i] = band[i] * lm[i];
}

glm::dvec3 Sky::sky_xyY(const glm::dvec3& d) const {
  const double cos_theta = std::max(d.z, kMinCosTheta);
  const double gamma = std::acos(std::clamp(glm::dot(d, params_.sun_direction), -1.0, 1.0));
  glm::dvec3 out;
  for (int c = 0; c < 3; ++c) out[c] = zenith_[c] * perez_[c](cos_theta, gamma) / denominators_[c];
  return {out[1], out[2], out[0]};
}

glm::dvec3 Sky::sky_radiance(const glm::dvec3& d) const {
  return rgb_of_xyY(sky_xyY(d));
}

double Sky::sun_luminance() const {
  return luminance_of(sun_rgb_);
}

glm::dvec3 Sky::radiance(const glm::dvec3& d) const {
  glm::dvec3 l = sky_radiance(d);
  if (glm::dot(d, params_.sun_direction) >= std::cos(kSunAngularRadius)) l += sun_rgb_;
  return l;
}

glm::dvec3 Sky::sun_irradiance(const glm::dvec3& n) const {
  const double c = glm::dot(n, params_.sun_direction);
  return sun_rgb_ * (kPi * kSunAngularRadius * kSunAngularRadius) * std::max(c, 0.0);
}

glm::dvec3 Sky::sky_irradiance_upper(const glm::dvec3& n) const {
  glm::dvec3 e(0);
  upper_hemisphere([&](const glm::dvec3& w, double dw) {
    const double c = glm::dot(n, w);
    if (c > 0) e += sky_radiance(w) * (c * dw);
  });
  return e;
}

glm::dvec3 Sky::sky_irradiance(const glm::dvec3& n) const {
  const glm::dvec3 ground =
      params_.ground_albedo / kPi * (sun_irradiance({0, 0, 1}) + sky_irradiance_upper({0, 0, 1}));
  // ∫ over the lower hemisphere of max(0, n·ω) dω = π (1 − n_z) / 2.
  return sky_irradiance_upper(n) + ground * (kPi * (1 - n.z) / 2);
}

glm::dvec3 Sky::sky_irradiance_sh(const glm::dvec3& n) const {
  const auto y = sh_basis(n);
  glm::dvec3 e(0);
  for (int i = 0; i < 9; ++i) e += sh_[i] * y[i];
  return e;
}

namespace {

// ∫₀¹ e^{−x s} ds = (1 − e^{−x}) / x, and 1 at x = 0 (a horizontal ray).
double mean_density(double x) {
  return x == 0 ? 1 : -std::expm1(-x) / x;
}

}  // namespace

glm::dvec3 Sky::transmittance(double camera_height, double distance, const glm::dvec3& d) const {
  const double rise = distance * d.z, h0 = camera_height + params_.altitude;
  const double rayleigh =
      distance * std::exp(-h0 / kRayleighScaleHeight) * mean_density(rise / kRayleighScaleHeight);
  const double aerosol =
      distance * std::exp(-h0 / kAerosolScaleHeight) * mean_density(rise / kAerosolScaleHeight);
  glm::dvec3 t;
  for (int c = 0; c < 3; ++c)
    t[c] = std::exp(-(beta_rayleigh_[c] * rayleigh + beta_aerosol_[c] * aerosol));
  return t;
}

glm::dvec3 Sky::aerial_perspective(const glm::dvec3& surface, double camera_height, double distance,
                                   const glm::dvec3& d) const {
  const double h = std::hypot(d.x, d.y);
  const glm::dvec3 horizon = h > 0 ? glm::dvec3(d.x / h, d.y / h, 0) : d;
  const glm::dvec3 in = sky_radiance(horizon);
  const glm::dvec3 tr = transmittance(camera_height, distance, d);
  return surface * tr + in * (1.0 - tr);
}

}  // namespace terrain
