// Output names of a sequence: a printf-style pattern with one integer conversion.
#pragma once

#include <string>

namespace hdrtm {

class FramePattern {
 public:
  // Accepts exactly one of %d, %Nd or %0Nd (N < 10) plus any %% escapes; throws
  // std::invalid_argument otherwise. A pattern with no conversion is a plain name.
  explicit FramePattern(std::string pattern);

  bool numbered() const { return numbered_; }
  std::string name(long long frame) const;

 private:
  std::string prefix_, suffix_;
  int width_ = 0;
  bool zero_pad_ = false;
  bool numbered_ = false;
};

}  // namespace hdrtm
