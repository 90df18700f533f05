// One direction of the separable Gaussian as a compute shader (GL 4.3 / GLES 3.1): the same
// weights, clamped borders and summation order as gaussian.frag, so the same result. A work
// group of 128 invocations along the direction first loads its run of the row or column and
// the kernel's reach on both sides into shared memory, so each texel is fetched about
// (128 + 2r) / 128 times instead of 2r + 1. STORAGE_FORMAT (r16f or r32f) is defined by the
// pipeline.
#include "storage.glsl"
layout(local_size_x = 128, local_size_y = 1) in;
uniform sampler2D u_source;
uniform ivec2 u_direction;  // (1, 0) or (0, 1)
uniform int u_radius;       // at most 31
uniform float u_weights[64];  // index 0 is offset -radius
layout(STORAGE_FORMAT, binding = 0) writeonly uniform highp image2D u_blurred;
shared float s_run[128 + 62];

void main() {
  ivec2 size = textureSize(u_source, 0);
  bool along_x = u_direction.x == 1;
  int length = along_x ? size.x : size.y;
  int start = int(gl_WorkGroupID.x) * 128, line = int(gl_WorkGroupID.y);
  int i = int(gl_LocalInvocationID.x);
  for (int j = i; j < 128 + 2 * u_radius; j += 128) {
    int t = clamp(start - u_radius + j, 0, length - 1);
    s_run[j] = texelFetch(u_source, along_x ? ivec2(t, line) : ivec2(line, t), 0).x;
  }
  barrier();
  int at = start + i;
  if (at >= length) return;
  float acc = 0.0;
  for (int k = 0; k <= 2 * u_radius; ++k) acc += u_weights[k] * s_run[i + k];
  imageStore(u_blurred, along_x ? ivec2(at, line) : ivec2(line, at),
             vec4(storage_round(acc), 0.0, 0.0, 0.0));
}
