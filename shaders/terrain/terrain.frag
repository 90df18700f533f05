// Terrain radiance: the pre-lit texture (display-referred sRGB in the DXT1 tiles) decoded to
// linear reflectance-times-light and scaled by the sun's radiance. This is the one place where
// the sky and sun model plugs in (terrain/render/README.md).

in vec2 v_uv;
flat in float v_layer;

uniform sampler2DArray u_texture;
uniform bool u_textured;
uniform vec3 u_albedo;        // without textures
uniform vec3 u_sun_radiance;  // what a texel of 1.0 reflects, linear

out vec4 o_radiance;

vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}

void main() {
  vec3 lit = u_textured ? srgb_to_linear(texture(u_texture, vec3(v_uv, v_layer)).rgb) : u_albedo;
  o_radiance = vec4(lit * u_sun_radiance, 1.0);
}
