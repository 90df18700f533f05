#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cpu/parallel.hpp"
#include "cpu/rows.hpp"
#include "cpu/sample.hpp"
#include "cpu/vectorised.hpp"

namespace tonemap::cpu {

namespace {

// Lw of each pixel and the samples the sanitiser replaces, counted without branches.
TONEMAP_CPU_VECTORISED
void luminance_of_channels(const float* __restrict r, const float* __restrict g,
                           const float* __restrict b, int width, float* __restrict lw,
                           LuminanceRow& counts) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  unsigned nan = 0, positive_infinity = 0, negative_infinity = 0, negative = 0;
  for (int x = 0; x < width; ++x) {
    for (const float* channel : {r, g, b}) {
      const float v = channel[x];
      nan += v != v;
      positive_infinity += v == kInfinity;
      negative_infinity += v == -kInfinity;
      negative += v < 0.0f && v != -kInfinity;
    }
    // pixel_luminance of the reference: Rec. 709 in double, in its order.
    lw[x] = static_cast<float>(0.2126 * static_cast<double>(sanitized(r[x])) +
                               0.7152 * static_cast<double>(sanitized(g[x])) +
                               0.0722 * static_cast<double>(sanitized(b[x])));
  }
  counts = {nan, positive_infinity, negative_infinity, negative};
}

}  // namespace

void luminance_row(const float* pixels, int channels, int width, float* lw, LuminanceRow& counts,
                   float* scratch) {
  split_channels(pixels, channels, width, scratch);
  luminance_of_channels(scratch, scratch + width, scratch + 2 * width, width, lw, counts);
}

double largest_luminance(const float* pixels, int channels, int width) {
  double largest = 0.0;
  for (int x = 0; x < width; ++x)
    largest = std::max(largest, luminance_of(pixels + static_cast<size_t>(x) * channels));
  return largest;
}

SanitizeCounts luminance(const Image& image, FloatPlane& world_luminance, const Options& options) {
  if (world_luminance.width() != image.width || world_luminance.height() != image.height) {
    throw std::invalid_argument("cpu::luminance: the plane is not the image's size");
  }
  if (image.channels != 3 && image.channels != 4) {
    throw std::invalid_argument("cpu::luminance: the image needs RGB or RGBA channels");
  }
  std::vector<LuminanceRow> rows(image.height);
  const size_t row_samples = static_cast<size_t>(image.width) * image.channels;
  parallel_rows_with_scratch(image.height, 3 * static_cast<size_t>(image.width), options,
                             [&](int y, float* scratch) {
                               luminance_row(image.data.data() + y * row_samples, image.channels,
                                             image.width, world_luminance.row(y), rows[y], scratch);
                             });
  SanitizeCounts counts;
  for (const LuminanceRow& r : rows) {
    counts.nan += r.nan;
    counts.positive_infinity += r.positive_infinity;
    counts.negative_infinity += r.negative_infinity;
    counts.negative += r.negative;
  }
  return counts;
}

}  // namespace tonemap::cpu
