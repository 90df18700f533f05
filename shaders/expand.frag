// The expand pass (reference/expand.cpp, docs/shim.md "8-bit programs"): a program's display
// values expanded into radiance before any other pass reads the frame, by Banterle et al.
// 2006's inverse of Reinhard's curve with white W, scaled to the peak. Each channel sanitised
// and clamped to [0, 1] (the inverse's domain), decoded where INPUT_SRGB, then multiplied by
// Lw / Ld = (peak / W) 2 / (sqrt((1 - Ld)^2 + 4 Ld / W^2) + 1 - Ld): the root without the
// cancellation of its textbook form, finite at Ld = 0.
#include "luminance.glsl"
uniform sampler2D u_source;
uniform float u_peak_over_white;
uniform float u_inverse_white_squared;  // 1 / W^2
layout(location = 0) out vec4 o_color;

float expansion_ratio(float ld) {
  float rest = 1.0 - ld;
  return u_peak_over_white * 2.0 / (sqrt(rest * rest + 4.0 * ld * u_inverse_white_squared) + rest);
}

void main() {
  vec4 t = texelFetch(u_source, ivec2(gl_FragCoord.xy), 0);
  vec3 c = min(sanitize_rgb(t.rgb, 1.0), vec3(1.0));
#if INPUT_SRGB
  c = srgb_decoded_input(c, 1.0);
#endif
  o_color = vec4(c * expansion_ratio(min(luminance(c), 1.0)), sanitize_sample(t.a, 3.402823466e38));
}
