// Colour recovery (reference/color_recovery.cpp, docs/operator.md §7, Eq. 6):
// C_d = (C_w / L_w)^saturation * L_d per channel; black where L_w = 0. GLSL leaves pow(0, 0)
// undefined, so saturation 0 is grey Ld explicitly. C / Lw is taken from channels scaled by
// 2^-64 where Lw itself overflowed (channels near the largest float), so that the ratio stays
// the reference's. Each channel stops at the largest float: a burnt-out Ld times a factor
// above 1 would not.
vec3 color_recovery(vec3 c, float lw, float ld, float saturation, float largest_finite) {
  vec3 ratio = !finite(lw) ? (c * 5.421010862e-20) / luminance(c * 5.421010862e-20) : c / lw;
  vec3 chroma = saturation == 0.0 ? vec3(1.0) : pow(ratio, vec3(saturation));
  return lw > 0.0 ? min(chroma * ld, vec3(largest_finite)) : vec3(0.0);
}

// Saturation 1: the chromaticity kept, C / Lw Ld (no power).
vec3 color_recovery_linear(vec3 c, float lw, float ld, float largest_finite) {
  vec3 ratio = !finite(lw) ? (c * 5.421010862e-20) / luminance(c * 5.421010862e-20) : c / lw;
  return lw > 0.0 ? min(ratio * ld, vec3(largest_finite)) : vec3(0.0);
}

// Eq. 6 for an 8-bit sRGB output, in the log domain: log2 C_d = s (log2 C - log2 Lw) + log2 Ld,
// so that the power and the encoding's power are one exp2 (srgb255_from_log2) instead of two
// pow. `log_c` is log2 of the channels `c` (the sRGB decode gives it without a pow). Lw beyond
// float is taken from the channels scaled by 2^-64, as above. Black channels (C, Lw or Ld at 0)
// come out as -256, which every encoding takes to 0; the clamp to the largest float is the
// encoding's clamp to 1.
vec3 color_recovery_log2(vec3 log_c, vec3 c, float lw, float ld, float saturation) {
  bool overflowed = !finite(lw);
  float log_lw = log2(overflowed ? luminance(c * 5.421010862e-20) : lw) + (overflowed ? 64.0 : 0.0);
  vec3 log_d = saturation * (log_c - log_lw) + log2(max(ld, 1.175494351e-38));
  log_d = mix(log_d, vec3(-256.0), lessThanEqual(c, vec3(0.0)));
  return lw > 0.0 && ld > 0.0 ? log_d : vec3(-256.0);
}
