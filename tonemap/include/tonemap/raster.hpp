// Raster images: the one container every stage of the reference reads and writes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tonemap {

// A row-major, top-row-first image with interleaved channels.
template <typename T>
struct Raster {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<T> data;

  Raster() = default;
  Raster(int w, int h, int c, T fill = T{})
      : width(w), height(h), channels(c), data(static_cast<size_t>(w) * h * c, fill) {}

  size_t pixels() const { return static_cast<size_t>(width) * height; }
  bool empty() const { return pixels() == 0; }
  bool has_alpha() const { return channels == 4; }

  T* pixel(size_t index) { return data.data() + index * channels; }
  const T* pixel(size_t index) const { return data.data() + index * channels; }
  T& at(int x, int y, int c = 0) {
    return data[(static_cast<size_t>(y) * width + x) * channels + c];
  }
  const T& at(int x, int y, int c = 0) const {
    return data[(static_cast<size_t>(y) * width + x) * channels + c];
  }
};

// Linear RGB (3 channels) or RGBA (4), float samples as stored in HDR files.
using Image = Raster<float>;
// The reference's results: RGB(A) in double precision.
using ImageD = Raster<double>;
// One channel in double precision: luminance and every intermediate of the operators.
using Plane = Raster<double>;
// Display-encoded 8-bit samples.
using Image8 = Raster<std::uint8_t>;

template <typename To, typename From>
Raster<To> convert_raster(const Raster<From>& in) {
  Raster<To> out;
  out.width = in.width;
  out.height = in.height;
  out.channels = in.channels;
  out.data.assign(in.data.begin(), in.data.end());
  return out;
}

}  // namespace tonemap
