// Tumblin, Hodgins & Guenter 1999, "Two methods for display of high contrast images", the
// revised Tumblin-Rushmeier operator: L_d = m L_da (L_w / L_wa)^(gamma_w / gamma_d), after
// Stevens' brightness power law gamma(L) (1.855 + 0.4 log10(L + 2.3e-5) up to 100 cd/m2, 2.655
// above), m = C_max^((gamma_wd - 1) / 2), gamma_wd = gamma_w / (1.855 + 0.4 log10 L_da).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "operator_files.hpp"

namespace tonemap::operators {

namespace {

const std::array<OperatorParameter, 4> kParameters = {{
    {"tumblin99-scale", "cd/m2 of one unit of the input (its luminance calibration)", 1.0,
     Bounds{0.0, 1e30, true, false}},
    {"tumblin99-ld-a", "Tumblin's display adaptation luminance L_da in cd/m2", 20.0,
     Bounds{0.0, 1e6, true, false}},
    {"tumblin99-ld-max", "Tumblin's display white in cd/m2 (the result is L_d / this)", 100.0,
     Bounds{0.0, 1e6, true, false}},
    {"tumblin99-c-max", "Tumblin's largest display contrast C_max", 100.0,
     Bounds{1.0, 1e6, false, false}},
}};

double stevens_gamma(double l) {
  return l > 100.0 ? 2.655 : 1.855 + 0.4 * std::log10(l + 2.3e-5);
}

class Tumblin99 final : public GlobalOperator {
 public:
  Tumblin99(double scale, double ld_a, double ld_max, double c_max)
      : scale_(scale), ld_a_(ld_a), ld_max_(ld_max), c_max_(c_max) {}

  void prepare(const FrameStatistics& frame, double, bool) override {
    world_adaptation_ = scale_ * frame.log_average;
    const double gamma_w = stevens_gamma(world_adaptation_);
    const double gamma_d = stevens_gamma(ld_a_);
    const double gamma_wd = gamma_w / (1.855 + 0.4 * std::log10(ld_a_));
    // gamma(0) = 1.855 + 0.4 log10(2.3e-5) = -0.0003: on a black frame the exponent would be
    // negative and the curve fall; it stops at 0 (a constant curve) instead.
    exponent_ = std::max(0.0, gamma_w / gamma_d);
    factor_ = std::pow(c_max_, (gamma_wd - 1.0) / 2.0) * ld_a_ / ld_max_;
  }

  double display(double lw) const override {
    if (!(lw > 0)) return 0.0;
    const double ratio = scale_ * finite_luminance(lw) / world_adaptation_;
    return std::min(factor_ * std::pow(ratio, exponent_),
                    double{std::numeric_limits<float>::max()});
  }

 private:
  double scale_, ld_a_, ld_max_, c_max_;
  double world_adaptation_ = 1.0, exponent_ = 1.0, factor_ = 1.0;
};

}  // namespace

const OperatorInfo& tumblin99_info() {
  static const OperatorInfo info{"tumblin99", "Tumblin et al. 1999, revised Tumblin-Rushmeier",
                                 false, kParameters};
  return info;
}

std::unique_ptr<GlobalOperator> make_tumblin99(const OperatorValues& values) {
  const OperatorInfo& info = tumblin99_info();
  return std::make_unique<Tumblin99>(parameter_value(info, "tumblin99-scale", values),
                                     parameter_value(info, "tumblin99-ld-a", values),
                                     parameter_value(info, "tumblin99-ld-max", values),
                                     parameter_value(info, "tumblin99-c-max", values));
}

}  // namespace tonemap::operators
