// Drago, Myszkowski, Annen & Chiba 2003, "Adaptive logarithmic mapping for displaying high
// contrast scenes", Eq. 4: a logarithm whose base moves from 2 to 10 with luminance, steered
// by the bias b. World luminance is normalised by the log-average, as in the paper's Sec. 3.
#include <algorithm>
#include <array>
#include <cmath>

#include "operator_files.hpp"

namespace tonemap::operators {

namespace {

const std::array<OperatorParameter, 2> kParameters = {{
    {"drago03-bias", "Drago's bias b: lower keeps more contrast in the darks", 0.85,
     Bounds{0.5, 1.0, false, false}},
    {"drago03-ld-max",
     "Drago's display white Ld_max in cd/m2 (the result is Ld_max / 100 at white)", 100.0,
     Bounds{0.0, 1e6, true, false}},
}};

class Drago03 final : public GlobalOperator {
 public:
  Drago03(double bias, double ld_max)
      : exponent_(std::log(bias) / std::log(0.5)), ld_scale_(ld_max / 100.0) {}

  void prepare(const FrameStatistics& frame, double, bool) override {
    adaptation_ = frame.log_average;
    max_ = frame.max / adaptation_;  // L_wmax / L_wa
  }

  double display(double lw) const override {
    if (!(max_ > 0) || !(lw > 0)) return 0.0;
    // Beyond the frame's largest luminance (a sampled frame's pixels may be) Eq. 4 would bend
    // back down; it stays at its value there, the display's white.
    const double l = std::min(finite_luminance(lw) / adaptation_, max_);
    const double base = std::log(2.0 + 8.0 * std::pow(l / max_, exponent_));
    // Over ranges beyond about 1e9:1 Eq. 4 passes the display's white below L_max and comes
    // back to it at L_max (1e11 of 1e12 gives 1.11): the display shows at most its white.
    return std::min(ld_scale_ / std::log10(max_ + 1.0) * std::log1p(l) / base, ld_scale_);
  }

 private:
  double exponent_;  // log(b) / log(0.5)
  double ld_scale_;  // Ld_max / 100
  double adaptation_ = 1.0;
  double max_ = 0.0;
};

}  // namespace

const OperatorInfo& drago03_info() {
  static const OperatorInfo info{"drago03", "Drago et al. 2003, adaptive logarithmic mapping",
                                 false, kParameters};
  return info;
}

std::unique_ptr<GlobalOperator> make_drago03(const OperatorValues& values) {
  const OperatorInfo& info = drago03_info();
  return std::make_unique<Drago03>(parameter_value(info, "drago03-bias", values),
                                   parameter_value(info, "drago03-ld-max", values));
}

}  // namespace tonemap::operators
