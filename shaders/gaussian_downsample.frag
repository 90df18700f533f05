// One level of the pyramid blur: the 2x2 box average of the level below (edge texels
// repeated where the size is odd, as clamp-to-edge), of its channel CHANNEL (0 unless defined:
// the multiscale blur downsamples its last scale of a level, gpu/gaussian_packed.cpp).
#include "storage.glsl"
#ifndef CHANNEL
#define CHANNEL 0
#endif
uniform sampler2D u_source;
layout(location = 0) out vec4 o_level;

float at(ivec2 q, ivec2 last) { return texelFetch(u_source, min(q, last), 0)[CHANNEL]; }

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) * 2;
  ivec2 last = textureSize(u_source, 0) - 1;
  float sum = at(p, last) + at(p + ivec2(1, 0), last) + at(p + ivec2(0, 1), last) +
              at(p + ivec2(1, 1), last);
  o_level = vec4(storage_round(0.25 * sum), 0.0, 0.0, 0.0);
}
