// The pyramid blur's way back: bilinear interpolation of a level 2^k times smaller, by hand
// (fp32 textures are not filterable everywhere), texel centres aligned.
#include "storage.glsl"
uniform sampler2D u_source;
uniform float u_factor;  // 2^k
layout(location = 0) out vec4 o_blurred;

void main() {
  vec2 u = gl_FragCoord.xy / u_factor - 0.5;
  ivec2 last = textureSize(u_source, 0) - 1;
  ivec2 i0 = ivec2(floor(u));
  vec2 f = u - vec2(i0);
  ivec2 a = clamp(i0, ivec2(0), last);
  ivec2 b = clamp(i0 + 1, ivec2(0), last);
  float top = mix(texelFetch(u_source, a, 0).x, texelFetch(u_source, ivec2(b.x, a.y), 0).x, f.x);
  float bottom = mix(texelFetch(u_source, ivec2(a.x, b.y), 0).x, texelFetch(u_source, b, 0).x, f.x);
  o_blurred = vec4(storage_round(mix(top, bottom, f.y)), 0.0, 0.0, 0.0);
}
