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
