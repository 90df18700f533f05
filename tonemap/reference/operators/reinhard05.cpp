// Reinhard & Devlin 2005, "Dynamic range reduction inspired by photoreceptor physiology",
// Eq. 1-6 on luminance (no chromatic adaptation, c = 0: a global curve of L alone; colour is
// the project's colour recovery): V = L / (L + (f I_a)^m), I_a = l L + (1 - l) L_av, the
// contrast m from the image's key, then stretched so that the frame's darkest and brightest
// non-black luminances span [0, 1], as the paper's normalisation.
#include <algorithm>
#include <array>
#include <cmath>

#include "operator_files.hpp"

namespace tonemap::operators {

namespace {

const std::array<OperatorParameter, 2> kParameters = {{
    {"reinhard05-brightness", "Reinhard-Devlin intensity f': f = exp(-f'), higher is darker", 0.0,
     Bounds{-8.0, 8.0, false, false}},
    {"reinhard05-light", "Reinhard-Devlin light adaptation l: 1 per pixel, 0 the frame's mean",
     0.75, Bounds{0.0, 1.0, false, false}},
}};

class Reinhard05 final : public GlobalOperator {
 public:
  Reinhard05(double brightness, double light) : f_(std::exp(-brightness)), light_(light) {}

  void prepare(const FrameStatistics& frame, double, bool) override {
    mean_ = frame.mean;
    // The key k (Eq. 5) from log luminances; the darkest non-black one, as log 0 has no key.
    const double log_max = std::log(std::max(frame.max, 1e-300));
    const double log_min = std::log(std::max(frame.min_positive, 1e-300));
    const double key =
        log_max > log_min ? (log_max - std::log(frame.log_average)) / (log_max - log_min) : 0.0;
    m_ = 0.3 + 0.7 * std::pow(std::clamp(key, 0.0, 1.0), 1.4);  // Eq. 6
    low_ = 0.0;
    span_ = 1.0;
    if (frame.max > frame.min_positive && frame.min_positive > 0) {
      low_ = response(frame.min_positive);
      span_ = response(frame.max) - low_;
      if (!(span_ > 0)) {
        low_ = 0.0;
        span_ = 1.0;
      }
    }
  }

  double display(double lw) const override {
    if (!(lw > 0)) return 0.0;
    return std::max(0.0, (response(finite_luminance(lw)) - low_) / span_);
  }

 private:
  double response(double l) const {
    const double adaptation = light_ * l + (1.0 - light_) * mean_;
    return l / (l + std::pow(f_ * adaptation, m_));
  }

  double f_, light_;
  double mean_ = 0.0, m_ = 1.0, low_ = 0.0, span_ = 1.0;
};

}  // namespace

const OperatorInfo& reinhard05_info() {
  static const OperatorInfo info{"reinhard05", "Reinhard & Devlin 2005, photoreceptor model", false,
                                 kParameters};
  return info;
}

std::unique_ptr<GlobalOperator> make_reinhard05(const OperatorValues& values) {
  const OperatorInfo& info = reinhard05_info();
  return std::make_unique<Reinhard05>(parameter_value(info, "reinhard05-brightness", values),
                                      parameter_value(info, "reinhard05-light", values));
}

}  // namespace tonemap::operators
