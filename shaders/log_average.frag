// The log-average stage's first pass (Eq. 1), straight from the input image: each output
// texel holds, over its 8x8 block of input pixels, (sum of log(delta + Lw), min Lw, max Lw,
// largest channel). Sums, not means, so blocks cut by the image edge carry no weight they do
// not have (no NPOT bias). The second output counts the samples sanitising replaced: (NaN,
// +Inf, -Inf, negative). Compiled per configuration (gpu/log_average.cpp):
//   SAMPLES     0: every pixel; k (1 or 2): k x k pixels a block, one in each cell of
//               (8/k)^2, where a hash of the block and the frame puts it; the sums and counts
//               are scaled to the block's pixels (an estimate, the frame's statistics an
//               average of such: the adaptation smooths them over frames)
//   STEPS       1 (zones = auto, every pixel): a third output holds the block's largest step
//               |Lw(right or upper neighbour) - Lw|, one row and column beyond the block read
//   MOMENTS     1 (the sampled operators, never with STEPS): a third output holds the block's
//               (sum of Lw, smallest positive Lw), for the operators' mean and range
//   INPUT_SRGB  1: the frame holds sRGB-encoded display values, decoded first
//   INPUT_EXPAND 1: 8-bit display values, expanded to radiance (frame_input.glsl)
#include "frame_input.glsl"
#include "hash.glsl"
uniform sampler2D u_input;
uniform ivec2 u_size;  // input size
uniform float u_delta;
uniform float u_largest_finite;
#if SAMPLES > 0
uniform uint u_frame;  // moves the samples from frame to frame
#endif
layout(location = 0) out vec4 o_stats;
layout(location = 1) out uvec4 o_counts;
#if STEPS
layout(location = 2) out vec4 o_step;
#elif MOMENTS
layout(location = 2) out vec4 o_moments;
vec2 moments = vec2(0.0, 3.402823466e38);
#endif
const int kBlock = 8;  // the pipeline's LogAverageStage::kBlock

vec3 input_rgb(vec3 raw) { return frame_input(raw, u_largest_finite); }

// One pixel of the block into (sum of log(delta + Lw), min Lw, max Lw, largest channel) and
// the sanitising counts.
void add_pixel(vec3 raw, vec3 c, float lw, inout vec4 stats, inout uvec4 counts) {
  counts += classify(raw.r) + classify(raw.g) + classify(raw.b);
  stats = vec4(stats.x + log(u_delta + lw), min(stats.y, lw), max(stats.z, lw),
               max(stats.w, max(c.r, max(c.g, c.b))));
#if MOMENTS
  moments = vec2(moments.x + lw, lw > 0.0 ? min(moments.y, lw) : moments.y);
#endif
}

void main() {
  ivec2 origin = ivec2(gl_FragCoord.xy) * kBlock;
  ivec2 end = min(origin + kBlock, u_size);
  vec4 stats = vec4(0.0, 3.402823466e38, 0.0, 0.0);
  uvec4 counts = uvec4(0u);
#if SAMPLES > 0
  const int cell = kBlock / SAMPLES;
  uint h = hash32(uint(origin.x) ^ hash32(uint(origin.y) ^ u_frame));
  for (int j = 0; j < SAMPLES; ++j) {
    for (int i = 0; i < SAMPLES; ++i) {
      ivec2 jitter = ivec2(int(h & uint(cell - 1)), int((h >> 3u) & uint(cell - 1)));
      h >>= 6u;
      ivec2 q = min(origin + ivec2(i, j) * cell + jitter, end - 1);
      vec3 raw = texelFetch(u_input, q, 0).rgb;
      vec3 c = input_rgb(raw);
      add_pixel(raw, c, luminance(c), stats, counts);
    }
  }
  float weight = float((end.x - origin.x) * (end.y - origin.y)) / float(SAMPLES * SAMPLES);
  stats.x *= weight;
#if MOMENTS
  moments.x *= weight;
#endif
  counts = uvec4(vec4(counts) * weight + 0.5);
#elif STEPS
  // Fixed bounds (8x8 blocks and one more row and column), so that the compiler unrolls
  // the loops and the previous row stays in registers.
  float step = 0.0;
  float below[kBlock + 1];
  for (int j = 0; j <= kBlock; ++j) {
    float left = 0.0;
    for (int i = 0; i <= kBlock; ++i) {
      ivec2 q = origin + ivec2(i, j);
      if (q.x >= u_size.x || q.y >= u_size.y) continue;
      vec3 raw = texelFetch(u_input, q, 0).rgb;
      vec3 c = input_rgb(raw);
      float lw = luminance(c);
      if (i < kBlock && j < kBlock) add_pixel(raw, c, lw, stats, counts);
      if (i > 0 && j < kBlock) step = max(step, abs(lw - left));
      if (j > 0 && i < kBlock) step = max(step, abs(lw - below[i]));
      below[i] = lw;
      left = lw;
    }
  }
  o_step = vec4(step, 0.0, 0.0, 0.0);
#else
  for (int y = origin.y; y < end.y; ++y) {
    for (int x = origin.x; x < end.x; ++x) {
      vec3 raw = texelFetch(u_input, ivec2(x, y), 0).rgb;
      vec3 c = input_rgb(raw);
      add_pixel(raw, c, luminance(c), stats, counts);
    }
  }
#endif
  o_stats = stats;
  o_counts = counts;
#if MOMENTS
  o_moments = vec4(moments, 0.0, 0.0);
#endif
}
