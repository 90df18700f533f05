// zones = auto, second pass (docs/operator.md §6a): a block is settled when no choice of scale
// can move any of its display values by u_tolerance, whatever V_m its pixels pick: V_m is a
// weighted mean of L over the window, and within u_mean_offset times the window's largest
// neighbour step of the pixel's own L. Settled blocks are discarded (an occlusion query
// counts the others); unsettled ones write 1.
#include "encode.glsl"
uniform sampler2D u_window;  // settled_blocks_window.frag's output
uniform sampler2D u_stats;   // first reduction level: (sum, min Lw, max Lw, max channel)
uniform sampler2D u_state;   // adaptation output: (l, exp(l), max Lw, l*)
uniform int u_reach;
uniform float u_mean_offset;  // largest sum_k w_k (|kx| + |ky|) of the blurs
uniform float u_key;
uniform float u_max_lift;  // the largest a / L̄w
uniform float u_saturation;
uniform float u_tolerance;
uniform float u_storage_max;    // L as the blurs store it
uniform float u_storage_slack;  // fp16: relative rounding the blurs may add (else 0)
layout(location = 0) out vec4 o_unsettled;

void main() {
  ivec2 b = ivec2(gl_FragCoord.xy);
  int last = textureSize(u_window, 0).y - 1;
  vec3 window = vec3(3.402823466e38, 0.0, 0.0);
  for (int y = max(b.y - u_reach, 0); y <= min(b.y + u_reach, last); ++y) {
    vec3 w = texelFetch(u_window, ivec2(b.x, y), 0).xyz;
    window = vec3(min(window.x, w.x), max(window.y, w.y), max(window.z, w.z));
  }
  vec4 own = texelFetch(u_stats, b, 0);
  float scale = min(u_key / texelFetch(u_state, ivec2(0), 0).y, u_max_lift);
  // C_d (1 + V) = scale C^a Lw^(1-a): bounded by the block's largest channel and luminance
  // (a <= 1), or through C / Lw <= 1 / 0.0722 (a > 1). Black blocks stay black.
  float n = 0.0;
  if (own.z > 0.0 && own.w > 0.0) {
    n = u_saturation <= 1.0
            ? scale * pow(own.w, u_saturation) * pow(own.z, 1.0 - u_saturation)
            : scale * own.z * pow(1.0 / 0.0722, u_saturation);
  }
  // Blocks whose L exceeds what the blurs store are left to the local operator, as are those
  // of non-finite values (the comparison below fails for NaN).
  if (!(scale * own.z <= u_storage_max)) {
    o_unsettled = vec4(1.0);
    return;
  }
  float reach = scale * window.z * u_mean_offset;
  float lo = min(max(scale * window.x, scale * own.y - reach), u_storage_max);
  float hi = min(min(scale * window.y, scale * own.z + reach), u_storage_max);
  // fp16 storage rounds L and every blur pass: V may leave the interval by a few half ulps.
  lo *= 1.0 - u_storage_slack;
  hi *= 1.0 + u_storage_slack;
  float m = min(n / (1.0 + lo), 1.0);
  float q = (1.0 + lo) / (1.0 + hi);  // hi = inf gives 0
  float span = n == 0.0 ? 0.0 : srgb_encode(m) - srgb_encode(m * q);
  // 2 % margin: the encoded span's slope dips by 1.7 % at the sRGB curve's knee.
  if (span < 0.98 * u_tolerance) discard;  // NaN stays unsettled
  o_unsettled = vec4(1.0);
}
