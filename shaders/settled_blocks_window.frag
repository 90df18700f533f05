// zones = auto, first pass (docs/operator.md §6a), one texel per 8x8 block: the smallest and
// largest Lw and the largest neighbour step over the blocks within u_reach along x.
// settled_blocks.frag does y.
uniform sampler2D u_stats;  // first reduction level: (sum, min Lw, max Lw, max channel)
uniform sampler2D u_step;   // first reduction level: the block's largest neighbour step
uniform int u_reach;
layout(location = 0) out vec4 o_window;

void main() {
  ivec2 b = ivec2(gl_FragCoord.xy);
  int last = textureSize(u_stats, 0).x - 1;
  vec3 window = vec3(3.402823466e38, 0.0, 0.0);
  for (int x = max(b.x - u_reach, 0); x <= min(b.x + u_reach, last); ++x) {
    vec2 s = texelFetch(u_stats, ivec2(x, b.y), 0).yz;
    float step = texelFetch(u_step, ivec2(x, b.y), 0).x;
    window = vec3(min(window.x, s.x), max(window.y, s.y), max(window.z, step));
  }
  o_window = vec4(window, 0.0);
}
