// The local operator's first pass, Eq. 2 for its blurs: L = key / L̄w * Lw, in the storage precision.
// L is clamped to u_storage_max (fp16: the largest half, 65504; fp32: 2^120, so that sums in
// the blurs stay finite) instead of becoming +Inf. Compiled per input (INPUT_SRGB, INPUT_EXPAND) and
// storage (ROUND_TO_HALF).
#include "frame_input.glsl"
#include "storage.glsl"
uniform sampler2D u_input;
uniform sampler2D u_state;  // adaptation output: (l, exp(l), max Lw, l*)
uniform float u_key;
uniform float u_max_lift;  // the largest a / L̄w
uniform float u_largest_finite;
uniform float u_storage_max;
layout(location = 0) out vec4 o_scaled;

void main() {
  vec3 raw = texelFetch(u_input, ivec2(gl_FragCoord.xy), 0).rgb;
  vec3 c = frame_input(raw, u_largest_finite);
  float l = min(u_key / texelFetch(u_state, ivec2(0), 0).y, u_max_lift) * luminance(c);
  o_scaled = vec4(storage_round(min(l, u_storage_max)), 0.0, 0.0, 0.0);
}
