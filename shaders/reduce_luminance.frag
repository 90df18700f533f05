// First reduction pass, straight from the input image: each output texel holds, over its
// block of input pixels, (sum of log(delta + Lw), min Lw, max Lw, pixel count). Sums, not
// means, so blocks cut by the image edge carry no weight they do not have (no NPOT bias).
// The second output counts the samples sanitising replaced: (NaN, +Inf, -Inf, negative).
uniform sampler2D u_input;
uniform ivec2 u_size;   // input size
uniform int u_block;    // block side
uniform float u_delta;
uniform float u_largest_finite;
layout(location = 0) out vec4 o_stats;
layout(location = 1) out uvec4 o_counts;


void main() {
  ivec2 origin = ivec2(gl_FragCoord.xy) * u_block;
  ivec2 end = min(origin + u_block, u_size);
  float sum = 0.0;
  float lo = 3.402823466e38;
  float hi = 0.0;
  uvec4 counts = uvec4(0u);
  for (int y = origin.y; y < end.y; ++y) {
    for (int x = origin.x; x < end.x; ++x) {
      vec3 raw = texelFetch(u_input, ivec2(x, y), 0).rgb;
      counts += classify(raw.r) + classify(raw.g) + classify(raw.b);
      float lw = luminance(linear_input(raw, u_largest_finite));
      sum += log(u_delta + lw);
      lo = min(lo, lw);
      hi = max(hi, lw);
    }
  }
  o_stats = vec4(sum, lo, hi, float((end.x - origin.x) * (end.y - origin.y)));
  o_counts = counts;
}
