#include <algorithm>

#include "tonemap/reference.hpp"

namespace tonemap {

void fit_gamut(double* rgb, Gamut gamut) {
  const double largest = std::max({rgb[0], rgb[1], rgb[2]});
  if (gamut == Gamut::Clip || !(largest > 1.0)) return;
  if (gamut == Gamut::Scale) {
    for (int c = 0; c < 3; ++c) rgb[c] /= largest;
    return;
  }
  const double y = rec709_luminance(rgb[0], rgb[1], rgb[2]);
  if (y >= 1.0) {  // brighter than white: no colour of this luminance fits
    std::fill(rgb, rgb + 3, 1.0);
    return;
  }
  // The channels stay >= 0: each moves towards Y >= 0. largest > 1 > Y, so t is in (0, 1).
  const double t = (1.0 - y) / (largest - y);
  for (int c = 0; c < 3; ++c) rgb[c] = y + t * (rgb[c] - y);
}

void fit_gamut(ImageD& image, Gamut gamut) {
  if (gamut == Gamut::Clip) return;
  for (size_t i = 0; i < image.pixels(); ++i) fit_gamut(image.pixel(i), gamut);
}

}  // namespace tonemap
