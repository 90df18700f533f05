// Radiance pictures (.hdr) written by hand, a scanline at a time: RGBE, "-Y N +X M",
// run-length encoded per component where the format allows it (8 to 32767 pixels a row).
// stb_image_write, the writer before, needs the whole file in memory and turns samples
// outside RGBE's range (+Inf, NaN, above 2^127, negative) into black or garbage pixels.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

namespace {

// The largest value RGBE holds: exponent byte 255 (2^127) with mantissa below 1.
const float kLargestRgbe = std::nextafter(std::ldexp(1.0f, 127), 0.0f);

// One pixel as Radiance's setcolr writes it: the largest component's exponent, mantissas
// truncated to 8 bits; values below 1e-32 are black. Samples are first clamped into
// [0, kLargestRgbe] (NaN to 0), so that every output pixel is what the input approximates.
void to_rgbe(const float* rgb, unsigned char* out) {
  float v[3];
  for (int c = 0; c < 3; ++c)
    v[c] = std::isnan(rgb[c]) ? 0.0f : std::clamp(rgb[c], 0.0f, kLargestRgbe);
  const float largest = std::max({v[0], v[1], v[2]});
  if (largest <= 1e-32f) {
    std::fill_n(out, 4, 0);
    return;
  }
  int exponent = 0;
  const double scale = std::frexp(static_cast<double>(largest), &exponent) * 256.0 / largest;
  for (int c = 0; c < 3; ++c)
    out[c] = static_cast<unsigned char>(std::min(255.0, std::floor(v[c] * scale)));
  out[3] = static_cast<unsigned char>(exponent + 128);
}

// One component of a scanline: runs of 4 or more equal bytes (up to 127) as 128 + n and the
// byte, everything else as literals of up to 128 bytes, n and the bytes.
void encode_component(const unsigned char* v, size_t n, std::vector<unsigned char>& out) {
  constexpr size_t kMinRun = 4, kMaxRun = 127, kMaxLiteral = 128;
  auto run_at = [&](size_t i) {
    size_t run = 1;
    while (i + run < n && run < kMaxRun && v[i + run] == v[i]) ++run;
    return run;
  };
  size_t i = 0;
  while (i < n) {
    const size_t run = run_at(i);
    if (run >= kMinRun) {
      out.push_back(static_cast<unsigned char>(128 + run));
      out.push_back(v[i]);
      i += run;
      continue;
    }
    const size_t start = i;
    while (i < n && i - start < kMaxLiteral && run_at(i) < kMinRun) ++i;
    out.push_back(static_cast<unsigned char>(i - start));
    out.insert(out.end(), v + start, v + i);
  }
}

}  // namespace

void write_radiance_hdr(const std::string& path, const Image& image) {
  check_dimensions(path, image.width, image.height);
  if (image.channels < 3) throw IoError(path, "Radiance .hdr output needs an RGB image");
  io::write_stream_atomically(path, [&](io::OutputStream& stream) {
    const std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " +
                               std::to_string(image.height) + " +X " + std::to_string(image.width) +
                               "\n";
    const size_t w = static_cast<size_t>(image.width);
    const bool encoded = image.width >= 8 && image.width <= 0x7fff;
    std::vector<unsigned char> pixels(4 * w), planes(4 * w), out;
    out.reserve(8 * w + 4);
    out.assign(header.begin(), header.end());
    for (int y = 0; y < image.height; ++y) {
      for (size_t x = 0; x < w; ++x) to_rgbe(&image.at(static_cast<int>(x), y), &pixels[4 * x]);
      if (!encoded) {
        out.insert(out.end(), pixels.begin(), pixels.end());
      } else {
        out.insert(out.end(), {2, 2, static_cast<unsigned char>(w >> 8),
                               static_cast<unsigned char>(w & 0xff)});
        for (int c = 0; c < 4; ++c) {
          for (size_t x = 0; x < w; ++x) planes[c * w + x] = pixels[4 * x + c];
          encode_component(&planes[c * w], w, out);
        }
      }
      stream.write(out.data(), out.size());
      out.clear();
    }
  });
}

}  // namespace tonemap
