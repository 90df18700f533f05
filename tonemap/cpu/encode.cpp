// 8-bit sRGB of float samples. Without dither a code is found from a table of the reference's
// own boundaries: for each code k the smallest float the reference (tonemap::encode_srgb8)
// encodes to k or more, found once by bisection over the float bit patterns. A sample's code
// is then the reference's exactly, with one table lookup and one comparison: the floats of
// [2^-13, 1) fall into 13 x 128 buckets by their top 16 bits (exponent and 7 mantissa bits,
// 1/128 of an octave wide, narrower than any two boundaries are apart: 1/78 of an octave at
// least, at the top, where (k - 1/2) / 255 -> v spaces them by 2.4 / (255 * 1.055)), so a
// bucket's first code is right or one short.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "cpu/parallel.hpp"
#include "cpu/simd_math.hpp"
#include "cpu/vectorised.hpp"
#include "tonemap/encode.hpp"

namespace tonemap::cpu {

namespace {

constexpr int kLowestExponent = -13;  // below 2^-13 every sample is code 0 (checked below)
constexpr std::uint32_t kBucketBase = std::bit_cast<std::uint32_t>(0x1p-13f) >> 16;
constexpr int kBuckets = (std::bit_cast<std::uint32_t>(1.0f) >> 16) - kBucketBase;

int reference_code(float v) {
  return static_cast<int>(std::clamp(std::lround(255.0 * srgb_encode(v)), 0L, 255L));
}

struct CodeTable {
  // boundary[k]: the smallest float in [0, 1] of code >= k (k = 1..255); boundary[256] = +inf
  // so that the comparison after code 255 never passes.
  std::array<float, 257> boundary;
  std::array<std::uint8_t, kBuckets> bucket_code;  // the code of each bucket's first float

  CodeTable() {
    boundary[0] = 0.0f;
    for (int k = 1; k <= 255; ++k) {
      std::uint32_t lo = 0, hi = std::bit_cast<std::uint32_t>(1.0f);  // code(hi) = 255 >= k
      while (lo < hi) {
        const std::uint32_t mid = lo + (hi - lo) / 2;
        if (reference_code(std::bit_cast<float>(mid)) >= k) {
          hi = mid;
        } else {
          lo = mid + 1;
        }
      }
      boundary[k] = std::bit_cast<float>(lo);
    }
    boundary[256] = std::numeric_limits<float>::infinity();
    if (!(boundary[1] > std::ldexp(1.0f, kLowestExponent))) {
      throw std::logic_error("cpu::encode: code 1 starts below the first bucket");
    }
    for (int i = 0; i < kBuckets; ++i) {
      const float first = std::bit_cast<float>((kBucketBase + i) << 16);
      const float last = std::bit_cast<float>(((kBucketBase + i + 1) << 16) - 1);
      const int code = reference_code(first);
      bucket_code[i] = static_cast<std::uint8_t>(code);
      // What colour_code relies on: the bucket starts in its code's interval and holds at most
      // one further boundary.
      const bool starts_inside = boundary[code] <= first && first < boundary[code + 1];
      const bool one_boundary = code + 2 > 256 || last < boundary[code + 2];
      if (!starts_inside || !one_boundary) {
        throw std::logic_error("cpu::encode: a bucket holds two code boundaries");
      }
    }
  }
};

const CodeTable& code_table() {
  static const CodeTable table;
  return table;
}

// The code of one colour sample: 0 for NaN and below the first boundary, 255 from 1 on.
[[gnu::always_inline]] inline std::uint8_t colour_code(float v, const CodeTable& t) {
  const float clamped = v > 0.0f ? std::min(v, 1.0f) : 0.0f;
  const int index =
      static_cast<int>(std::bit_cast<std::uint32_t>(clamped) >> 16) - static_cast<int>(kBucketBase);
  const int safe = std::clamp(index, 0, kBuckets - 1);
  const int first = t.bucket_code[safe];
  const int code = first + (clamped >= t.boundary[first + 1] ? 1 : 0);
  return static_cast<std::uint8_t>(clamped >= 1.0f ? 255 : index < 0 ? 0 : code);
}

// Alpha is linear: clamped, scaled and rounded as the reference rounds it.
std::uint8_t alpha_code(float v) {
  const double clamped = v > 0.0f ? std::min(static_cast<double>(v), 1.0) : 0.0;
  return static_cast<std::uint8_t>(std::lround(clamped * 255.0));
}

template <int Channels>
[[gnu::always_inline]] inline void encode_row(const float* in, int width, std::uint8_t* out,
                                              const CodeTable& t) {
  for (int x = 0; x < width; ++x) {
    for (int k = 0; k < 3; ++k) out[x * Channels + k] = colour_code(in[x * Channels + k], t);
    if constexpr (Channels == 4) out[x * Channels + 3] = alpha_code(in[x * Channels + 3]);
  }
}

TONEMAP_CPU_VECTORISED
void encode_rgb(const float* in, int width, std::uint8_t* out, const CodeTable& t) {
  encode_row<3>(in, width, out, t);
}

TONEMAP_CPU_VECTORISED
void encode_rgba(const float* in, int width, std::uint8_t* out, const CodeTable& t) {
  encode_row<4>(in, width, out, t);
}

// srgb_encode in float: the polynomial pow, or the reference's own in double.
float encoded_value(float v, Math math) {
  if (math == Math::Libm) return static_cast<float>(srgb_encode(v));
  const float c = v > 0.0f ? std::min(v, 1.0f) : 0.0f;
  if (c >= 1.0f) return 1.0f;
  return c <= 0.0031308f ? 12.92f * c : 1.055f * pow_poly(c, 1.0f / 2.4f) - 0.055f;
}

// With dither the noise moves the rounding point, so the continuous value is needed.
void encode_dithered_row(const float* in, int width, int channels, int y, unsigned seed, Math math,
                         std::uint8_t* out) {
  for (int x = 0; x < width; ++x) {
    for (int c = 0; c < channels; ++c) {
      const float v = in[x * channels + c];
      const double encoded =
          c < 3 ? encoded_value(v, math) : (v > 0.0f ? std::min(static_cast<double>(v), 1.0) : 0.0);
      const double noisy = encoded * 255.0 + dither_noise(x, y, c, seed);
      out[x * channels + c] = static_cast<std::uint8_t>(std::clamp(std::lround(noisy), 0L, 255L));
    }
  }
}

}  // namespace

Image8 encode_srgb8(const Image& linear, bool dither, unsigned seed, const Options& options) {
  if (linear.channels != 3 && linear.channels != 4) {
    throw std::invalid_argument("cpu::encode_srgb8: the image needs RGB or RGBA channels");
  }
  Image8 out(linear.width, linear.height, linear.channels);
  const CodeTable& table = code_table();
  const auto row = linear.channels == 4 ? encode_rgba : encode_rgb;
  parallel_rows(linear.height, options, [&](int y) {
    const float* in = &linear.at(0, y);
    std::uint8_t* dst = &out.at(0, y);
    if (dither) {
      encode_dithered_row(in, linear.width, linear.channels, y, seed, options.math, dst);
    } else {
      row(in, linear.width, dst, table);
    }
  });
  return out;
}

}  // namespace tonemap::cpu
