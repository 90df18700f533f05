// The gamut stage (reference/gamut.cpp, docs/shim.md "8-bit programs"): a display colour with a
// channel past 1 brought into range. GAMUT 1: divided by its largest channel (hue and
// saturation kept); 2: moved towards grey of its own Rec. 709 luminance Y until its largest
// channel is 1, C' = Y + t (C - Y), t = (1 - Y) / (max - Y) (hue and luminance kept), white
// where Y >= 1. Colours in range pass unchanged; GAMUT 0 (clip) leaves it to the encoding.
vec3 fit_gamut(vec3 rgb) {
  float largest = max(rgb.r, max(rgb.g, rgb.b));
  if (!(largest > 1.0)) return rgb;
#if GAMUT == 1
  return rgb / largest;
#else
  float y = luminance(rgb);
  if (y >= 1.0) return vec3(1.0);
  return vec3(y) + (1.0 - y) / (largest - y) * (rgb - vec3(y));
#endif
}
