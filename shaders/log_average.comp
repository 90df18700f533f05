// The first reduction pass as a compute shader (GL 4.3 / GLES 3.1, chosen when present): one
// invocation per input pixel, one 8x8 work group per output texel, the fragment path's
// blocks, summed in shared memory instead of by one fragment's 64 fetches. The same outputs
// as log_average.frag: (sum of log(delta + Lw), min, max, max channel) and the sanitising
// counts.
#include "frame_input.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
uniform sampler2D u_input;
uniform ivec2 u_size;  // input size
uniform float u_delta;
uniform float u_largest_finite;
uniform bool u_step;  // zones = auto: also the largest step to a right or upper neighbour
layout(rgba32f, binding = 0) writeonly uniform highp image2D u_stats_out;  // ES: units in the shader
layout(rgba32ui, binding = 1) writeonly uniform highp uimage2D u_counts_out;
layout(r32f, binding = 2) writeonly uniform highp image2D u_step_out;
shared vec4 s_stats[64];
shared uvec4 s_counts[64];
shared float s_step[64];

float input_luminance(ivec2 p) {
  return luminance(frame_input(texelFetch(u_input, p, 0).rgb, u_largest_finite));
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  uint i = gl_LocalInvocationIndex;
  vec4 stats = vec4(0.0, 3.402823466e38, 0.0, 0.0);
  uvec4 counts = uvec4(0u);
  float step = 0.0;
  if (p.x < u_size.x && p.y < u_size.y) {
    vec3 raw = texelFetch(u_input, p, 0).rgb;
    counts = classify(raw.r) + classify(raw.g) + classify(raw.b);
    vec3 c = frame_input(raw, u_largest_finite);
    float lw = luminance(c);
    stats = vec4(log(u_delta + lw), lw, lw, max(c.r, max(c.g, c.b)));
    if (u_step) {
      if (p.x + 1 < u_size.x) step = abs(input_luminance(p + ivec2(1, 0)) - lw);
      if (p.y + 1 < u_size.y) step = max(step, abs(input_luminance(p + ivec2(0, 1)) - lw));
    }
  }
  s_stats[i] = stats;
  s_counts[i] = counts;
  s_step[i] = step;
  barrier();
  for (uint stride = 32u; stride > 0u; stride >>= 1u) {
    if (i < stride) {
      vec4 a = s_stats[i], b = s_stats[i + stride];
      s_stats[i] = vec4(a.x + b.x, min(a.y, b.y), max(a.z, b.z), max(a.w, b.w));
      s_counts[i] += s_counts[i + stride];
      s_step[i] = max(s_step[i], s_step[i + stride]);
    }
    barrier();
  }
  if (i == 0u) {
    imageStore(u_stats_out, ivec2(gl_WorkGroupID.xy), s_stats[0]);
    imageStore(u_counts_out, ivec2(gl_WorkGroupID.xy), s_counts[0]);
    if (u_step) imageStore(u_step_out, ivec2(gl_WorkGroupID.xy), vec4(s_step[0]));
  }
}
