#include "cpu/parallel.hpp"
#include "cpu/rows.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::cpu {

void fit_gamut(Image& image, Gamut gamut, const Options& options) {
  if (gamut == Gamut::Clip) return;
  const size_t row_samples = static_cast<size_t>(image.width) * image.channels;
  parallel_rows(image.height, options, [&](int y) {
    float* row = image.data.data() + y * row_samples;
    for (int x = 0; x < image.width; ++x) {
      float* p = row + static_cast<size_t>(x) * image.channels;
      double rgb[3] = {p[0], p[1], p[2]};
      tonemap::fit_gamut(rgb, gamut);
      for (int c = 0; c < 3; ++c) p[c] = static_cast<float>(rgb[c]);
    }
  });
}

}  // namespace tonemap::cpu
