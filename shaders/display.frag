// The frame's last pass: Ld from the global operator (Eq. 3, 4) or from the local operator's
// V_m (Eq. 5), colour recovery (Eq. 6) and the output encoding. Three stages in one pass, so
// that the frame is read and written once; each is a function of its own file.
#include "luminance.glsl"
#include "global_operator.glsl"
#include "color_recovery.glsl"
#include "encode.glsl"
uniform sampler2D u_input;
uniform bool u_local;
uniform sampler2D u_selection;  // local operator: (V_m, 1)
uniform bool u_blocks;          // zones = auto: u_unsettled says which 8x8 blocks have V_m;
uniform sampler2D u_unsettled;  // the others (settled) take V = L
uniform sampler2D u_state;      // adaptation output: (l, exp(l), max Lw, l*)
uniform float u_key;
uniform int u_white_mode;  // 0: inf, 1: max scaled luminance, 2: u_white
uniform float u_white;
uniform float u_saturation;
uniform float u_largest_finite;
uniform float u_storage_max;  // the local buffers' largest value: L as the blurs saw it
// 0: linear, 1: sRGB, 2: sRGB with dither, 3: (Ld, Lw, 0, 1) for the stage tests
uniform int u_encoding;
uniform uint u_seed;
layout(location = 0) out vec4 o_color;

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
  float ld = local && finite(l)
                 ? min(l, u_storage_max) / (1.0 + texelFetch(u_selection, p, 0).x)
                 : global_operator(l, u_white_mode != 0, white, u_largest_finite);
  vec3 rgb = color_recovery(c, lw, ld, u_saturation, u_largest_finite);
  float alpha = sanitize_sample(texel.a, u_largest_finite);
  if (u_encoding == 0) {
    o_color = vec4(rgb, alpha);
  } else if (u_encoding == 3) {
    o_color = vec4(ld, lw, 0.0, 1.0);
  } else {
    o_color = vec4(encode_srgb8(rgb, p, u_encoding == 2, u_seed), clamp(alpha, 0.0, 1.0));
  }
}
