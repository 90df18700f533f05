// The sampled operators' gathering pass (Artusi et al. 2003; gpu/sampled_operator.cpp): one
// texel per sample slot, the mean world luminance of the box u_rects holds for it (one pixel
// for Halton, a cell for downsampling, a small window for filtered random), exactly the box
// the CPU twin reads (sampling::Sampler::plan). Only the slots drawn anew this frame are
// written (u_first, u_count, modulo u_slots); the others keep earlier frames' values, which is
// the temporal reuse. Compiled per configuration:
//   INPUT_SRGB  1: the frame holds sRGB-encoded display values, decoded first
//   INPUT_EXPAND 1: 8-bit display values, expanded to radiance (frame_input.glsl)
#include "frame_input.glsl"
uniform sampler2D u_input;
uniform highp isampler2D u_rects;  // per slot: (x0, y0, x1, y1), [x0, x1) x [y0, y1)
uniform int u_row;                 // slots a row of this target and of u_rects
uniform int u_slots;
uniform int u_first;
uniform int u_count;
uniform float u_largest_finite;
layout(location = 0) out vec4 o_sample;

float input_luminance(ivec2 p) {
  vec3 raw = texelFetch(u_input, p, 0).rgb;
  return luminance(frame_input(raw, u_largest_finite));
}

void main() {
  ivec2 t = ivec2(gl_FragCoord.xy);
  int slot = t.y * u_row + t.x;
  int k = slot - u_first;
  if (k < 0) k += u_slots;
  if (slot >= u_slots || k >= u_count) discard;
  ivec4 r = texelFetch(u_rects, t, 0);
  float sum = 0.0;
  for (int y = r.y; y < r.w; ++y) {
    for (int x = r.x; x < r.z; ++x) sum += input_luminance(ivec2(x, y));
  }
  o_sample = vec4(sum / float((r.z - r.x) * (r.w - r.y)), 0.0, 0.0, 1.0);
}
