#include "gpu_test_support.hpp"

#include <GLES3/gl3.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "test_support.hpp"
#include "tonemap/io.hpp"
#include "tonemap/reference.hpp"

namespace gpu_test {

tonemap::Image real_image(const std::string& name) {
  return tonemap::read_image(test::data_path("hdr/" + name + ".exr"));
}

tonemap::Image ten_orders_ramp(int width, int height, bool bad) {
  tonemap::Image image(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double along = width > 1 ? static_cast<double>(x) / (width - 1) : 0.5;
      const float v =
          static_cast<float>(std::pow(10.0, 10.0 * along - 5.0) * (1.0 + 0.5 * std::sin(y * 0.4)));
      image.at(x, y, 0) = v;
      image.at(x, y, 1) = 0.6f * v;
      image.at(x, y, 2) = 0.3f * v * static_cast<float>(1 + y % 3);
    }
  }
  if (bad) {
    image.at(3, 3, 0) = NAN;
    image.at(4, 3, 1) = INFINITY;
    image.at(5, 3, 2) = -INFINITY;
    image.at(6, 3, 0) = -7.0f;
  }
  return image;
}

WorstPixel max_relative_error(const tonemap::Plane& reference, const tonemap::Plane& test,
                              double floor) {
  WorstPixel worst;
  for (size_t i = 0; i < reference.pixels(); ++i) {
    const double r = reference.data[i];
    if (!(r > floor)) continue;
    const double e = std::abs(test.data[i] - r) / r;
    if (!(e <= worst.relative)) worst = {e, i};  // NaN counts as worst
  }
  return worst;
}

}  // namespace gpu_test

namespace gpu_test {

double log_average_bound(const tonemap::Image& image, double delta) {
  const tonemap::Plane lw = tonemap::luminance(image);
  const int block = 8;
  // The GPU's sum, emulated in float in the orders it adds in: row by row within each 8x8
  // block, level by level (the fragment passes), and pairwise within a block (the compute
  // pass). Additions of similar values round alike, so their errors add up rather than
  // cancel (a black frame: every term log(1e-5)); the emulation gives that part of the error
  // itself. Three standard deviations of independent roundings cover what differs from the
  // GPU's own terms (log's error moves each partial sum a little).
  std::vector<double> exact(lw.pixels());
  std::vector<float> sequential(lw.pixels()), pairwise(lw.pixels());
  double terms_abs = 0;
  for (size_t i = 0; i < lw.pixels(); ++i) {
    exact[i] = std::log(delta + lw.data[i]);
    sequential[i] = pairwise[i] = static_cast<float>(exact[i]);
    terms_abs += std::abs(exact[i]);
  }
  int w = lw.width, h = lw.height;
  double variance = 0;
  bool first = true;
  while (w > 1 || h > 1) {
    const int nw = (w + block - 1) / block, nh = (h + block - 1) / block;
    std::vector<double> next_exact(static_cast<size_t>(nw) * nh);
    std::vector<float> next_sequential(next_exact.size()), next_pairwise(next_exact.size());
    for (int by = 0; by < nh; ++by) {
      for (int bx = 0; bx < nw; ++bx) {
        double partial = 0;
        float sum = 0;
        std::vector<float> values;
        for (int y = by * block; y < std::min(h, by * block + block); ++y) {
          for (int x = bx * block; x < std::min(w, bx * block + block); ++x) {
            const size_t i = static_cast<size_t>(y) * w + x;
            partial += exact[i];
            sum += sequential[i];
            values.push_back(pairwise[i]);
            variance += partial * partial / 3;
          }
        }
        // The compute pass adds halves of the 64 invocations' values (first level only).
        values.resize(64, 0.0f);
        for (size_t stride = 32; stride > 0 && first; stride /= 2) {
          for (size_t k = 0; k < stride; ++k) values[k] += values[k + stride];
        }
        float pair = first ? values[0] : 0.0f;
        if (!first) {
          for (float v : values) pair += v;
        }
        const size_t o = static_cast<size_t>(by) * nw + bx;
        next_exact[o] = partial;
        next_sequential[o] = sum;
        next_pairwise[o] = pair;
      }
    }
    exact = std::move(next_exact);
    sequential = std::move(next_sequential);
    pairwise = std::move(next_pairwise);
    w = nw;
    h = nh;
    first = false;
  }
  const double n = static_cast<double>(lw.pixels());
  const double emulated =
      std::max(std::abs(sequential[0] - exact[0]), std::abs(pairwise[0] - exact[0])) / n;
  const double mean_abs = terms_abs / n;
  const double per_term = kLogAbsolute + 8 * kFloatRounding + 6 * kFloatRounding * mean_abs;
  const double summation = emulated + 3 * kFloatRounding * std::sqrt(variance) / n;
  const double mean = std::abs(exact[0]) / n;  // times 1 / N: two more roundings
  return per_term + summation + 2 * kFloatRounding * mean;
}

}  // namespace gpu_test

namespace gpu_test {

double color_recovery_bound(double c, double lw, double saturation) {
  if (saturation == 0 || c == 0 || lw == 0) return kFloatRounding;
  const double r = c / lw;
  // A ratio below float's normal range (a channel 2^126 times dimmer than the pixel) is
  // flushed or subnormal: the channel is then anything from 0 to 2^(-126 s) Ld.
  if (r < 0x1p-126) return std::max(1.0, std::pow(0x1p-126 / r, saturation));
  const double log2_r = std::log2(r);
  const double log2_error =
      (r >= 0.5 && r <= 2.0 ? kLogAbsolute : 6 * kFloatRounding * std::abs(log2_r)) +
      7 * kFloatRounding / std::log(2.0);  // r's own 7 roundings
  const double y = saturation * log2_r;
  return std::log(2.0) * (saturation * log2_error + 2 * kFloatRounding * std::abs(y)) +
         (6 + 4 * std::abs(y)) * kFloatRounding + kFloatRounding;
}

size_t samples_beyond(const tonemap::ImageD& reference, const tonemap::ImageD& test,
                      const std::function<double(size_t, int)>& bound, const std::string& what) {
  size_t beyond = 0;
  for (size_t i = 0; i < reference.pixels(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double r = reference.pixel(i)[c], t = test.pixel(i)[c];
      // Values below float's normal range may be flushed to zero or subnormal.
      const bool ok = r == 0 ? t == 0 : std::abs(t - r) <= bound(i, c) * std::abs(r) + 0x1p-126;
      if (ok) continue;
      if (++beyond <= 3) {
        ADD_FAILURE() << what << ": pixel " << i << " channel " << c << ": " << t << " against "
                      << r << " (relative " << std::abs(t - r) / std::abs(r) << ", bound "
                      << bound(i, c) << ")";
      }
    }
  }
  return beyond;
}

}  // namespace gpu_test

namespace gpu_test {

WorstPixel max_error_over_bound(const tonemap::Plane& reference, const tonemap::Plane& test,
                                double relative, double absolute) {
  WorstPixel worst;
  for (size_t i = 0; i < reference.pixels(); ++i) {
    const double r = reference.data[i];
    const double e = std::abs(test.data[i] - r) / (relative * std::abs(r) + absolute);
    if (!(e <= worst.relative)) worst = {e, i};
  }
  return worst;
}

// A pass sums n = 2r + 1 positive products of float weights (each within a rounding of the
// reference's) and values: within (n + 1) u of the exact sum, relative. The second pass adds
// its own to the first's: 2 (n + 1) u. fp16 storage rounds the first pass's result and the
// second's to half: 2^-11 each (and 2^-25 absolute below half's normal range).
double blur_relative_bound(int zone, tonemap::gpu::Precision precision) {
  const int n = 2 * tonemap::gaussian_radius(tonemap::zone_scale(zone)) + 1;
  return 2 * (n + 1) * kFloatRounding +
         (precision == tonemap::gpu::Precision::Fp16 ? 2 * kHalfRounding : 0);
}

}  // namespace gpu_test

namespace gpu_test {

TextureFrame texture_frame(const tonemap::Image& image) {
  std::vector<float> rgba(image.pixels() * 4, 1.0f);
  for (size_t i = 0; i < image.pixels(); ++i) {
    for (int c = 0; c < 3; ++c) rgba[4 * i + c] = image.pixel(i)[c];
  }
  GLuint textures[2], fbo;
  glGenTextures(2, textures);
  for (int t = 0; t < 2; ++t) {
    glBindTexture(GL_TEXTURE_2D, textures[t]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, image.width, image.height, 0, GL_RGBA, GL_FLOAT,
                 t == 0 ? rgba.data() : nullptr);
  }
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, textures[1], 0);
  return {textures[0], textures[1], fbo};
}

tonemap::Plane TextureFrame::read(int width, int height, int channel) const {
  std::vector<float> rgba(static_cast<size_t>(width) * height * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rgba.data());
  tonemap::Plane out(width, height, 1);
  for (size_t i = 0; i < out.pixels(); ++i) out.data[i] = rgba[4 * i + channel];
  return out;
}

}  // namespace gpu_test
