// The last pass: scaled luminance (Eq. 2), the global operator with burn-out (Eq. 3, 4) or
// the local one from V_m (Eq. 5), colour recovery (Eq. 6), then the output encoding.
uniform sampler2D u_input;
uniform bool u_local;
uniform sampler2D u_selection;  // local operator: (V_m, 1)
uniform bool u_blocks;          // zones = auto: u_unsettled says which 8x8 blocks have V_m;
uniform sampler2D u_unsettled;  // the others (settled) take V = L
uniform sampler2D u_state;  // adaptation output: (l, exp(l), max Lw, l*)
uniform float u_key;
uniform int u_white_mode;   // 0: inf, 1: max scaled luminance, 2: u_white
uniform float u_white;
uniform float u_saturation;
uniform float u_largest_finite;
uniform float u_storage_max;  // the local buffers' largest value: L as the blurs saw it
uniform int u_encoding;     // 0: linear, 1: sRGB, 2: sRGB with dither
uniform uint u_seed;
layout(location = 0) out vec4 o_color;

uint hash32(uint x) {
  x ^= x >> 16u; x *= 0x7feb352du; x ^= x >> 15u; x *= 0x846ca68bu; x ^= x >> 16u;
  return x;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 texel = texelFetch(u_input, p, 0);
  vec3 c = linear_input(texel.rgb, u_largest_finite);
  vec4 state = texelFetch(u_state, ivec2(0), 0);
  float scale = u_key / state.y;
  float lw = luminance(c);
  float l = scale * lw;
  float white = u_white_mode == 1 ? scale * state.z : u_white;
  // Locally, L is taken as the blurs stored it (clamped to the largest fp16 value in fp16
  // storage), so that a spike beyond it keeps the reference's ratio L / (1 + V).
  bool local = u_local && (!u_blocks || texelFetch(u_unsettled, p / 8, 0).x > 0.5);
  // An L beyond float (a +Inf pixel scaled up by a dim frame) takes the limit 1, as in the
  // reference, instead of inf / inf; burn-out is then capped at the largest float.
  bool infinite = !finite(l);
  float ratio = infinite ? 1.0 : l / (1.0 + l);
  // (L / W) / W as in the reference: a white below float's range (1e-300 arrives as 0) burns
  // out every lit pixel, one above it (1e300 arrives as +Inf) none; 1 / W^2 would overflow
  // for W < 1e-19. White = max of a black frame (W = 0, L = 0) does not burn, as there.
  float burn = u_white_mode != 0 && l > 0.0 ? min(1.0 + (l / white) / white, u_largest_finite)
                                            : 1.0;
  float ld = infinite ? 1.0
             : local  ? min(l, u_storage_max) / (1.0 + texelFetch(u_selection, p, 0).x)
                      : min(ratio * burn, u_largest_finite);
  // GLSL leaves pow(0, 0) undefined; Eq. 6 with saturation 0 is grey Ld.
  // C / Lw from channels scaled by 2^-64 where Lw itself overflowed (channels near the
  // largest float), so that the ratio stays the reference's.
  vec3 ratio_rgb = !finite(lw) ? (c * 5.421010862e-20) / luminance(c * 5.421010862e-20) : c / lw;
  vec3 chroma = u_saturation == 0.0 ? vec3(1.0) : pow(ratio_rgb, vec3(u_saturation));
  // Each channel stops at the largest float: a burnt-out Ld times a factor above 1 would not.
  vec3 rgb = lw > 0.0 ? min(chroma * ld, vec3(u_largest_finite)) : vec3(0.0);
  float alpha = sanitize_sample(texel.a, u_largest_finite);
  if (u_encoding == 0) {
    o_color = vec4(rgb, alpha);
    return;
  }
  vec3 e = vec3(srgb_encode(rgb.r), srgb_encode(rgb.g), srgb_encode(rgb.b)) * 255.0;
  if (u_encoding == 2) {
    for (int k = 0; k < 3; ++k) {
      uint h = hash32(u_seed ^ hash32(uint(p.x) ^ hash32(uint(p.y) ^ hash32(uint(k)))));
      e[k] += float(h >> 8u) / 16777216.0 + float(hash32(h) >> 8u) / 16777216.0 - 1.0;
    }
  }
  o_color = vec4(clamp(floor(e + 0.5), 0.0, 255.0) / 255.0, clamp(alpha, 0.0, 1.0));
}
