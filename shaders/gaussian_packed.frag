// One direction of up to four of the local operator's Gaussians at once (BlurMethod::
// Multiscale, gpu/gaussian_packed.cpp): each tap is fetched once and weighted four ways, one
// scale a channel, borders clamped to the edge. SCALAR_SOURCE: the horizontal pass reads L
// (one channel); otherwise the vertical pass reads the four horizontal blurs. RADIUS: the
// largest of the four kernels' radii (the others' outer weights are 0).
#include "storage.glsl"
uniform sampler2D u_source;
uniform ivec2 u_direction;             // (1, 0) or (0, 1)
uniform vec4 u_weights[2 * RADIUS + 1];  // per tap (index 0 is offset -RADIUS), a weight a scale
layout(location = 0) out vec4 o_blurred;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  ivec2 last = textureSize(u_source, 0) - 1;
  vec4 acc = vec4(0.0);
  for (int k = -RADIUS; k <= RADIUS; ++k) {
    ivec2 q = clamp(p + k * u_direction, ivec2(0), last);
#if SCALAR_SOURCE
    acc += u_weights[k + RADIUS] * texelFetch(u_source, q, 0).x;
#else
    acc += u_weights[k + RADIUS] * texelFetch(u_source, q, 0);
#endif
  }
  o_blurred = storage_round4(acc);
}
