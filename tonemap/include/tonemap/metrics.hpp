// Error metrics between a reference and a test image (Goodnight et al. 2003, Eq. 7 and 8).
#pragma once

#include <cstddef>

#include "tonemap/raster.hpp"

namespace tonemap {

struct CompareOptions {
  // Relative errors divide by max(|reference|, floor), so near-black reference samples do
  // not dominate; docs/operator.md explains the default.
  double floor = 1e-3;
  // Pixels this close to an edge are left out (peers differ in border handling).
  int border = 0;
  // Compare Rec. 709 luminance instead of every RGB channel.
  bool luminance = false;
  // Clamp both images to [0, 1] first: compare what a display shows (peers that clip).
  bool clip = false;
};

struct ErrorMetrics {
  double rms_percent = 0;   // Eq. 7
  double mean_percent = 0;  // Eq. 8
  double max_abs = 0;
  double psnr_db = 0;  // of the 8-bit sRGB encodings; +inf when identical
  size_t samples = 0;  // samples compared
  size_t skipped = 0;  // samples left out because either value is not finite
};

// Throws std::invalid_argument when the sizes differ or nothing is left to compare.
ErrorMetrics compare(const ImageD& reference, const ImageD& test, const CompareOptions& options);

}  // namespace tonemap
