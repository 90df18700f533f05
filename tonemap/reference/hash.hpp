// The reference's one integer hash (Wellons' lowbias32): dither noise and the random sample
// positions are functions of it that GLSL computes the same way (shaders/hash.glsl).
#pragma once

#include <cstdint>

namespace tonemap {

inline std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

}  // namespace tonemap
