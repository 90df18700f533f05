// The sky, sun and their light (terrain/render/sky.cpp is the double-precision twin; units and
// frames are in terrain/include/terrain/sky.hpp): what varies per pixel is evaluated here, what
// depends only on the turbidity and the sun comes in uniforms computed on the CPU in double.
// Channels of the Perez vectors are (Y, x, y).
uniform vec3 u_sky_A, u_sky_B, u_sky_C, u_sky_D, u_sky_E;
uniform vec3 u_sky_zenith_over_f0;  // (Y_z, x_z, y_z) / F(0, θ_s)
uniform vec3 u_sun_direction;       // unit, towards the sun, z up
uniform vec3 u_sun_radiance;        // the disc, RGB cd/m²
uniform vec3 u_sun_illuminance;     // u_sun_radiance × the disc's solid angle: lux at normal
uniform float u_sun_cos_radius;
uniform vec3 u_sky_sh[9];           // the sky and ground's irradiance SH (premultiplied)
uniform vec3 u_sky_rayleigh;        // sea-level extinction per metre, for aerial perspective
uniform vec3 u_sky_aerosol;
uniform vec2 u_sky_scale_heights;   // metres: Rayleigh, aerosol
uniform float u_sky_altitude;       // metres above sea level of the world's z = 0

const float kSkyMinCosTheta = 1e-3;

vec3 sky_rgb_of_xyY(vec3 c) {
  float X = c.x / c.y * c.z;
  float Z = (1.0 - c.x - c.y) / c.y * c.z;
  return vec3(3.2404542 * X - 1.5371385 * c.z - 0.4985314 * Z,
              -0.9692660 * X + 1.8760108 * c.z + 0.0415560 * Z,
              0.0556434 * X - 0.2040259 * c.z + 1.0572252 * Z);
}

// The angle between unit d and the sun. llvmpipe's acos is off by up to 1.6e-4 rad and its
// atan by 3.4e-6 (measured), its sin and cos by an ulp: atan2 of the cross and dot products
// (well-conditioned everywhere) and one Newton step on sin(γ0 − γ) = sin γ0 cos γ − cos γ0 sin γ
// leave the rounding of the products.
float sky_angle_to_sun(vec3 d, float cos_gamma) {
  float sin_gamma = length(cross(d, u_sun_direction));
  float g = atan(sin_gamma, cos_gamma);
  return g - (sin(g) * cos_gamma - cos(g) * sin_gamma);
}

// The sky alone (no disc) towards unit `d`, RGB cd/m²; below the horizon the horizon's value.
vec3 sky_radiance(vec3 d) {
  float cos_theta = max(d.z, kSkyMinCosTheta);
  float cos_gamma = clamp(dot(d, u_sun_direction), -1.0, 1.0);
  float gamma = sky_angle_to_sun(d, cos_gamma);
  vec3 f = (1.0 + u_sky_A * exp(u_sky_B / cos_theta)) *
           (1.0 + u_sky_C * exp(u_sky_D * gamma) + u_sky_E * (cos_gamma * cos_gamma));
  vec3 Yxy = u_sky_zenith_over_f0 * f;
  return sky_rgb_of_xyY(vec3(Yxy.y, Yxy.z, Yxy.x));
}

// With the sun disc.
vec3 sky_and_sun_radiance(vec3 d) {
  vec3 l = sky_radiance(d);
  if (dot(d, u_sun_direction) >= u_sun_cos_radius) l += u_sun_radiance;
  return l;
}

// Illuminance (lux, RGB) on a surface of unit normal n from the sky and the ground's light.
vec3 sky_irradiance(vec3 n) {
  return u_sky_sh[0] * 0.282094791773878 + u_sky_sh[1] * (0.488602511902920 * n.y) +
         u_sky_sh[2] * (0.488602511902920 * n.z) + u_sky_sh[3] * (0.488602511902920 * n.x) +
         u_sky_sh[4] * (1.092548430592079 * n.x * n.y) +
         u_sky_sh[5] * (1.092548430592079 * n.y * n.z) +
         u_sky_sh[6] * (0.315391565252520 * (3.0 * n.z * n.z - 1.0)) +
         u_sky_sh[7] * (1.092548430592079 * n.x * n.z) +
         u_sky_sh[8] * (0.546274215296040 * (n.x * n.x - n.y * n.y));
}

// The sun's direct illuminance on a surface of unit normal n (no shadowing: the caller's).
vec3 sun_irradiance(vec3 n) { return u_sun_illuminance * max(dot(n, u_sun_direction), 0.0); }

// ∫₀¹ e^{−x s} ds = (1 − e^{−x}) / x. Near 0 its series (to x⁴: off by x⁵/720 < 2e-8 below 0.1),
// where 1 − e^{−x} would cancel (float's ε / x); 1 on a horizontal ray.
float sky_mean_density(float x) {
  if (abs(x) < 0.1) return 1.0 + x * (-0.5 + x * (1.0 / 6.0 + x * (-1.0 / 24.0 + x / 120.0)));
  return (1.0 - exp(-x)) / x;
}

// Radiance `surface` seen from `camera_height` metres (the world's z) through `distance` metres of air towards
// unit `d`; the densities fall as exp(−h / H) (terrain/sky.hpp's aerial_perspective).
vec3 aerial_perspective(vec3 surface, float camera_height, float distance, vec3 d) {
  float h = length(d.xy);
  vec3 horizon = h > 0.0 ? vec3(d.xy / h, 0.0) : d;
  float rise = distance * d.z, h0 = camera_height + u_sky_altitude;
  float rayleigh = distance * exp(-h0 / u_sky_scale_heights.x) *
                   sky_mean_density(rise / u_sky_scale_heights.x);
  float aerosol = distance * exp(-h0 / u_sky_scale_heights.y) *
                  sky_mean_density(rise / u_sky_scale_heights.y);
  vec3 t = exp(-(u_sky_rayleigh * rayleigh + u_sky_aerosol * aerosol));
  return surface * t + sky_radiance(horizon) * (1.0 - t);
}
