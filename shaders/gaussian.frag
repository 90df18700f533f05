// One direction of the separable Gaussian of docs/operator.md §6, with the reference's
// weights (uploaded from gaussian_kernel()), borders clamped to the edge.
#include "storage.glsl"
uniform sampler2D u_source;
uniform ivec2 u_direction;  // (1, 0) or (0, 1)
uniform int u_radius;
uniform float u_weights[64];  // index 0 is offset -radius
layout(location = 0) out vec4 o_blurred;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  ivec2 last = textureSize(u_source, 0) - 1;
  float acc = 0.0;
  for (int k = -u_radius; k <= u_radius; ++k) {
    acc += u_weights[k + u_radius] * texelFetch(u_source, clamp(p + k * u_direction, ivec2(0), last), 0).x;
  }
  o_blurred = vec4(storage_round(acc), 0.0, 0.0, 0.0);
}
