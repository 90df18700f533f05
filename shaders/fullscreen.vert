// One triangle that covers the viewport; no vertex buffer (a bound, empty VAO suffices).
out vec2 v_uv;
#ifdef VERTEX_STATE
// The display pass's scales from the adaptation state, once a vertex instead of a fetch and a
// division a pixel (display.frag, VERTEX_STATE); flat, so every pixel gets the same float.
uniform sampler2D u_state;  // adaptation output: (l, exp(l), max Lw, l*)
uniform float u_key;
uniform float u_max_lift;  // the largest a / L̄w
flat out vec2 v_scales;    // (a / L̄w capped, times max Lw)
#endif

void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  v_uv = corner;
#ifdef VERTEX_STATE
  vec4 state = texelFetch(u_state, ivec2(0), 0);
  float scale = min(u_key / state.y, u_max_lift);
  v_scales = vec2(scale, scale * state.z);
#endif
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
