// Further reduction passes: combine blocks of (sum, min, max, count) texels.
uniform sampler2D u_stats;
uniform ivec2 u_size;  // size of u_stats
uniform int u_block;
layout(location = 0) out vec4 o_stats;

void main() {
  ivec2 origin = ivec2(gl_FragCoord.xy) * u_block;
  ivec2 end = min(origin + u_block, u_size);
  vec4 acc = vec4(0.0, 3.402823466e38, 0.0, 0.0);
  for (int y = origin.y; y < end.y; ++y) {
    for (int x = origin.x; x < end.x; ++x) {
      vec4 s = texelFetch(u_stats, ivec2(x, y), 0);
      acc = vec4(acc.x + s.x, min(acc.y, s.y), max(acc.z, s.z), acc.w + s.w);
    }
  }
  o_stats = acc;
}
