// Shared by every stage: the reference's sanitising and luminance (docs/operator.md §1, §2).
// Bit tests instead of isnan/isinf, which optimisers may fold away.
float sanitize_sample(float v, float largest_finite) {
  uint bits = floatBitsToUint(v) & 0x7fffffffu;
  if (bits > 0x7f800000u) return 0.0;                                   // NaN
  if (bits == 0x7f800000u) return v > 0.0 ? largest_finite : 0.0;     // +-Inf
  return max(v, 0.0);
}

vec3 sanitize_rgb(vec3 c, float largest_finite) {
  return vec3(sanitize_sample(c.r, largest_finite), sanitize_sample(c.g, largest_finite),
              sanitize_sample(c.b, largest_finite));
}

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }
