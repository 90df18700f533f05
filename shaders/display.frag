// The frame's last pass: Ld from the global operator (Eq. 3, 4) or from the local operator's
// V_m (Eq. 5), colour recovery (Eq. 6) and the output encoding. Three stages in one pass, so
// that the frame is read and written once; each is a function of its own file. Compiled for
// each configuration a frame uses (gpu/display.cpp defines these), with no branch on
// parameters left at run time (a CPU rasteriser pays for those on every pixel):
//   LOCAL       1: V_m from the local operator; 2: selected here from the multiscale blurs
//               (ZONES of them; MANUAL_BILINEAR where their format is not filterable);
//               0: the global operator
//   CURVE       1: Ld from a sampled operator's fitted curve (gpu/sampled_operator.cpp), a
//               table uniform in ln Lw (LOCAL 0, WHITE_MODE 0)
//   BLOCKS      1 (zones = auto): only unsettled 8x8 blocks take V_m, the others V = L
//   WHITE_MODE  0: no burn-out; 1: white = the frame's max (scaled); 2: u_white
//   SATURATION  0: grey Ld; 1: chromaticity kept (C / Lw Ld); 2: (C / Lw)^u_saturation Ld
//   OUTPUT      0: linear; 1: sRGB 8-bit; 2: the same dithered; 3: (Ld, Lw, 0, 1)
//   INPUT_SRGB  1: the frame holds sRGB-encoded display values, decoded first
//   INPUT_EXPAND 1: 8-bit display values, expanded to radiance (frame_input.glsl)
//   GAMUT       0: channels past 1 left to the encoding (clipped); 1: scaled; 2: desaturated
//               (gamut.glsl)
//   LOG_DOMAIN  1 (SATURATION 2, sRGB output, GAMUT 0): colour recovery and the encoding in
//               the log domain (color_recovery_log2), the sRGB decode giving log2 C directly
// The adaptation state's scales come from the vertex shader (fullscreen.vert, VERTEX_STATE),
// flat: a fetch and a division a vertex instead of a pixel.
#include "frame_input.glsl"
#include "global_operator.glsl"
#include "color_recovery.glsl"
#include "encode.glsl"
#if GAMUT
#include "gamut.glsl"
#endif
uniform sampler2D u_input;
flat in vec2 v_scales;  // (a / L̄w capped at the largest lift, times max Lw): fullscreen.vert
uniform float u_largest_finite;
#if LOCAL == 1
uniform sampler2D u_selection;  // (V_m, 1)
#elif LOCAL == 2
uniform sampler2D u_level0;  // the small scales' V at full resolution (gpu/gaussian_packed.cpp)
uniform sampler2D u_level1;  // the middle ones' at half resolution
uniform sampler2D u_level2;  // the large ones' at a quarter
uniform float u_sharpening[ZONES];  // 2^phi a / s_i^2
uniform float u_epsilon;
#endif
#if LOCAL
uniform float u_storage_max;  // the local buffers' largest value: L as the blurs saw it
#if BLOCKS
uniform sampler2D u_unsettled;  // one texel per 8x8 block, 1 where V_m holds
#endif
#endif
#if WHITE_MODE == 2
uniform float u_white;
#endif
#if CURVE
uniform sampler2D u_curve;  // (Ld at point i, Ld at point i + 1) at texel i of kCurveSide^2
                            // points uniform in ln Lw, row by row
uniform vec4 u_curve_range;  // (ln Lw of the first point, points per unit of ln Lw, Lw at the
                             // first point, Ld there)
uniform vec2 u_curve_ends;   // (Ld at Lw = 0, Ld from the last point on)
const int kCurveShift = 6;
const int kCurveSide = 1 << kCurveShift;  // SampledOperatorStage::kTableSide
const float kCurveLast = float(kCurveSide * kCurveSide - 1);

// Both points in one fetch a pixel, not two (docs/operators.md, "Cost on the GPU").
vec2 curve_points(int i) {
  return texelFetch(u_curve, ivec2(i & (kCurveSide - 1), i >> kCurveShift), 0).xy;
}

// tonemap::ToneCurve::evaluate through its uniform table: linear in Lw below the first point,
// constant beyond the last, and between points linear in Ld: the curve is linear in
// ln(Ld + 1e-4) between its knots, which a 1/4095 of its range departs from by at most
// (step^2 / 8) times its curvature there, below 1e-5 relative (an exp a pixel saved).
float curve_display(float lw) {
  if (!(lw > 0.0)) return u_curve_ends.x;
  float t = (log(lw) - u_curve_range.x) * u_curve_range.y;
  if (t <= 0.0) return u_curve_ends.x + (u_curve_range.w - u_curve_ends.x) * (lw / u_curve_range.z);
  if (!(t < kCurveLast)) return u_curve_ends.y;
  int i = int(t);
  vec2 ab = curve_points(i);
  return mix(ab.x, ab.y, t - float(i));
}
#endif
#if SATURATION == 2
uniform float u_saturation;
#endif
#if OUTPUT == 2
uniform uint u_seed;
#endif
layout(location = 0) out vec4 o_color;

#if LOCAL == 2
// Level k's texel under pixel p, bilinearly (the pyramid's way back: texel centres aligned).
vec4 level_at(sampler2D level, ivec2 p, float factor) {
#if MANUAL_BILINEAR
  vec2 u = (vec2(p) + 0.5) / factor - 0.5;
  ivec2 last = textureSize(level, 0) - 1;
  ivec2 i0 = ivec2(floor(u));
  vec2 f = u - vec2(i0);
  ivec2 a = clamp(i0, ivec2(0), last), b = clamp(i0 + 1, ivec2(0), last);
  vec4 top = mix(texelFetch(level, a, 0), texelFetch(level, ivec2(b.x, a.y), 0), f.x);
  vec4 bottom = mix(texelFetch(level, ivec2(a.x, b.y), 0), texelFetch(level, b, 0), f.x);
  return mix(top, bottom, f.y);
#else
  return texture(level, ((vec2(p) + 0.5) / factor) / vec2(textureSize(level, 0)));
#endif
}

// Eq. 4, 5 over the ZONES blurs at p: V_m of the first scale whose activity exceeds epsilon
// (else the largest), and the largest scale's V.
void select_zone(ivec2 p, out float vm, out float largest) {
  // Each zone's level and channel (gpu/gaussian_packed.cpp).
  const int kLevel[ZONES] = int[ZONES](ZONE_LEVELS);
  const int kChannel[ZONES] = int[ZONES](ZONE_CHANNELS);
  vec4 levels[LEVELS];
  levels[0] = texelFetch(u_level0, p, 0);
#if LEVELS > 1
  levels[1] = level_at(u_level1, p, 2.0);
#endif
#if LEVELS > 2
  levels[2] = level_at(u_level2, p, 4.0);
#endif
  float v[ZONES];
  for (int i = 0; i < ZONES; ++i) v[i] = levels[kLevel[i]][kChannel[i]];
  vm = v[ZONES - 1];
  for (int i = ZONES - 2; i >= 0; --i) {
    float activity = (v[i] - v[i + 1]) / (u_sharpening[i] + v[i]);
    if (abs(activity) > u_epsilon) vm = v[i];
  }
  largest = v[ZONES - 1];
}
#endif

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 texel = texelFetch(u_input, p, 0);
#if LOG_DOMAIN && INPUT_SRGB && !INPUT_EXPAND
  vec3 encoded = sanitize_rgb(texel.rgb, u_largest_finite);
  vec3 log_c = srgb_decoded_log2(encoded);
  vec3 c = srgb_decoded_from_log2(encoded, log_c, u_largest_finite);
#else
  vec3 c = frame_input(texel.rgb, u_largest_finite);
#if LOG_DOMAIN
  vec3 log_c = log2(max(c, vec3(1.175494351e-38)));
#endif
#endif
  float scale = v_scales.x;
  float lw = luminance(c);
  float l = scale * lw;
#if CURVE
  float ld = curve_display(lw);
#elif WHITE_MODE == 1
  float ld = global_operator(l, true, v_scales.y, u_largest_finite);
#elif WHITE_MODE == 2
  float ld = global_operator(l, true, u_white, u_largest_finite);
#else
  float ld = global_operator(l, false, 0.0, u_largest_finite);
#endif
#if LOCAL
  // Locally, L is taken as the blurs stored it (clamped to the largest fp16 value in fp16
  // storage), so that a spike beyond it keeps the reference's ratio L / (1 + V).
#if BLOCKS
  bool local = texelFetch(u_unsettled, p / 8, 0).x > 0.5;
#else
  const bool local = true;
#endif
#if LOCAL == 2
  float vm, largest;
  select_zone(p, vm, largest);
#else
  float vm = texelFetch(u_selection, p, 0).x;
#endif
  if (local && finite(l)) ld = min(l, u_storage_max) / (1.0 + vm);
#endif
#if LOG_DOMAIN
  vec3 log_rgb = color_recovery_log2(log_c, c, lw, ld, u_saturation);
#elif SATURATION == 0
  vec3 rgb = lw > 0.0 ? vec3(min(ld, u_largest_finite)) : vec3(0.0);
#elif SATURATION == 1
  vec3 rgb = color_recovery_linear(c, lw, ld, u_largest_finite);
#else
  vec3 rgb = color_recovery(c, lw, ld, u_saturation, u_largest_finite);
#endif
#if GAMUT && OUTPUT != 3 && !LOG_DOMAIN
  rgb = fit_gamut(rgb);
#endif
  float alpha = sanitize_sample(texel.a, u_largest_finite);
#if LOG_DOMAIN && OUTPUT == 2
  o_color = vec4(quantize_srgb8(srgb255_from_log2(log_rgb), p, true, u_seed), clamp(alpha, 0.0, 1.0));
#elif LOG_DOMAIN
  o_color = vec4(quantize_srgb8(srgb255_from_log2(log_rgb), p, false, 0u), clamp(alpha, 0.0, 1.0));
#elif OUTPUT == 0
  o_color = vec4(rgb, alpha);
#elif OUTPUT == 3 && LOCAL == 2
  o_color = vec4(ld, lw, vm, largest);
#elif OUTPUT == 3
  o_color = vec4(ld, lw, 0.0, 1.0);
#elif OUTPUT == 2
  o_color = vec4(encode_srgb8(rgb, p, true, u_seed), clamp(alpha, 0.0, 1.0));
#else
  o_color = vec4(encode_srgb8(rgb, p, false, 0u), clamp(alpha, 0.0, 1.0));
#endif
}
