// One step of the zone selection (Eq. 4, 5), cumulative as in Goodnight et al.: pixels whose
// zone is already found are copied; the others take V_i when |activity| > epsilon. The last
// step (u_last) assigns V_i to every pixel still open.
uniform sampler2D u_previous;  // (V_m, assigned)
uniform sampler2D u_current;   // V_i
uniform sampler2D u_next;      // V_{i+1}
uniform float u_sharpening;    // 2^phi a / s_i^2
uniform float u_epsilon;
uniform bool u_first;
uniform bool u_last;
layout(location = 0) out vec4 o_selection;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec2 previous = u_first ? vec2(0.0) : texelFetch(u_previous, p, 0).xy;
  if (previous.y > 0.5) {
    o_selection = vec4(previous, 0.0, 0.0);
    return;
  }
  float v = texelFetch(u_current, p, 0).x;
  if (u_last) {
    o_selection = vec4(v, 1.0, 0.0, 0.0);
    return;
  }
  float activity = (v - texelFetch(u_next, p, 0).x) / (u_sharpening + v);
  o_selection = abs(activity) > u_epsilon ? vec4(v, 1.0, 0.0, 0.0) : vec4(0.0);
}
