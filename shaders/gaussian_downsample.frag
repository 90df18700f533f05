// One level of the pyramid blur: the 2x2 box average of the level below (edge texels
// repeated where the size is odd, as clamp-to-edge).
#include "storage.glsl"
uniform sampler2D u_source;
layout(location = 0) out vec4 o_level;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) * 2;
  ivec2 last = textureSize(u_source, 0) - 1;
  float sum = texelFetch(u_source, min(p, last), 0).x + texelFetch(u_source, min(p + ivec2(1, 0), last), 0).x +
              texelFetch(u_source, min(p + ivec2(0, 1), last), 0).x + texelFetch(u_source, min(p + ivec2(1, 1), last), 0).x;
  o_level = vec4(storage_round(0.25 * sum), 0.0, 0.0, 0.0);
}
