// Terrain vertices (Schneider & Westermann 2006): unpack the 9 + 9 bit tile position and 14-bit
// height, interpolate the tile's corner levels to this vertex's continuous level, and blend its
// heights at the levels by clamped forward differences, without branches. The CPU twin is
// terrain/render/geomorph.hpp: the same operations in the same order. Positions are relative to
// the camera: whole samples (exact in float) first, the camera's fraction of a sample last, so
// that a vertex two tiles share lands on the same bits from either, and precision does not
// depend on the distance from the data set's origin.

invariant gl_Position;

layout(location = 0) in uvec2 a_packed;  // a = x | (q & 127) << 9, b = y | (q >> 7) << 9
layout(location = 1) in ivec4 a_morph0;  // offsets to levels 1..4, then 5..8, 9..12, 13..16
layout(location = 2) in ivec4 a_morph1;
layout(location = 3) in ivec4 a_morph2;
layout(location = 4) in ivec4 a_morph3;
layout(location = 5) in uint a_tile;   // whose vertex this is
layout(location = 6) in uint a_owner;  // whose texture the triangle takes (stitches: the first's)

// Per tile, 6 texels: (tile's first sample − the camera's, in whole samples, x and y; base;
// step), the corner levels (north-west, north-east, south-west, south-east), the offsets' units
// for levels 1..16 (height units; .w of the last: the texture layer).
uniform samplerBuffer u_tiles;
uniform mat4 u_view_projection;  // camera-relative
uniform vec2 u_spacing;          // metres between samples, x and y
uniform vec3 u_camera_fraction;  // metres: the camera within its sample (x, y); its height
uniform float u_height_unit;     // metres
uniform int u_levels;

out vec2 v_uv;
out vec3 v_relative;
flat out float v_layer;
flat out float v_tile;  // the owner's index: its layer of the normal map

float weight(float level, int j) {
  return clamp(level - float(j - 1), 0.0, 1.0) - clamp(level - float(j), 0.0, 1.0);
}

void main() {
  int t = int(a_tile) * 6;
  vec4 origin = texelFetch(u_tiles, t);
  vec4 corner = texelFetch(u_tiles, t + 1);
  uint x = a_packed.x & 511u, y = a_packed.y & 511u;
  uint q = (a_packed.x >> 9) | ((a_packed.y >> 9) << 7);
  float u = float(x) / 256.0, v = float(y) / 256.0;
  float north = corner.x * (1.0 - u) + corner.y * u;
  float south = corner.z * (1.0 - u) + corner.w * u;
  float level = clamp(north * (1.0 - v) + south * v, 0.0, float(u_levels - 1));

  ivec4 m[4] = ivec4[4](a_morph0, a_morph1, a_morph2, a_morph3);
  float offset = 0.0;
  for (int j = 1; j < u_levels; ++j) {
    vec4 units = texelFetch(u_tiles, t + 2 + (j - 1) / 4);
    offset += weight(level, j) * float(m[(j - 1) / 4][(j - 1) % 4]) * units[(j - 1) % 4];
  }
  float height = origin.z + float(q) * origin.w + offset;

  vec2 samples = origin.xy + vec2(float(x), float(y));
  vec3 p = vec3(samples.x * u_spacing.x - u_camera_fraction.x,
                -(samples.y * u_spacing.y - u_camera_fraction.y),
                height * u_height_unit - u_camera_fraction.z);
  gl_Position = u_view_projection * vec4(p, 1.0);
  v_relative = p;

  int o = int(a_owner) * 6;
  vec4 owner = texelFetch(u_tiles, o);
  v_uv = (samples - owner.xy) / 256.0;
  v_layer = texelFetch(u_tiles, o + 5).w;
  v_tile = float(a_owner);
}
