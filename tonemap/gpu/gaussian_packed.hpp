// The gaussian stage's multiscale method (BlurMethod::Multiscale): every scale of the local
// operator in a few passes, four scales to a pass (one a channel, each tap fetched once): the
// small scales at full resolution with the reference's kernels; the middle ones at half
// resolution from the largest small one, box-downsampled, and the large ones at a quarter
// from the largest middle one, each blurred with the variance that remains and read back
// bilinearly. Building each level on the blur below it keeps the kernels close to Gaussian
// (a box and a tent of a smooth source, not of L). The display pass reads
// the levels and selects V_m itself (display.frag, LOCAL 2), so no scale needs a pass of its
// own and no V is stored at full resolution but the small ones.
#pragma once

#include <glad/gl.h>

#include <array>
#include <string>
#include <vector>

#include "gpu/passes.hpp"
#include "gpu/program.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

// The level (0: full resolution, 1: half, 2: quarter) at which the multiscale method blurs
// `zone`, and the channel of that level's texture it lands in.
int packed_level(int zone);
int packed_channel(int zone);
// The scale (sigma = s / 4, in the level's pixels) of the kernel the multiscale method blurs
// `zone` with at its level, so that the chain the passes apply (the levels below, the boxes
// down, this kernel, bilinear back) has the reference kernel's variance on average over the
// phases of a pixel against the level's grid (solved in one dimension: the chain is separable).
double packed_scale(int zone);
// How far (pixels) that chain reaches, and its mean L1 offset in two dimensions, the largest
// over the phases (settled_blocks.cpp bounds zones = auto by them).
int packed_reach(int zone);
double packed_mean_offset(int zone);
// The layout as display.frag reads it: ZONE_LEVELS, ZONE_CHANNELS (one a zone) and LEVELS.
std::string packed_layout_defines(int zones);

class PackedGaussians {
 public:
  static constexpr int kLevels = 3;

  explicit PackedGaussians(Passes& passes);
  ~PackedGaussians();
  PackedGaussians(const PackedGaussians&) = delete;
  PackedGaussians& operator=(const PackedGaussians&) = delete;

  // Targets for width x height frames of `zones` scales stored as `storage` (GL_R16F or
  // GL_R32F); zones = 0 frees them.
  void configure(int width, int height, GLenum storage, int zones);
  bool configured() const { return zones_ > 0; }

  // Every scale of `scaled` (L, full resolution).
  void run(const Target& scaled);

  // Level k's blurred scales (RGBA; 0 where the level has none), and its size's factor 2^k.
  GLuint level(int k) const { return levels_[k].blurred.texture; }
  int zones() const { return zones_; }

 private:
  struct Level {
    int radius = 0;              // the largest kernel's of the level
    std::vector<float> weights;  // (2 radius + 1) x 4
    Target scaled;               // L at this level (level 0: none, the caller's)
    Target tmp, blurred;         // RGBA: the horizontal pass, the blurs
  };
  void release_all();

  Passes& passes_;
  const GladGLContext& gl_;
  ProgramVariants programs_;     // gaussian_packed.frag by radius and source
  ProgramVariants downsamples_;  // gaussian_downsample.frag by the channel it reads
  std::array<Level, kLevels> levels_;
  GLenum storage_ = 0;
  int width_ = 0, height_ = 0, zones_ = 0;
};

}  // namespace tonemap::gpu
