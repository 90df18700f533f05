#include "tonemap/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tonemap/encode.hpp"
#include "tonemap/reference.hpp"

namespace tonemap {

namespace {

// NaN passes through so that it is counted as skipped.
double clip_sample(double v, bool clip) {
  return clip && !std::isnan(v) ? std::clamp(v, 0.0, 1.0) : v;
}

double sample_luminance(const double* p) {
  return rec709_luminance(p[0], p[1], p[2]);
}

}  // namespace

ErrorMetrics compare(const ImageD& reference, const ImageD& test, const CompareOptions& options) {
  if (reference.width != test.width || reference.height != test.height) {
    throw std::invalid_argument("the images differ in size: " + std::to_string(reference.width) +
                                "x" + std::to_string(reference.height) + " and " +
                                std::to_string(test.width) + "x" + std::to_string(test.height));
  }
  if (reference.channels < 3 || test.channels < 3) {
    throw std::invalid_argument("both images need RGB channels");
  }
  if (!(std::isfinite(options.floor) && options.floor > 0)) {
    throw std::invalid_argument("floor: must be a positive finite number");
  }
  const int b = std::max(0, options.border);
  if (b >= (reference.width + 1) / 2 || b >= (reference.height + 1) / 2) {
    throw std::invalid_argument("the border leaves no pixel to compare");
  }

  ErrorMetrics m;
  double sum_sq_rel = 0.0;
  double sum_abs_rel = 0.0;
  double sum_sq_8bit = 0.0;
  auto add = [&](double r, double t) {
    if (!std::isfinite(r) || !std::isfinite(t)) {
      ++m.skipped;
      return;
    }

    const double rel = (t - r) / std::max(std::abs(r), options.floor);
    sum_sq_rel += rel * rel;
    sum_abs_rel += std::abs(rel);
    m.max_abs = std::max(m.max_abs, std::abs(t - r));
    const double d = 255.0 * (std::round(255.0 * srgb_encode(r)) / 255.0 -
                              std::round(255.0 * srgb_encode(t)) / 255.0);
    sum_sq_8bit += d * d;
    ++m.samples;
  };
  for (int y = b; y < reference.height - b; ++y) {
    for (int x = b; x < reference.width - b; ++x) {
      double r[3], t[3];
      for (int c = 0; c < 3; ++c) {
        r[c] = clip_sample(reference.at(x, y, c), options.clip);
        t[c] = clip_sample(test.at(x, y, c), options.clip);
      }
      if (options.luminance) {
        add(sample_luminance(r), sample_luminance(t));
      } else {
        for (int c = 0; c < 3; ++c) add(r[c], t[c]);
      }
    }
  }
  if (m.samples == 0) throw std::invalid_argument("no finite sample pair to compare");
  m.rms_percent = 100.0 * std::sqrt(sum_sq_rel / m.samples);
  m.mean_percent = 100.0 * sum_abs_rel / m.samples;
  const double mse = sum_sq_8bit / m.samples;
  m.psnr_db =
      mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  return m;
}

}  // namespace tonemap
