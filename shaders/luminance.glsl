// The luminance stage (reference/luminance.cpp, docs/operator.md §1, §2): what every pass that
// reads the frame does first, sanitising each sample and taking its Rec. 709 luminance. Bit
// tests instead of isnan/isinf, which optimisers may fold away.
float sanitize_sample(float v, float largest_finite) {
  uint bits = floatBitsToUint(v);
  float kept = (bits & 0x7fffffffu) >= 0x7f800000u ? 0.0 : max(v, 0.0);  // NaN, -Inf: 0
  return bits == 0x7f800000u ? largest_finite : kept;                     // +Inf
}

vec3 sanitize_rgb(vec3 c, float largest_finite) {
  // Selects, not branches: a CPU rasteriser runs both sides of a branch and pays for its masks.
  uvec3 bits = floatBitsToUint(c);
  bvec3 nonfinite = greaterThanEqual(bits & 0x7fffffffu, uvec3(0x7f800000u));
  vec3 kept = mix(max(c, vec3(0.0)), vec3(0.0), nonfinite);
  return mix(kept, vec3(largest_finite), equal(bits, uvec3(0x7f800000u)));
}

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

bool finite(float v) { return (floatBitsToUint(v) & 0x7fffffffu) < 0x7f800000u; }

// Display values in sRGB encoding (programs that never enabled GL_FRAMEBUFFER_SRGB), decoded
// along the curve's extension past 1, sanitised first.
vec3 srgb_decoded_input(vec3 c, float largest_finite) {
  c = sanitize_rgb(c, largest_finite);
  vec3 lo = c / 12.92;
  vec3 hi = pow((c + 0.055) / 1.055, vec3(2.4));
  return min(mix(hi, lo, vec3(lessThanEqual(c, vec3(0.04045)))), vec3(largest_finite));
}

// The same decode as log2 of each channel, for the display pass's log-domain colour recovery
// (color_recovery_log2): one log2 a channel instead of pow's log2 and exp2, on the toe's or the
// curve's argument as the decode chooses it. Channels at 0 (or below float's normal range) give
// log2 of the smallest normal float, and beyond float's range 128, where the decode clamps.
vec3 srgb_decoded_log2(vec3 sanitized) {
  bvec3 toe = lessThanEqual(sanitized, vec3(0.04045));
  vec3 x = mix((sanitized + 0.055) / 1.055, sanitized, toe);
  vec3 log_x = log2(max(x, vec3(1.175494351e-38)));
  return min(mix(2.4 * log_x, log_x - 3.691534165, toe), vec3(128.0));  // log2(12.92)
}

// The decoded channels from their log2: the toe exactly as srgb_decoded_input takes it.
vec3 srgb_decoded_from_log2(vec3 sanitized, vec3 log_c, float largest_finite) {
  vec3 c = mix(exp2(log_c), sanitized / 12.92, lessThanEqual(sanitized, vec3(0.04045)));
  return min(c, vec3(largest_finite));
}

// What the frame's pixels hold: linear radiance, or sRGB-encoded display values.
uniform bool u_input_srgb;

vec3 linear_input(vec3 c, float largest_finite) {
  return u_input_srgb ? srgb_decoded_input(c, largest_finite) : sanitize_rgb(c, largest_finite);
}

// Which of (NaN, +Inf, -Inf, negative) a raw sample is, as the reference counts it.
uvec4 classify(float v) {
  uint bits = floatBitsToUint(v) & 0x7fffffffu;
  if (bits > 0x7f800000u) return uvec4(1u, 0u, 0u, 0u);
  if (bits == 0x7f800000u) return v > 0.0 ? uvec4(0u, 1u, 0u, 0u) : uvec4(0u, 0u, 1u, 0u);
  return uvec4(0u, 0u, 0u, v < 0.0 ? 1u : 0u);
}
