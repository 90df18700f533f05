#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cpu/parallel.hpp"
#include "cpu/sample.hpp"

namespace tonemap::cpu {

SettledBlocks settled_blocks(const Image& image, const FloatPlane& world_luminance, double scale,
                             double saturation, double tolerance, int zones,
                             const Options& options) {
  if (world_luminance.width() != image.width || world_luminance.height() != image.height) {
    throw std::invalid_argument("cpu::settled_blocks: the plane is not the image's size");
  }
  BlockStatistics b = empty_block_statistics(image.width, image.height);
  // One row of blocks a task: no two threads write the same block.
  parallel_rows(b.height, options, [&](int by) {
    const int y1 = std::min(image.height, (by + 1) * kSettleBlock);
    for (int y = by * kSettleBlock; y < y1; ++y) {
      const float* lw = world_luminance.row(y);
      const float* up = y + 1 < image.height ? world_luminance.row(y + 1) : nullptr;
      for (int x = 0; x < image.width; ++x) {
        const size_t k = static_cast<size_t>(by) * b.width + x / kSettleBlock;
        const double l = lw[x];
        const float* p = &image.at(x, y);
        b.min_luminance[k] = std::min(b.min_luminance[k], l);
        b.max_luminance[k] = std::max(b.max_luminance[k], l);
        for (int c = 0; c < 3; ++c)
          b.max_channel[k] = std::max(b.max_channel[k], static_cast<double>(sanitized(p[c])));
        double step = 0.0;
        if (x + 1 < image.width) step = std::abs(static_cast<double>(lw[x + 1]) - l);
        if (up) step = std::max(step, std::abs(static_cast<double>(up[x]) - l));
        b.max_step[k] = std::max(b.max_step[k], step);
      }
    }
  });
  // The reach and mean offset of the reference's kernels, which Blur::Direct uses as they are;
  // Blur::Recursive's reach past them is its approximation error (gaussian.cpp).
  return settled_from_statistics(b, scale, saturation, tolerance,
                                 gaussian_radius(zone_scale(zones - 1)), kernel_mean_offset(zones));
}

}  // namespace tonemap::cpu
