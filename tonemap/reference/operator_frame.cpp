#include "tonemap/operator_frame.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tonemap/encode.hpp"
#include "tonemap/text_values.hpp"

namespace tonemap {

namespace {
constexpr int kGridPoints = 64;
// The samples' quantiles the curve is fitted to: the greedy fit measures every pair once per
// split of its segment, and with 16384 pairs it took 7-13 ms a frame on this machine; 4097
// evenly spaced order statistics (the darkest and brightest included) place the knots as well
// (docs/operators.md, "The curve").
constexpr size_t kFitQuantiles = 4097;
}  // namespace

void OperatorFrameOptions::validate() const {
  sampling.validate();
  if (segments < 1 || segments > kMaxSegments) {
    throw ParameterError("--segments: " + std::to_string(segments) +
                         " is invalid (out of range; expected an integer from 1 to " +
                         std::to_string(kMaxSegments) + ")");
  }
  if (!(std::isfinite(delta) && delta >= 0)) {
    throw ParameterError("--delta: " + shortest(delta) + " is invalid (expected a number >= 0)");
  }
  if (!(std::isfinite(saturation) && saturation >= 0)) {
    throw ParameterError("--saturation: " + shortest(saturation) +
                         " is invalid (expected a number >= 0)");
  }
}

DisplayError display_error(const Plane& exact, const Plane& test, double floor) {
  if (exact.pixels() != test.pixels() || exact.empty()) {
    throw std::invalid_argument("display_error: the planes differ in size or are empty");
  }
  DisplayError e;
  CompensatedSum sum, squares;
  size_t within = 0;
  for (size_t i = 0; i < exact.data.size(); ++i) {
    const double a = std::clamp(exact.data[i], 0.0, 1.0), b = std::clamp(test.data[i], 0.0, 1.0);
    const double relative = std::abs(b - a) / std::max(a, floor);
    sum.add(relative);
    squares.add(relative * relative);
    const double codes =
        std::abs(std::round(255.0 * srgb_encode(a)) - std::round(255.0 * srgb_encode(b)));
    if (codes <= 1.0) ++within;
    e.max_codes = std::max(e.max_codes, codes);
  }
  const double n = static_cast<double>(exact.data.size());
  e.mean_percent = 100.0 * sum.total() / n;
  e.rms_percent = 100.0 * std::sqrt(squares.total() / n);
  e.within_one_code = static_cast<double>(within) / n;
  return e;
}

ToneCurve fit_operator_curve(const operators::GlobalOperator& op, std::span<const double> samples,
                             double min_positive, double max, int segments) {
  if (samples.size() <= kFitQuantiles)  // fit_curve orders the pairs itself
    return fit_sorted_operator_curve(op, samples, min_positive, max, segments);
  std::vector<double> sorted(samples.begin(), samples.end());
  std::sort(sorted.begin(), sorted.end());
  return fit_sorted_operator_curve(op, sorted, min_positive, max, segments);
}

ToneCurve fit_sorted_operator_curve(const operators::GlobalOperator& op,
                                    std::span<const double> sorted_samples, double min_positive,
                                    double max, int segments) {
  std::vector<double> world;
  world.reserve(std::min(sorted_samples.size(), kFitQuantiles) + kGridPoints + 1);
  if (sorted_samples.size() > kFitQuantiles) {
    for (size_t i = 0; i < kFitQuantiles; ++i)
      world.push_back(sorted_samples[i * (sorted_samples.size() - 1) / (kFitQuantiles - 1)]);
  } else {
    world.assign(sorted_samples.begin(), sorted_samples.end());
  }
  if (min_positive > 0 && max >= min_positive) {
    const double lo = std::log(min_positive), hi = std::log(max);
    for (int i = 0; i <= kGridPoints; ++i)
      world.push_back(std::exp(lo + (hi - lo) * i / kGridPoints));
  }
  std::vector<double> mapped(world.size());
  for (size_t i = 0; i < world.size(); ++i) mapped[i] = op.display(world[i]);
  return fit_curve(world, mapped, segments, op.display(0.0));
}

OperatorFrames::OperatorFrames(std::unique_ptr<operators::GlobalOperator> op,
                               const OperatorFrameOptions& options)
    : op_(std::move(op)), options_(options), sampler_((options.validate(), options.sampling)) {}

OperatorFrame OperatorFrames::process(const Image& image, double dt, bool reset) {
  if (image.channels < 3) throw std::invalid_argument("tone_map: the image needs RGB channels");
  OperatorFrame frame;
  const Plane lw = luminance(image, &frame.sanitized);
  const std::span<const double> samples = sampler_.draw(lw, reset);
  frame.samples = samples.size();
  frame.new_samples = sampler_.drawn_last();
  // The frame's scalars (log-average, mean, extremes) come from every pixel, as the GPU's
  // reduction gives them; the samples stand in for the frame only where an operator reads its
  // distribution (ward97's histogram). docs/operators.md, "Sampling", says why.
  operators::FrameStatistics stats = operators::frame_statistics(lw.data, options_.delta);
  stats.luminance = samples;
  frame.log_average = stats.log_average;
  frame.max_luminance = stats.max;
  op_->prepare(stats, dt, reset);

  Plane display(lw.width, lw.height, 1);
  if (options_.sampling.strategy == sampling::Strategy::Exact) {
    for (size_t i = 0; i < lw.data.size(); ++i) display.data[i] = op_->display(lw.data[i]);
  } else {
    frame.curve =
        fit_operator_curve(*op_, samples, stats.min_positive, stats.max, options_.segments);
    for (size_t i = 0; i < lw.data.size(); ++i) display.data[i] = frame.curve.evaluate(lw.data[i]);
  }
  curve_ = frame.curve;
  if (options_.color) frame.image = color_recovery(image, lw, display, options_.saturation);
  frame.display = std::move(display);
  return frame;
}

double OperatorFrames::display(double lw) const {
  return options_.sampling.strategy == sampling::Strategy::Exact ? op_->display(lw)
                                                                 : curve_.evaluate(lw);
}

}  // namespace tonemap
