// A 32-bit integer hash (Wellons' lowbias32), the reference's (reference/encode.cpp): dither
// noise and the log-average's sample positions.
uint hash32(uint x) {
  x ^= x >> 16u; x *= 0x7feb352du; x ^= x >> 15u; x *= 0x846ca68bu; x ^= x >> 16u;
  return x;
}
