// The adaptation state, kept on the GPU in a 1x1 texture (docs/operator.md §8): log of the
// adapted luminance, advanced over dt by the exact solution of dl/dt = (l* - l) / tau
// towards the previous frame's target (held over the interval it was on screen).
// Output: (state l, exp(l), this frame's max Lw, the target held for the next interval).
#include "luminance.glsl"
uniform sampler2D u_stats;      // 1x1 (sum of log(delta + Lw), min, max, max channel)
uniform sampler2D u_previous;   // 1x1 previous output of this pass
uniform float u_inverse_count;  // 1 / pixel count, computed in double on the CPU
uniform float u_dt;
uniform float u_dt_max;         // < 0: no cap
uniform float u_tau_up;
uniform float u_tau_down;
uniform bool u_reset;           // first frame or cut: adopt the target
layout(location = 0) out vec4 o_state;

void main() {
  vec4 stats = texelFetch(u_stats, ivec2(0), 0);
  vec4 previous = texelFetch(u_previous, ivec2(0), 0);
  float target = stats.x * u_inverse_count;
  float state = previous.x;
  float held = previous.w;  // the previous frame's target
  if (u_reset || !finite(state) || !finite(held)) {
    state = target;  // adopted (non-finite: the next valid frame is)
    held = target;
  } else {
    if (finite(u_dt) && u_dt > 0.0) {
      float dt = u_dt_max < 0.0 ? u_dt : min(u_dt, u_dt_max);
      float tau = held > state ? u_tau_up : u_tau_down;
      // -expm1(-x) without losing tiny x: exp(-x) is exact enough below, and for x < 1e-4
      // the series x - x^2/2 is accurate to 1e-12 relative.
      float x = tau > 0.0 ? dt / tau : 1e30;
      float factor = x < 1e-4 ? x - 0.5 * x * x : 1.0 - exp(-x);
      state += (held - state) * factor;
    }
    if (finite(target)) held = target;
  }
  o_state = vec4(state, exp(state), stats.z, held);
}
