#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tonemap/reference.hpp"

namespace tonemap {

namespace {

// alpha1 of Reinhard et al. 2002: R(x, y, s) = exp(-(x^2 + y^2) / (alpha1 s)^2) / (pi (alpha1
// s)^2).
constexpr double kAlpha1 = 0.35355339059327376220;  // 1 / (2 sqrt 2)

// Integral of the 1-D factor exp(-x^2 / w^2) / (sqrt(pi) w) over [k - 1/2, k + 1/2], with
// erfc on the tails so that small weights keep their relative precision.
double pixel_weight(int k, double w) {
  const int a = std::abs(k);
  if (a == 0) return std::erf(0.5 / w);
  return 0.5 * (std::erfc((a - 0.5) / w) - std::erfc((a + 0.5) / w));
}

}  // namespace

double zone_scale(int zone) {
  return std::pow(1.6, zone);
}

int gaussian_radius(double scale) {
  // sigma = alpha1 s / sqrt 2 = s / 4, so 4 sigma = s.
  return std::max(1, static_cast<int>(std::ceil(scale - 1e-12)));
}

std::vector<double> gaussian_kernel(double scale) {
  if (!(scale > 0) || !std::isfinite(scale)) {
    throw std::invalid_argument("gaussian_kernel: scale must be positive");
  }
  const int radius = gaussian_radius(scale);
  const double w = kAlpha1 * scale;
  std::vector<double> kernel(2 * radius + 1);
  double sum = 0.0;
  for (int k = -radius; k <= radius; ++k) sum += kernel[k + radius] = pixel_weight(k, w);
  for (double& v : kernel) v /= sum;
  return kernel;
}

Plane gaussian_blur(const Plane& plane, double scale) {
  const std::vector<double> kernel = gaussian_kernel(scale);
  const int radius = static_cast<int>(kernel.size() / 2);
  const int w = plane.width;
  const int h = plane.height;
  Plane horizontal(w, h, 1);
  Plane out(w, h, 1);
  if (plane.empty()) return out;

  // Horizontal pass over a row padded by clamping to its edge pixels.
  std::vector<double> padded(static_cast<size_t>(w) + 2 * radius);
  for (int y = 0; y < h; ++y) {
    const double* row = &plane.data[static_cast<size_t>(y) * w];
    for (int x = -radius; x < w + radius; ++x) padded[x + radius] = row[std::clamp(x, 0, w - 1)];
    double* dst = &horizontal.data[static_cast<size_t>(y) * w];
    for (int x = 0; x < w; ++x) {
      const double* src = &padded[x];
      double acc = 0.0;
      for (size_t k = 0; k < kernel.size(); ++k) acc += kernel[k] * src[k];
      dst[x] = acc;
    }
  }
  // Vertical pass, whole rows at a time so memory is read in order.
  for (int y = 0; y < h; ++y) {
    double* dst = &out.data[static_cast<size_t>(y) * w];
    for (int k = -radius; k <= radius; ++k) {
      const double weight = kernel[k + radius];
      const double* src = &horizontal.data[static_cast<size_t>(std::clamp(y + k, 0, h - 1)) * w];
      for (int x = 0; x < w; ++x) dst[x] += weight * src[x];
    }
  }
  return out;
}

}  // namespace tonemap
