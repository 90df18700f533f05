// What every stage does to an input sample, in the form the compiler vectorises: no branches,
// no calls.
#pragma once

#include <limits>

namespace tonemap::cpu {

inline constexpr float kFloatMax = std::numeric_limits<float>::max();

// sanitize_sample of the reference: NaN, -Inf and negatives become 0, +Inf the largest float
// (a NaN fails the first comparison).
inline float sanitized(float value) {
  const float positive = value > 0.0f ? value : 0.0f;
  return positive <= kFloatMax ? positive : kFloatMax;
}

// pixel_luminance of the reference: Rec. 709 in double, in its order, of sanitised channels.
inline double luminance_of(const float* rgb) {
  return 0.2126 * static_cast<double>(sanitized(rgb[0])) +
         0.7152 * static_cast<double>(sanitized(rgb[1])) +
         0.0722 * static_cast<double>(sanitized(rgb[2]));
}

}  // namespace tonemap::cpu
