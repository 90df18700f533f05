#include "frame_pattern.hpp"

#include <cctype>
#include <cstdio>
#include <stdexcept>

namespace hdrtm {

FramePattern::FramePattern(std::string pattern) {
  std::string* out = &prefix_;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      *out += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      *out += '%';
      ++i;
      continue;
    }
    size_t j = i + 1;
    if (j < pattern.size() && pattern[j] == '0') {
      zero_pad_ = true;
      ++j;
    }
    if (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])))
      width_ = pattern[j++] - '0';
    if (j >= pattern.size() || pattern[j] != 'd' || numbered_) {
      throw std::invalid_argument("output pattern '" + pattern +
                                  "': use exactly one %d, %Nd or %0Nd for the frame number");
    }
    numbered_ = true;
    out = &suffix_;
    i = j;
  }
}

std::string FramePattern::name(long long frame) const {
  if (!numbered_) return prefix_;
  char digits[32];
  std::snprintf(digits, sizeof digits, zero_pad_ ? "%0*lld" : "%*lld", width_, frame);
  return prefix_ + digits + suffix_;
}

}  // namespace hdrtm
