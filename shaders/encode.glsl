// The encode stage (reference/encode.cpp, docs/operator.md §9): IEC 61966-2-1 sRGB encoding
// and the 8-bit quantisation, optionally dithered as encode_srgb8 dithers.
#include "hash.glsl"
float srgb_encode(float v) {
  v = clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

// Linear display RGB in [0, 1] (clamped) as 8-bit codes over 255; with `dither`, triangular
// noise of one code from the reference's hash of the pixel and the seed (two hashes a pixel,
// one a channel, whose two 16-bit halves are the two uniforms).
vec3 encode_srgb8(vec3 rgb, ivec2 p, bool dither, uint seed) {
  vec3 e = vec3(srgb_encode(rgb.r), srgb_encode(rgb.g), srgb_encode(rgb.b)) * 255.0;
  if (dither) {
    uint pixel = hash32(uint(p.x) ^ hash32(uint(p.y) ^ seed));
    for (int k = 0; k < 3; ++k) {
      uint h = hash32(pixel + uint(k));
      e[k] += (float(h & 0xffffu) + float(h >> 16u) + 1.0) / 65536.0 - 1.0;
    }
  }
  return clamp(floor(e + 0.5), 0.0, 255.0) / 255.0;
}
