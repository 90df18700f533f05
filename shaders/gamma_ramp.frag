// The gamma-ramp pass (reference/gamma_ramp.cpp): the program's frame read through the gamma
// ramp it set for its screen, in the frame's own encoding, before any other pass reads it.
// INPUT_SRGB 1: display values, read through the ramp; 0: linear radiance, encoded to sRGB
// (extended past 1), read through it and decoded again.
uniform sampler2D u_source;
uniform sampler2D u_ramp;  // size x 1: the entries over 65535, (r, g, b, 0)
uniform int u_size;
layout(location = 0) out vec4 o_color;

// Between entries, linear; past 1, the value at 1 times v; negative and non-finite values
// pass as they are (selects, not branches).
float ramp_at(int channel, float v) {
  float position = clamp(v, 0.0, 1.0) * float(u_size - 1);
  int i = min(int(position), u_size - 2);
  float lo = texelFetch(u_ramp, ivec2(i, 0), 0)[channel];
  float hi = texelFetch(u_ramp, ivec2(i + 1, 0), 0)[channel];
  float last = texelFetch(u_ramp, ivec2(u_size - 1, 0), 0)[channel];
  float r = v >= 1.0 ? last * v : mix(lo, hi, position - float(i));
  bool keep = !(v >= 0.0) || (floatBitsToUint(v) & 0x7fffffffu) >= 0x7f800000u;
  return keep ? v : r;
}

vec3 ramp_rgb(vec3 c) { return vec3(ramp_at(0, c.r), ramp_at(1, c.g), ramp_at(2, c.b)); }

void main() {
  vec4 c = texelFetch(u_source, ivec2(gl_FragCoord.xy), 0);
#if INPUT_SRGB
  o_color = vec4(ramp_rgb(c.rgb), c.a);
#else
  bvec3 low = lessThanEqual(c.rgb, vec3(0.0031308));
  vec3 e = mix(1.055 * pow(max(c.rgb, vec3(0.0)), vec3(1.0 / 2.4)) - 0.055, 12.92 * c.rgb, low);
  e = mix(e, c.rgb, isnan(c.rgb));
  vec3 r = ramp_rgb(e);
  bvec3 low_r = lessThanEqual(r, vec3(0.04045));
  vec3 d = mix(pow(max((r + 0.055) / 1.055, vec3(0.0)), vec3(2.4)), r / 12.92, low_r);
  o_color = vec4(mix(d, c.rgb, isnan(r)), c.a);
#endif
}
