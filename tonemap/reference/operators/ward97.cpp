// Ward Larson, Rushmeier & Piatko 1997, "A visibility matching tone reproduction operator for
// high dynamic range scenes", Sec. 4: histogram adjustment with the linear ceiling (Eq. 4-8).
// The display brightness B_de = log L_dmin + (log L_dmax - log L_dmin) P(B_w), P the cumulative
// histogram of log world luminance, after trimming every bin above the ceiling that keeps
// contrast at most a linear mapping's. The human-contrast-sensitivity ceiling (Sec. 5) and the
// foveal downsampling are not part of it: the framework's samples take the foveal image's place.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "operator_files.hpp"

namespace tonemap::operators {

namespace {

const std::array<OperatorParameter, 3> kParameters = {{
    {"ward97-bins", "Ward's histogram bins over the frame's log luminance range", 100.0,
     Bounds{2.0, 100000.0, false, false}, true},
    {"ward97-ld-min", "Ward's display black L_dmin in cd/m2", 1.0, Bounds{0.0, 1e6, true, false}},
    {"ward97-ld-max", "Ward's display white L_dmax in cd/m2 (the result is L_d / L_dmax)", 100.0,
     Bounds{0.0, 1e6, true, false}},
}};

// The paper's tolerance on the trimmed count: 2.5 % of the samples.
constexpr double kTolerance = 0.025;

class Ward97 final : public GlobalOperator {
 public:
  Ward97(int bins, double ld_min, double ld_max)
      : bins_(bins), log_ld_min_(std::log(ld_min)), log_ld_max_(std::log(ld_max)) {}

  void prepare(const FrameStatistics& frame, double, bool) override {
    cumulative_.clear();
    max_ = frame.max;
    log_min_ = std::log(std::max(frame.min_positive, 1e-300));
    const double log_max = std::log(std::max(frame.max, 1e-300));
    const double world_range = log_max - log_min_;
    const double display_range = log_ld_max_ - log_ld_min_;
    // A frame that fits the display (or has no positive luminance) is mapped linearly (Sec. 4.3:
    // the ceiling leaves its histogram as it is, and the linear map is what it bounds).
    if (!(frame.min_positive > 0) || !(world_range > display_range)) return;
    bin_width_ = world_range / bins_;
    std::vector<double> count(static_cast<size_t>(bins_), 0.0);
    for (double l : frame.luminance) {
      if (!(l > 0)) continue;
      const int b = std::min(bins_ - 1, static_cast<int>((std::log(l) - log_min_) / bin_width_));
      count[static_cast<size_t>(std::max(b, 0))] += 1.0;
    }
    double total = 0.0;
    for (double c : count) total += c;
    const double tolerance = kTolerance * total;
    // Eq. 8's loop: trim to the ceiling f(b) <= T db / (log L_dmax - log L_dmin) of the current
    // total T until less than the tolerance is trimmed.
    for (;;) {
      if (total < tolerance) return;  // no histogram can satisfy it: linear
      const double ceiling = total * bin_width_ / display_range;
      double trimmed = 0.0;
      for (double& c : count) {
        if (c > ceiling) {
          trimmed += c - ceiling;
          c = ceiling;
        }
      }
      total -= trimmed;
      if (trimmed <= tolerance) break;
    }
    cumulative_.assign(count.size() + 1, 0.0);
    for (size_t i = 0; i < count.size(); ++i)
      cumulative_[i + 1] = cumulative_[i] + count[i] / total;
  }

  double display(double lw) const override {
    if (!(lw > 0)) return 0.0;
    const double l = finite_luminance(lw);
    if (cumulative_.empty()) {
      return max_ > 0 ? l / max_ : 0.0;  // L_dmax at the frame's largest L
    }
    // P(B_w), linear within a bin, so that the curve is continuous and monotone.
    const double position =
        std::clamp((std::log(l) - log_min_) / bin_width_, 0.0, static_cast<double>(bins_));
    const size_t b = std::min(static_cast<size_t>(position), static_cast<size_t>(bins_ - 1));
    const double p = cumulative_[b] +
                     (position - static_cast<double>(b)) * (cumulative_[b + 1] - cumulative_[b]);
    return std::exp(log_ld_min_ + (log_ld_max_ - log_ld_min_) * p - log_ld_max_);
  }

 private:
  int bins_;
  double log_ld_min_, log_ld_max_;
  double max_ = 0.0, log_min_ = 0.0, bin_width_ = 1.0;
  std::vector<double> cumulative_;  // P at each bin's lower edge, then 1
};

}  // namespace

const OperatorInfo& ward97_info() {
  static const OperatorInfo info{"ward97", "Ward Larson et al. 1997, histogram adjustment", false,
                                 kParameters};
  return info;
}

std::unique_ptr<GlobalOperator> make_ward97(const OperatorValues& values) {
  const OperatorInfo& info = ward97_info();
  const double ld_min = parameter_value(info, "ward97-ld-min", values);
  const double ld_max = parameter_value(info, "ward97-ld-max", values);
  if (!(ld_min < ld_max)) {
    throw ParameterError("--ward97-ld-min: " + shortest(ld_min) +
                         " is invalid (must be below --ward97-ld-max, " + shortest(ld_max) + ")");
  }
  return std::make_unique<Ward97>(static_cast<int>(parameter_value(info, "ward97-bins", values)),
                                  ld_min, ld_max);
}

}  // namespace tonemap::operators
