#include <algorithm>
#include <cmath>
#include <limits>

#include "tonemap/encode.hpp"
#include "tonemap/reference.hpp"

namespace tonemap {

double zone_choice_span(double numerator, double window_min, double window_max) {
  if (!(numerator >= 0) || !(window_min >= 0) || !(window_max >= window_min)) return 1.0;
  if (numerator == 0) return 0.0;  // black stays black at every scale
  // Display value x = n / (1 + V) for V in the window: x in [m q, m], q <= 1. The encoded
  // span enc(m) - enc(m q) grows with m up to the clamp at 1, so m = min(x_max, 1) bounds it.
  const double m = std::min(numerator / (1.0 + window_min), 1.0);
  const double q = std::isinf(window_max) ? 0.0 : (1.0 + window_min) / (1.0 + window_max);
  return std::isnan(m) ? 1.0 : srgb_encode(m) - srgb_encode(m * q);
}

double zone_numerator(double scale, double max_luminance, double max_channel, double saturation) {
  // C_d (1 + V) = scale C^a Lw^(1-a) per channel: increasing in C and (a <= 1) in Lw, so the
  // block's largest channel and luminance bound it. For a > 1, C / Lw <= 1 / 0.0722 (blue).
  if (saturation <= 1.0) {
    return scale * std::pow(max_channel, saturation) * std::pow(max_luminance, 1.0 - saturation);
  }
  return scale * max_luminance * std::pow(1.0 / 0.0722, saturation);
}

double kernel_mean_offset(int zones) {
  double most = 0;
  for (int z = 0; z < zones; ++z) {
    const std::vector<double> w = gaussian_kernel(zone_scale(z));
    const int r = static_cast<int>(w.size() / 2);
    double mean = 0;
    for (int k = -r; k <= r; ++k) mean += w[k + r] * std::abs(k);
    most = std::max(most, 2 * mean);  // |dx| + |dy| of the separable kernel
  }
  return most;
}

BlockStatistics empty_block_statistics(int image_width, int image_height) {
  BlockStatistics b;
  b.width = (image_width + kSettleBlock - 1) / kSettleBlock;
  b.height = (image_height + kSettleBlock - 1) / kSettleBlock;
  const size_t blocks = static_cast<size_t>(b.width) * b.height;
  b.min_luminance.assign(blocks, std::numeric_limits<double>::infinity());
  b.max_luminance.assign(blocks, 0.0);
  b.max_channel.assign(blocks, 0.0);
  b.max_step.assign(blocks, 0.0);
  return b;
}

SettledBlocks settled_blocks(const Image& image, const Plane& world_luminance, double scale,
                             double saturation, double tolerance, int radius, double mean_offset) {
  BlockStatistics b = empty_block_statistics(image.width, image.height);
  const std::vector<double>& lw = world_luminance.data;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const size_t k = static_cast<size_t>(y / kSettleBlock) * b.width + x / kSettleBlock;
      const size_t i = static_cast<size_t>(y) * image.width + x;
      const float* p = image.pixel(i);
      b.min_luminance[k] = std::min(b.min_luminance[k], lw[i]);
      b.max_luminance[k] = std::max(b.max_luminance[k], lw[i]);
      for (int c = 0; c < 3; ++c)
        b.max_channel[k] = std::max(b.max_channel[k], sanitize_sample(p[c]));
      // The largest step to a right or upper neighbour: a Lipschitz bound along the axes.
      if (x + 1 < image.width) b.max_step[k] = std::max(b.max_step[k], std::abs(lw[i + 1] - lw[i]));
      if (y + 1 < image.height)
        b.max_step[k] = std::max(b.max_step[k], std::abs(lw[i + image.width] - lw[i]));
    }
  }
  return settled_from_statistics(b, scale, saturation, tolerance, radius, mean_offset);
}

SettledBlocks settled_from_statistics(const BlockStatistics& stats, double scale, double saturation,
                                      double tolerance, int radius, double mean_offset) {
  SettledBlocks out;
  out.width = stats.width;
  out.height = stats.height;
  const std::vector<double>& lo = stats.min_luminance;
  const std::vector<double>& hi = stats.max_luminance;
  const std::vector<double>& channel = stats.max_channel;
  const std::vector<double>& step = stats.max_step;
  // Every scale's kernel around a pixel of block b lies within blocks b +- reach.
  const int reach = (radius + kSettleBlock - 1) / kSettleBlock;
  out.settled.assign(static_cast<size_t>(out.width) * out.height, 0);
  for (int by = 0; by < out.height; ++by) {
    for (int bx = 0; bx < out.width; ++bx) {
      double window_min = std::numeric_limits<double>::infinity(), window_max = 0.0,
             window_step = 0.0;
      for (int y = std::max(0, by - reach); y <= std::min(out.height - 1, by + reach); ++y) {
        for (int x = std::max(0, bx - reach); x <= std::min(out.width - 1, bx + reach); ++x) {
          const size_t w = static_cast<size_t>(y) * out.width + x;
          window_min = std::min(window_min, lo[w]);
          window_max = std::max(window_max, hi[w]);
          window_step = std::max(window_step, step[w]);
        }
      }
      const size_t b = static_cast<size_t>(by) * out.width + bx;
      const double n = zone_numerator(scale, hi[b], channel[b], saturation);
      // Scaled luminance beyond float (a +Inf pixel in a dim frame) is the local operator's.
      if (!(scale * hi[b] <= std::numeric_limits<float>::max())) {
        ++out.unsettled;
        continue;
      }
      // V_m is a weighted mean of L over the window, and within mean_offset * step of the
      // pixel's own L: the tighter of the two intervals.
      const double reach_l = scale * window_step * mean_offset;
      const double v_lo = std::max(scale * window_min, scale * lo[b] - reach_l);
      const double v_hi = std::min(scale * window_max, scale * hi[b] + reach_l);
      // 2 % margin: the encoded span's slope dips by 1.7 % at the sRGB curve's knee, where
      // it is not quite increasing in m.
      const bool settled = zone_choice_span(n, v_lo, v_hi) < 0.98 * tolerance;
      out.settled[b] = settled;
      if (!settled) ++out.unsettled;
    }
  }
  return out;
}

}  // namespace tonemap
