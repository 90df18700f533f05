// The log-average stage's further passes, down to 1x1: combine blocks of (sum, min, max, max
// channel) texels, and add up the sanitising counts (integers: exact for any frame size).
// MOMENTS 1: the (sum of Lw, smallest positive Lw) texels too (log_average.frag).
uniform sampler2D u_stats;
uniform usampler2D u_counts;
uniform ivec2 u_size;  // size of u_stats
uniform int u_block;
layout(location = 0) out vec4 o_stats;
layout(location = 1) out uvec4 o_counts;
#if MOMENTS
uniform sampler2D u_moments;
layout(location = 2) out vec4 o_moments;
#endif

void main() {
  ivec2 origin = ivec2(gl_FragCoord.xy) * u_block;
  ivec2 end = min(origin + u_block, u_size);
  vec4 acc = vec4(0.0, 3.402823466e38, 0.0, 0.0);
  uvec4 counts = uvec4(0u);
#if MOMENTS
  vec2 moments = vec2(0.0, 3.402823466e38);
#endif
  for (int y = origin.y; y < end.y; ++y) {
    for (int x = origin.x; x < end.x; ++x) {
      vec4 s = texelFetch(u_stats, ivec2(x, y), 0);
      acc = vec4(acc.x + s.x, min(acc.y, s.y), max(acc.z, s.z), max(acc.w, s.w));
      counts += texelFetch(u_counts, ivec2(x, y), 0);
#if MOMENTS
      vec2 m = texelFetch(u_moments, ivec2(x, y), 0).xy;
      moments = vec2(moments.x + m.x, min(moments.y, m.y));
#endif
    }
  }
  o_stats = acc;
  o_counts = counts;
#if MOMENTS
  o_moments = vec4(moments, 0.0, 0.0);
#endif
}
