// The fast CPU path: every stage of docs/operator.md in single precision, on every core and
// vectorised, beside the double-precision reference (reference.hpp), which stays the oracle it
// is tested against (tests/cpu/). One function per stage, as the reference's; tone_map runs a
// frame through them in place. docs/hdrtm.md gives its accuracy, speed and memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tonemap/params.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/raster.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::cpu {

// How the local operator's Gaussians are computed.
enum class Blur {
  // The reference's pixel-integrated kernels (operator.md §6) in float, rows then columns:
  // its cost grows with the radius (3 to 55 taps).
  Direct,
  // Deriche's fourth-order recursive filter from zone kFirstRecursiveZone on (the direct
  // kernels below it, where the recursive approximation is poor): a cost independent of the
  // scale, an approximation of the reference's kernel (gaussian.cpp gives its error).
  Recursive,
};
// How pow (colour recovery, dithered encoding) and log (the log-average) are evaluated.
enum class Math {
  Polynomial,  // vectorised polynomials (cpu/simd_math.hpp), a few float ulps
  Libm,        // the C library's powf and log, one call a sample
};

struct Options {
  Blur blur = Blur::Direct;
  Math math = Math::Polynomial;
  int threads = 0;  // 0: every core the process may run on (cpu/parallel.hpp)
};

// "direct" / "recursive", "polynomial" / "libm"; the parsers throw std::invalid_argument.
std::string blur_name(Blur blur);
Blur blur_named(const std::string& name);
std::string math_name(Math math);
Math math_named(const std::string& name);

// The first zone whose Blur::Recursive blur is recursive (sigma = 1.6^5 / 4 = 2.6 px).
inline constexpr int kFirstRecursiveZone = 5;

// A plane of width * height floats, row-major: what every stage below reads and writes.
// Rows are `stride` floats apart, an odd multiple of 64 bytes: rows 4 KB apart (a 1024-wide
// plane) all fall into the same L1 cache set, and a vertical blur, which reads up to 55 rows
// at once, then ran at a third of its speed. Stages write every sample of their output before
// reading it, so planes are not cleared.
class FloatPlane {
 public:
  FloatPlane() = default;
  FloatPlane(int width, int height);
  ~FloatPlane();
  FloatPlane(FloatPlane&& other) noexcept;
  FloatPlane& operator=(FloatPlane&& other) noexcept;
  FloatPlane(const FloatPlane&) = delete;
  FloatPlane& operator=(const FloatPlane&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  size_t size() const { return static_cast<size_t>(width_) * height_; }  // samples, not floats
  size_t stride() const { return stride_; }
  float* row(int y) { return data_ + y * stride_; }
  const float* row(int y) const { return data_ + y * stride_; }
  float& at(int x, int y) { return row(y)[x]; }
  float at(int x, int y) const { return row(y)[x]; }

 private:
  int width_ = 0, height_ = 0;
  size_t stride_ = 0;
  float* data_ = nullptr;
  void* mapping_ = nullptr;  // large planes: their own mapping (float_plane.cpp), bytes_ long
  size_t bytes_ = 0;
};

// luminance.cpp: Rec. 709 luminance of the sanitised channels (evaluated in double as the
// reference's, rounded to float) into `world_luminance`, which must be the image's size;
// returns the counts of samples sanitised.
SanitizeCounts luminance(const Image& image, FloatPlane& world_luminance, const Options& options);

// log_average.cpp: Eq. 1 over a plane, accumulated in double (compensated across rows).
double log_average(const FloatPlane& world_luminance, double delta, const Options& options);

// gaussian.cpp: V of zone `zone` (scale 1.6^zone, 0..7) of `in` into `out` (same size,
// another plane), borders clamped to the edge. Samples are clamped into [0, FLT_MAX]: a
// recursive filter's small negative lobes and float overflow of the largest values never
// reach the activity as a negative or infinite surround.
void gaussian_blur(const FloatPlane& in, FloatPlane& out, int zone, const Options& options);

// settled_blocks.cpp: zones = auto's blocks (operator.md §6a), from float luminances, with
// the reference's decision (settled_from_statistics) and the reach of the reference's kernels.
SettledBlocks settled_blocks(const Image& image, const FloatPlane& world_luminance, double scale,
                             double saturation, double tolerance, int zones,
                             const Options& options);

struct LocalResult {
  std::vector<size_t> zone_counts;  // pixels per zone (settled pixels not included)
  size_t settled_pixels = 0;
  int zones_run = 0;
};
// local_operator.cpp: Eq. 4 and 5 in world units (the blurs of Lw; the key cancels from the
// activity, 2^phi a / s^2 / (a / Lbar) = 2^phi Lbar / s^2), writing Ld = Lw / (Lbar / a + V_m)
// into `display`; settled pixels (zones = auto) take V = Lw, the global operator.
LocalResult local_operator(const FloatPlane& world_luminance, double key_luminance,
                           const ToneMapParams& params, const SettledBlocks* settled,
                           FloatPlane& display, const Options& options);

// global_operator.cpp: Eq. 3 / 4 for every pixel of `image` in place, with colour recovery
// (the image becomes its linear display values). Ld is the reference's, in double.
void global_operator(Image& image, double scale, double white, double saturation,
                     const Options& options);

// color_recovery.cpp: Eq. 6 in place, C_d = min((C_w / Lw)^saturation Ld, FLT_MAX), black
// where Lw = 0; alpha is sanitised and kept. `display` holds Ld per pixel.
void color_recovery(Image& image, const FloatPlane& display, double saturation,
                    const Options& options);

// encode.cpp: 8-bit sRGB of linear float samples, as tonemap::encode_srgb8 encodes them
// (clamped to [0, 1], alpha linear). Without dither each sample's code is the reference's
// encoding of the same value exactly (a table of the reference's own code boundaries).
Image8 encode_srgb8(const Image& linear, bool dither, unsigned seed, const Options& options);

// pipeline.cpp: one frame through every stage, the image overwritten with its linear display
// values (as tone_map's result, in float). The result has every field but `image`.
FrameResult tone_map(Image& image, const ToneMapParams& params,
                     const KeyLuminance& key_luminance = {}, const Options& options = {});

}  // namespace tonemap::cpu
