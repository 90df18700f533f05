// Reinhard et al. 2002, the global photographic operator (Eq. 1-4): the existing reference
// stages (global_display, White), as a black box of the operator framework.
#include <limits>

#include "operator_files.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::operators {

namespace {

class Reinhard02 final : public GlobalOperator {
 public:
  explicit Reinhard02(const ToneMapParams& params) : key_(params.key), white_mode_(params.white) {}

  void prepare(const FrameStatistics& frame, double, bool) override {
    scale_ = key_ / frame.log_average;  // Eq. 2
    // resolve_white on the frame's largest L: scaling is monotone, so max(L) = max(Lw) scale.
    white_ = resolve_white(white_mode_, Plane(1, 1, 1, frame.max * scale_));
  }

  double display(double lw) const override {
    return global_display(finite_luminance(lw) * scale_, white_);
  }

 private:
  double key_;
  White white_mode_;
  double scale_ = 1.0;
  double white_ = std::numeric_limits<double>::infinity();
};

}  // namespace

const OperatorInfo& reinhard02_info() {
  // key and white are the existing operator's (--key, --white; docs/parameters.md).
  static const OperatorInfo info{
      "reinhard02", "Reinhard et al. 2002, global photographic operator", false, {}};
  return info;
}

std::unique_ptr<GlobalOperator> make_reinhard02(const ToneMapParams& params) {
  return std::make_unique<Reinhard02>(params);
}

}  // namespace tonemap::operators
