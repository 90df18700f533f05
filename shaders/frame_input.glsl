// The program's frame as radiance, what every pass that reads it does first (docs/shim.md
// "8-bit programs"): linear radiance sanitised; or sRGB-encoded display values decoded; or,
// with INPUT_EXPAND, 8-bit display values expanded by Banterle et al. 2006's inverse of
// Reinhard's curve with white W, scaled to the peak (reference/expand.cpp): each channel
// sanitised (+Inf: display white), its part up to 1 (the inverse's domain) decoded where
// INPUT_SRGB and its part past 1 (over-bright lighting, a texture pack's radiance) added
// linearly, then multiplied by Lw / Ld = (peak / W) 2 / (sqrt((1 - Ld)^2 + 4 Ld / W^2) + 1 -
// Ld) at Ld clamped to 1, the root without the cancellation of its textbook form, finite at
// Ld = 0. Every reader computes it instead of one pass writing the expanded frame: a few
// operations a pixel against a full-screen pass, and the expanded values never rounded to the
// storage precision.
#include "luminance.glsl"
uniform float u_peak_over_white;
uniform float u_inverse_white_squared;  // 1 / W^2

float expansion_ratio(float ld) {
  float rest = 1.0 - ld;
  return u_peak_over_white * 2.0 / (sqrt(rest * rest + 4.0 * ld * u_inverse_white_squared) + rest);
}

vec3 expanded_input(vec3 raw, bool srgb) {
  vec3 s = sanitize_rgb(raw, 1.0);
  vec3 c = min(s, vec3(1.0));
  if (srgb) c = srgb_decoded_input(c, 1.0);
  c += max(s - 1.0, vec3(0.0));
  // At most the largest float: an fp32 frame's values past white times the peak could overflow.
  return min(c * expansion_ratio(min(luminance(c), 1.0)), vec3(uintBitsToFloat(0x7f7fffffu)));
}

#ifdef INPUT_SRGB
// The fragment passes, compiled per encoding (INPUT_SRGB) and expansion (INPUT_EXPAND).
vec3 frame_input(vec3 raw, float largest_finite) {
#if INPUT_EXPAND
  return expanded_input(raw, INPUT_SRGB != 0);
#elif INPUT_SRGB
  return srgb_decoded_input(raw, largest_finite);
#else
  return sanitize_rgb(raw, largest_finite);
#endif
}
#else
// The compute pass, one program for all: the same by uniforms.
uniform bool u_input_expand;
vec3 frame_input(vec3 raw, float largest_finite) {
  return u_input_expand ? expanded_input(raw, u_input_srgb) : linear_input(raw, largest_finite);
}
#endif
