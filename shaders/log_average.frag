// The log-average stage's first pass (Eq. 1), straight from the input image: each output
// texel holds, over its block of input pixels, (sum of log(delta + Lw), min Lw, max Lw,
// largest channel). Sums, not means, so blocks cut by the image edge carry no weight they do
// not have (no NPOT bias).
// The second output counts the samples sanitising replaced: (NaN, +Inf, -Inf, negative).
// With u_step (zones = auto) a third holds the block's largest step |Lw(right or upper
// neighbour) - Lw|, one row and column beyond the block read for it.
#include "luminance.glsl"
uniform sampler2D u_input;
uniform ivec2 u_size;   // input size
uniform int u_block;    // block side
uniform float u_delta;
uniform float u_largest_finite;
uniform bool u_step;
layout(location = 0) out vec4 o_stats;
layout(location = 1) out uvec4 o_counts;
layout(location = 2) out vec4 o_step;
const int kStepBlock = 8;  // u_step: the pipeline's block side (kReductionBlock)

// One pixel of the block into (sum of log(delta + Lw), min Lw, max Lw, largest channel) and
// the sanitising counts.
void add_pixel(vec3 raw, vec3 c, float lw, inout vec4 stats, inout uvec4 counts) {
  counts += classify(raw.r) + classify(raw.g) + classify(raw.b);
  stats = vec4(stats.x + log(u_delta + lw), min(stats.y, lw), max(stats.z, lw),
               max(stats.w, max(c.r, max(c.g, c.b))));
}

void main() {
  ivec2 origin = ivec2(gl_FragCoord.xy) * u_block;
  ivec2 end = min(origin + u_block, u_size);
  vec4 stats = vec4(0.0, 3.402823466e38, 0.0, 0.0);
  uvec4 counts = uvec4(0u);
  float step = 0.0;
  if (!u_step) {
    for (int y = origin.y; y < end.y; ++y) {
      for (int x = origin.x; x < end.x; ++x) {
        vec3 raw = texelFetch(u_input, ivec2(x, y), 0).rgb;
        vec3 c = linear_input(raw, u_largest_finite);
        add_pixel(raw, c, luminance(c), stats, counts);
      }
    }
  } else {
    // Fixed bounds (8x8 blocks and one more row and column), so that the compiler unrolls
    // the loops and the previous row stays in registers.
    float below[kStepBlock + 1];
    for (int j = 0; j <= kStepBlock; ++j) {
      float left = 0.0;
      for (int i = 0; i <= kStepBlock; ++i) {
        ivec2 q = origin + ivec2(i, j);
        if (q.x >= u_size.x || q.y >= u_size.y) continue;
        vec3 raw = texelFetch(u_input, q, 0).rgb;
        vec3 c = linear_input(raw, u_largest_finite);
        float lw = luminance(c);
        if (i < kStepBlock && j < kStepBlock) add_pixel(raw, c, lw, stats, counts);
        if (i > 0 && j < kStepBlock) step = max(step, abs(lw - left));
        if (j > 0 && i < kStepBlock) step = max(step, abs(lw - below[i]));
        below[i] = lw;
        left = lw;
      }
    }
  }
  o_stats = stats;
  o_counts = counts;
  o_step = vec4(step, 0.0, 0.0, 0.0);
}
