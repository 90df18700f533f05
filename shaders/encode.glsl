// The encode stage (reference/encode.cpp, docs/operator.md §9): IEC 61966-2-1 sRGB encoding
// and the 8-bit quantisation, optionally dithered as encode_srgb8 dithers.
#include "hash.glsl"
float srgb_encode(float v) {
  v = clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

// 255 times the encoded value (plus noise with `dither`) as the 8-bit code over 255: triangular
// noise of one code from the reference's hash of the pixel and the seed (two hashes a pixel,
// one a channel, whose two 16-bit halves are the two uniforms).
vec3 quantize_srgb8(vec3 e, ivec2 p, bool dither, uint seed) {
  if (dither) {
    uint pixel = hash32(uint(p.x) ^ hash32(uint(p.y) ^ seed));
    for (int k = 0; k < 3; ++k) {
      uint h = hash32(pixel + uint(k));
      e[k] += (float(h & 0xffffu) + float(h >> 16u) + 1.0) / 65536.0 - 1.0;
    }
  }
  return clamp(floor(e + 0.5), 0.0, 255.0) / 255.0;
}

// Linear display RGB in [0, 1] (clamped) as 8-bit codes over 255, optionally dithered.
vec3 encode_srgb8(vec3 rgb, ivec2 p, bool dither, uint seed) {
  vec3 e = vec3(srgb_encode(rgb.r), srgb_encode(rgb.g), srgb_encode(rgb.b)) * 255.0;
  return quantize_srgb8(e, p, dither, seed);
}

// 255 sRGB(v) from log2 v, v clamped to 1 as srgb_encode clamps it: one exp2 a channel of
// (log2 v) / 2.4 instead of pow's log2 and exp2, or of log2 v itself on the linear toe. The
// reference's test v <= 0.0031308 becomes log2 v <= log2(0.0031308); the curve's two sides
// differ there by 2.9e-8 (7e-6 of a code), which tests/gpu/encode_test.cpp's bound includes.
vec3 srgb255_from_log2(vec3 log_v) {
  log_v = min(log_v, vec3(0.0));
  bvec3 toe = lessThanEqual(log_v, vec3(-8.319252935));
  vec3 x = exp2(mix(log_v * (1.0 / 2.4), log_v, toe));
  return mix(1.055 * x - 0.055, 12.92 * x, toe) * 255.0;
}
