#include <algorithm>
#include <cmath>

#include "cpu/parallel.hpp"
#include "cpu/rows.hpp"
#include "cpu/sample.hpp"
#include "cpu/vectorised.hpp"

namespace tonemap::cpu {

namespace {

// global_display of the reference, the same arithmetic in double, without branches: Eq. 3,
// with burn-out (L / W) / W, capped at the largest float; an infinite L takes the limit 1.
[[gnu::always_inline]] inline double global_display_of(double l, double white) {
  const double ratio = std::isinf(l) ? 1.0 : l / (1.0 + l);
  const double burnt = std::min(ratio * (1.0 + (l / white) / white), double{kFloatMax});
  return std::isinf(white) ? ratio : burnt;
}

template <int Channels>
[[gnu::always_inline]] inline void display_of_row(const float* pixels, int width, double scale,
                                                  double white, float* display) {
  for (int x = 0; x < width; ++x) {
    const double l = luminance_of(pixels + static_cast<size_t>(x) * Channels) * scale;
    display[x] = static_cast<float>(global_display_of(l, white));
  }
}

TONEMAP_CPU_VECTORISED
void display_rgb(const float* pixels, int width, double scale, double white, float* display) {
  display_of_row<3>(pixels, width, scale, white, display);
}

TONEMAP_CPU_VECTORISED
void display_rgba(const float* pixels, int width, double scale, double white, float* display) {
  display_of_row<4>(pixels, width, scale, white, display);
}

}  // namespace

void global_operator(Image& image, double scale, double white, double saturation,
                     const Options& options) {
  const size_t row_samples = static_cast<size_t>(image.width) * image.channels;
  const auto display_row = image.channels == 4 ? display_rgba : display_rgb;
  // Ld of a row into the thread's scratch, then colour recovery over it: no plane.
  parallel_rows_with_scratch(
      image.height, 4 * static_cast<size_t>(image.width), options, [&](int y, float* scratch) {
        float* pixels = image.data.data() + y * row_samples;
        float* display = scratch + 3 * static_cast<size_t>(image.width);
        display_row(pixels, image.width, scale, white, display);
        recover_color_row(pixels, image.channels, display, image.width,
                          static_cast<float>(saturation), options.math, scratch);
      });
}

}  // namespace tonemap::cpu
