#include "tonemap/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "tonemap/reference.hpp"

namespace tonemap {

namespace {

// The p-quantile (0..1) of sorted values, linearly interpolated between order statistics.
double quantile(const std::vector<double>& sorted, double p) {
  const double pos = p * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - lo) * (sorted[hi] - sorted[lo]);
}

}  // namespace

ImageStatistics image_statistics(const Image& image, double delta) {
  ImageStatistics s;
  s.width = image.width;
  s.height = image.height;
  s.channels = image.channels;
  for (size_t i = 0; i < image.pixels(); ++i) {
    const float* p = image.pixel(i);
    bool nan = false, inf = false, negative = false;
    for (int c = 0; c < 3; ++c) {
      nan |= std::isnan(p[c]);
      inf |= std::isinf(p[c]);
      negative |= p[c] < 0;
    }
    s.nan_pixels += nan;
    s.infinite_pixels += inf;
    s.negative_pixels += negative;
  }

  const Plane lw = luminance(image);
  std::vector<double> positive;
  positive.reserve(lw.data.size());
  for (double v : lw.data) {
    if (v > 0) positive.push_back(v);
  }
  s.zero_luminance_pixels = lw.data.size() - positive.size();
  if (!lw.data.empty()) {
    const auto [lo, hi] = std::minmax_element(lw.data.begin(), lw.data.end());
    s.min_luminance = *lo;
    s.max_luminance = *hi;
  }
  s.log_average = log_average(lw, delta);
  if (!positive.empty()) {
    std::sort(positive.begin(), positive.end());
    s.min_positive_luminance = positive.front();
    s.dynamic_range_log10 = std::log10(positive.back() / positive.front());
    s.percentile_1 = quantile(positive, 0.01);
    s.percentile_99 = quantile(positive, 0.99);
    s.robust_dynamic_range_log10 = std::log10(s.percentile_99 / s.percentile_1);
  }
  return s;
}

}  // namespace tonemap
