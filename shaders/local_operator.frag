// One step of the zone selection (Eq. 4, 5), as in Goodnight et al.: the stencil test lets
// through only pixels still without their zone; those whose |activity| exceeds epsilon take
// V_i (and the stencil operation closes them), the others are left for the next scale. The
// last step (u_last) gives V_i to every pixel still open.
uniform sampler2D u_current;  // V_i
uniform sampler2D u_next;     // V_{i+1}
uniform float u_sharpening;   // 2^phi a / s_i^2
uniform float u_epsilon;
uniform bool u_last;
layout(location = 0) out vec4 o_selection;  // (V_m, 1)

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  float v = texelFetch(u_current, p, 0).x;
  if (!u_last) {
    float activity = (v - texelFetch(u_next, p, 0).x) / (u_sharpening + v);
    if (!(abs(activity) > u_epsilon)) discard;
  }
  o_selection = vec4(v, 1.0, 0.0, 0.0);
}
