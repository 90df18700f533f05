#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cpu/parallel.hpp"
#include "cpu/rows.hpp"
#include "cpu/sample.hpp"
#include "cpu/simd_math.hpp"
#include "cpu/vectorised.hpp"

namespace tonemap::cpu {

namespace {

// C_d = min((C / Lw)^a Ld, FLT_MAX) for the three channel rows in place: C / Lw in double, as
// C times one reciprocal a pixel (two double roundings, then the one to float; a float
// reciprocal overflows for denormal luminances), its power in float. Everything is computed
// for every sample and chosen at the end (0^a, black pixels): branches would keep the loop
// from vectorising.
template <Math M>
[[gnu::always_inline]] inline void recover_channels(float* __restrict r, float* __restrict g,
                                                    float* __restrict b,
                                                    const float* __restrict display, int width,
                                                    float saturation) {
  const float zero_power = saturation == 0.0f ? 1.0f : 0.0f;  // pow(0, a)
  for (int x = 0; x < width; ++x) {
    const float c[3] = {sanitized(r[x]), sanitized(g[x]), sanitized(b[x])};
    const double lw = 0.2126 * static_cast<double>(c[0]) + 0.7152 * static_cast<double>(c[1]) +
                      0.0722 * static_cast<double>(c[2]);
    const double inverse = 1.0 / lw;
    float out[3];
    for (int k = 0; k < 3; ++k) {
      const float ratio = static_cast<float>(static_cast<double>(c[k]) * inverse);
      const float power = M == Math::Polynomial ? exp2_poly(saturation * log2_poly(ratio))
                                                : std::pow(ratio, saturation);
      const float v = (ratio > 0.0f ? power : zero_power) * display[x];
      const float capped = v < kFloatMax ? v : kFloatMax;
      // A black pixel has no colour to recover (its ratios are 0 / 0).
      out[k] = lw > 0 ? capped : 0.0f;
    }
    r[x] = out[0], g[x] = out[1], b[x] = out[2];
  }
}

TONEMAP_CPU_VECTORISED
void recover_polynomial(float* r, float* g, float* b, const float* display, int width,
                        float saturation) {
  recover_channels<Math::Polynomial>(r, g, b, display, width, saturation);
}

void recover_libm(float* r, float* g, float* b, const float* display, int width, float saturation) {
  recover_channels<Math::Libm>(r, g, b, display, width, saturation);
}

}  // namespace

void recover_color_row(float* pixels, int channels, const float* display, int width,
                       float saturation, Math math, float* scratch) {
  split_channels(pixels, channels, width, scratch);
  (math == Math::Polynomial ? recover_polynomial : recover_libm)(
      scratch, scratch + width, scratch + 2 * width, display, width, saturation);
  merge_channels(scratch, channels, width, pixels);
  if (channels == 4) {
    for (int x = 0; x < width; ++x) pixels[4 * x + 3] = sanitized(pixels[4 * x + 3]);
  }
}

void color_recovery(Image& image, const FloatPlane& display, double saturation,
                    const Options& options) {
  if (display.width() != image.width || display.height() != image.height) {
    throw std::invalid_argument("cpu::color_recovery: image and display sizes differ");
  }
  const size_t row_samples = static_cast<size_t>(image.width) * image.channels;
  parallel_rows_with_scratch(
      image.height, 3 * static_cast<size_t>(image.width), options, [&](int y, float* scratch) {
        recover_color_row(image.data.data() + y * row_samples, image.channels, display.row(y),
                          image.width, static_cast<float>(saturation), options.math, scratch);
      });
}

}  // namespace tonemap::cpu
