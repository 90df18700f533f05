// One frame through a global operator of tonemap/operators.hpp: exactly on every pixel, or by
// Artusi et al.'s framework (samples, the operator on them, a fitted curve applied per pixel),
// then the project's colour recovery (Eq. 6). The CPU twin of the GPU's sampled path.
#pragma once

#include <memory>

#include "tonemap/curve.hpp"
#include "tonemap/operators.hpp"
#include "tonemap/reference.hpp"
#include "tonemap/sampling.hpp"

namespace tonemap {

struct OperatorFrameOptions {
  sampling::SamplingParams sampling;
  int segments = 32;        // of the fitted curve
  double delta = 1e-5;      // Eq. 1's guard for the log-average the operators read
  double saturation = 0.6;  // Eq. 6
  bool color = true;        // false: display luminance only (OperatorFrame::image empty)
  void validate() const;
};

struct OperatorFrame {
  ImageD image;   // linear display RGB(A)
  Plane display;  // display luminance Ld per pixel, before colour recovery
  SanitizeCounts sanitized;
  double log_average = 0.0;  // of what the operator read (the pixels or the samples)
  double max_luminance = 0.0;
  size_t samples = 0;      // what the operator read
  size_t new_samples = 0;  // of them read anew this frame
  ToneCurve curve;         // empty for Strategy::Exact
};

// The sampled path's error against the exact operator on display values: Ld clamped to [0, 1]
// as a display shows it, relative errors as Eq. 7 and 8 (|t - e| / max(e, floor)), and the
// share of pixels whose 8-bit sRGB codes differ by at most one.
struct DisplayError {
  double mean_percent = 0.0;
  double rms_percent = 0.0;
  double within_one_code = 1.0;  // share in [0, 1]
  double max_codes = 0.0;        // the largest difference, in codes
};
DisplayError display_error(const Plane& exact, const Plane& test, double floor = 1e-3);

// The sampled path's curve of `op` (prepared for the frame): fitted to the operator on the
// samples (4097 of their quantiles when there are more) and on 65 luminances log-spaced over
// [min_positive, max] (the frame's non-black
// range: the curve spans every pixel, and ranges with few samples, a dark tail that box
// filtering averages away, still have points to place knots at). The GPU stage fits the same.
ToneCurve fit_operator_curve(const operators::GlobalOperator& op, std::span<const double> samples,
                             double min_positive, double max, int segments);
// The same for samples already in ascending order (the GPU stage keeps them so from frame to
// frame, gpu/sorted_samples.hpp): the same curve, without the sort. Up to 4097 samples any
// order will do (fit_curve orders its pairs).
ToneCurve fit_sorted_operator_curve(const operators::GlobalOperator& op,
                                    std::span<const double> sorted_samples, double min_positive,
                                    double max, int segments);

class OperatorFrames {
 public:
  // Throws ParameterError for options out of range.
  OperatorFrames(std::unique_ptr<operators::GlobalOperator> op,
                 const OperatorFrameOptions& options);
  // dt: seconds since the last frame; reset: a single image or a sequence's first frame.
  OperatorFrame process(const Image& image, double dt, bool reset);
  // The last frame's mapping of world luminance: its curve, or for Strategy::Exact the
  // operator itself.
  double display(double world_luminance) const;

 private:
  std::unique_ptr<operators::GlobalOperator> op_;
  OperatorFrameOptions options_;
  sampling::Sampler sampler_;
  ToneCurve curve_;
};

}  // namespace tonemap
