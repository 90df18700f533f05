// Terrain radiance. The DXT1 tiles hold display-referred sRGB colours pre-lit by the build's
// sun (texel = colour × (0.3 + 0.7 max(0, n·l_build)), docs/terrain.md "Textures"). Lit by the
// sky (u_sky_lit): that shading is divided out with the surface's normal, and the colour,
// as a Lambertian reflectance, takes the sun's direct light and the sky's irradiance (the nine
// SH coefficients) through aerial perspective (sky.glsl; terrain/render/sky.cpp is its
// reference). Otherwise (the crack check's key colours, --lighting flat) the texel times
// u_flat_radiance.
#include "sky.glsl"

in vec2 v_uv;
in vec3 v_relative;  // the point, camera-relative metres
flat in float v_layer;
flat in float v_tile;

uniform sampler2DArray u_texture;
uniform sampler2DArray u_fallback;  // every tile's coarse mips, layer = tile (paged store)
uniform bool u_textured;
uniform vec3 u_albedo;        // without textures
uniform vec3 u_flat_radiance;  // flat: what a texel of 1.0 reflects, linear
uniform bool u_sky_lit;
uniform vec3 u_texture_sun;  // towards the sun the texture was pre-lit by, unit, z up
uniform sampler2DArray u_normals;  // (∂z/∂x, ∂z/∂y) at the tile's 257² samples (normal_map.hpp)
uniform bool u_normal_map;
uniform vec3 u_camera_fraction;  // .z: the camera's height, metres (terrain.vert)

out vec4 o_radiance;

vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}

void main() {
  // A tile whose layer is not resident yet (v_layer < 0) samples the fallback's coarse mips with
  // the same gradients, as the full chain's would be sampled at its coarse levels. The gradients
  // are taken outside the branch, where they are defined.
  vec2 duv_dx = dFdx(v_uv), duv_dy = dFdy(v_uv);
  vec3 texel = vec3(0.0);
  if (u_textured) {
    texel = v_layer >= 0.0 ? textureGrad(u_texture, vec3(v_uv, v_layer), duv_dx, duv_dy).rgb
                           : textureGrad(u_fallback, vec3(v_uv, v_tile), duv_dx, duv_dy).rgb;
  }
  if (!u_sky_lit) {
    o_radiance = vec4((u_textured ? srgb_to_linear(texel) : u_albedo) * u_flat_radiance, 1.0);
    return;
  }
  // The full-resolution surface's normal; without the map the drawn triangle's, up-facing.
  vec3 n;
  if (u_normal_map) {
    vec2 g = texture(u_normals, vec3((v_uv * 256.0 + 0.5) / 257.0, v_tile)).xy;
    n = normalize(vec3(-g, 1.0));
  } else {
    n = normalize(cross(dFdx(v_relative), dFdy(v_relative)));
    n = n.z < 0.0 ? -n : n;
  }
  vec3 rho = u_albedo;
  if (u_textured) {
    float baked = 0.3 + 0.7 * max(dot(n, u_texture_sun), 0.0);
    rho = srgb_to_linear(min(texel / baked, vec3(1.0)));
  }
  vec3 lit = rho * (1.0 / 3.14159265358979) * (sun_irradiance(n) + sky_irradiance(n));
  float distance = length(v_relative);
  vec3 seen = aerial_perspective(lit, u_camera_fraction.z, distance, v_relative / distance);
  o_radiance = vec4(seen, 1.0);
}
