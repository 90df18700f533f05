// Stores into the local operator's buffers (scaled luminance, blurs, pyramid levels).
// Rounds to the nearest half-precision value (11 significant bits) before an fp16 store:
// drivers may convert by truncation (llvmpipe does), which doubles the storage error. A
// value already representable in half is stored exactly by either conversion.
#ifdef ROUND_TO_HALF
// Compiled per storage (ProgramVariants: the multiscale blurs, the scaled luminance): no
// branch at run time, four values at once.
vec4 storage_round4(vec4 v) {
#if ROUND_TO_HALF
  uvec4 bits = floatBitsToUint(v);
  uvec4 kept = (bits + 0x00000fffu + ((bits >> 13u) & 1u)) & ~uvec4(0x00001fffu);
  vec4 denormal = round(v * 16777216.0) / 16777216.0;  // half denormals: step 2^-24
  return mix(uintBitsToFloat(kept), denormal, lessThan(abs(v), vec4(6.103515625e-05)));
#else
  return v;
#endif
}

float storage_round(float v) { return storage_round4(vec4(v)).x; }
#else
uniform bool u_round_to_half;

float storage_round(float v) {
  if (!u_round_to_half) return v;
  if (abs(v) < 6.103515625e-05) return round(v * 16777216.0) / 16777216.0;  // half denormals: step 2^-24
  // Keep 10 of float's 23 mantissa bits, rounding half to even; a carry moves the exponent.
  uint bits = floatBitsToUint(v);
  bits = (bits + 0x00000fffu + ((bits >> 13u) & 1u)) & ~0x00001fffu;
  return uintBitsToFloat(bits);
}
#endif
