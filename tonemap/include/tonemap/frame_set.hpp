// A set of frame numbers as "0,5,10-20,100-" (closed and open ranges) or "all": which frames
// the shim captures (HDRSHIM_CAPTURE_FRAMES).
#pragma once

#include <string_view>
#include <utility>
#include <vector>

namespace tonemap {

class FrameSet {
 public:
  static constexpr std::string_view kSyntax =
      "frame numbers and ranges like 0,5,10-20,100-, or all";
  static FrameSet all() { return FrameSet({{0, -1}}); }
  // Items are a frame number N, a range N-M (M >= N) or an open range N-, comma-separated,
  // none empty; numbers are digits only, up to 2^63 - 1. Throws ParameterError.
  static FrameSet parse(std::string_view text);
  bool contains(long long frame) const;

 private:
  explicit FrameSet(std::vector<std::pair<long long, long long>> ranges)
      : ranges_(std::move(ranges)) {}
  std::vector<std::pair<long long, long long>> ranges_;  // last = -1: open
};

}  // namespace tonemap
