// The sampling stage of Artusi et al. 2003 on the CPU, the reference twin of the GPU stage: a
// frame's world luminance reduced to N samples that represent its histogram, by one of the
// paper's three strategies, with temporal reuse (a fraction of the samples drawn anew each
// frame, the rest kept from earlier frames). docs/operators.md, "Sampling".
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "tonemap/raster.hpp"

namespace tonemap::sampling {

enum class Strategy {
  Exact,       // every pixel: the operator's own result, no curve
  Halton,      // point samples at Halton (2, 3) positions
  Downsample,  // box-filtered reduction: the mean of each cell of a grid of about N cells
  Random,      // filtered random: one jittered point per cell, the mean of its (2r+1)^2 window
};

// "exact", "halton", "downsample", "random"; throws ParameterError for any other word.
Strategy strategy_named(std::string_view word);
std::string_view strategy_name(Strategy strategy);

inline constexpr int kMinSamples = 256;
inline constexpr int kMaxSamples = 65536;

struct SamplingParams {
  Strategy strategy = Strategy::Halton;
  // N: 16384 is the fewest at which ward97's histogram meets the accuracy targets on the real
  // images (docs/operators.md, "Accuracy"); the other operators meet them from 4096.
  int samples = 16384;
  double refresh = 0.125;  // fraction of the N drawn anew each frame of a sequence, (0, 1]
                           // (the paper reuses each sample over 8 frames)
  int filter_radius = 1;   // Random: the window is (2 r + 1)^2 pixels (the paper's 3x3)
  std::uint32_t seed = 1;
  // Throws ParameterError naming the option and the value.
  void validate() const;
};

// The radical inverse of `index` in `base`: the Halton sequence's coordinate.
double halton(std::uint64_t index, unsigned base);

// The grid of cells Downsample and Random use for about n samples of a width x height frame:
// columns x rows, both within the frame's sides.
struct Grid {
  int columns = 1, rows = 1;
};
Grid sample_grid(int width, int height, int n);

// The box a sample is the mean of: [x0, x1) x [y0, y1) of the frame (one pixel for Halton).
struct SampleRect {
  int x0 = 0, y0 = 0, x1 = 1, y1 = 1;
};

class Sampler {
 public:
  explicit Sampler(const SamplingParams& params);

  // What a frame draws anew, without reading it: the boxes of slots first, first + 1, ...
  // (mod slots), rects.size() of them; the other slots keep their values. The GPU stage
  // gathers by it, draw() reads by it.
  struct Plan {
    size_t slots = 0;  // N: the samples the operator reads
    size_t first = 0;
    std::vector<SampleRect> rects;
  };
  // The plan of a width x height frame (Strategy::Exact has none: slots 0). reset, or a new
  // size: every slot anew; otherwise ceil(refresh N) of them, in rotation. Advances the
  // sampler as draw() does: call one or the other for a frame.
  const Plan& plan(int width, int height, bool reset);

  // This frame's samples of `luminance` (sanitised world luminance). reset (a single image, a
  // cut, a new size): every sample drawn anew; otherwise ceil(refresh N) of them, in rotation,
  // and the rest kept from earlier frames.
  std::span<const double> draw(const Plane& luminance, bool reset);
  // How many samples the last draw read anew from its frame.
  size_t drawn_last() const { return drawn_; }

 private:
  SampleRect slot_rect(size_t slot);

  SamplingParams params_;
  Plan plan_;
  Grid grid_;
  int width_ = 0, height_ = 0;
  std::vector<double> values_;
  std::vector<std::uint32_t> generation_;  // per slot: how often it was drawn
  std::uint64_t next_halton_ = 1;
  size_t cursor_ = 0, drawn_ = 0;
};

}  // namespace tonemap::sampling
