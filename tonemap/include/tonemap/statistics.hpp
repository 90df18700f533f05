// Statistics of an HDR image's luminance, as `hdrtm stats` reports them.
#pragma once

#include <cstddef>

#include "tonemap/raster.hpp"

namespace tonemap {

struct ImageStatistics {
  int width = 0;
  int height = 0;
  int channels = 0;
  // Over the sanitised luminance (see sanitize_sample).
  double min_luminance = 0;
  double max_luminance = 0;
  double min_positive_luminance = 0;  // 0 when no pixel is positive
  double log_average = 0;             // Eq. 1 with delta
  // log10(max / min_positive) and the same between the 1st and 99th percentiles of the
  // positive luminances; 0 when no pixel is positive.
  double dynamic_range_log10 = 0;
  double robust_dynamic_range_log10 = 0;
  double percentile_1 = 0;
  double percentile_99 = 0;
  // Pixels with at least one such channel (RGB only).
  size_t nan_pixels = 0;
  size_t infinite_pixels = 0;
  size_t negative_pixels = 0;
  size_t zero_luminance_pixels = 0;
};

ImageStatistics image_statistics(const Image& image, double delta = 1e-5);

}  // namespace tonemap
