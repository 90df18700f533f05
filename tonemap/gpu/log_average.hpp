// The log-average stage on the GPU (reference/log_average.cpp, Eq. 1), with the frame's range:
// block sums of log(delta + Lw), min and max Lw and the largest channel, and the samples
// sanitising replaced, reduced level by level down to 1x1 (log_average*.frag, .comp).
#pragma once

#include <glad/gl.h>

#include <map>
#include <string>
#include <vector>

#include "gpu/passes.hpp"
#include "gpu/program.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

class LogAverageStage {
 public:
  static constexpr const char* kName = "log_average";
  static constexpr int kBlock = 8;  // each texel of a level sums an 8x8 block of the one below

  explicit LogAverageStage(Passes& passes);
  ~LogAverageStage();
  LogAverageStage(const LogAverageStage&) = delete;
  LogAverageStage& operator=(const LogAverageStage&) = delete;

  // The levels for a frame size (nothing is reallocated while it stays the same).
  void resize(int width, int height);
  // zones = auto: the first level also holds each block's largest step between neighbours.
  void set_steps(bool on);
  // The sampled operators: every level also holds (sum of Lw, smallest positive Lw), at
  // attachment 2 (never with steps, which turns off). The first pass runs as fragments then.
  void set_moments(bool on);
  bool moments() const { return moments_; }

  // The first pass as a compute shader where there is one (Pipeline::set_reduction_path).
  bool set_path(Pipeline::ComputePath path);
  bool compute() const { return use_compute_; }

  // Auto: times both first passes on `input` once per frame size and keeps the faster
  // (before the frame's passes: no timer query may be open).
  void choose_path(const FrameInput& input, float delta);
  // Reads `samples` x `samples` pixels of each 8x8 block instead of all 64 (0: every pixel;
  // 1 or 2), where nothing needs every pixel: the log-average alone (log_average.frag).
  void set_sampling(int samples);
  // Frames below this many pixels (512 x 256: 2048 blocks) are read whole whatever the sampling.
  static constexpr long long kMinSampledPixels = 512 * 256;
  int sampling() const { return samples_; }
  // Reduces the frame; `exact` reads every pixel whatever the sampling (the frame's largest
  // luminance for white = max, the counts for a caller that reports them).
  void run(const FrameInput& input, float delta, bool exact);
  // Whether the last frame's statistics came from samples.
  bool sampled() const { return sampled_; }
  // The frame ends: first passes it did not use go.
  void end_frame() {
    first_.end_frame();
    level_programs_.end_frame();
  }

  // The first level (kBlock x kBlock sums) and its steps; the 1x1 result and its counts.
  const Target& blocks() const { return levels_.front().stats; }
  GLuint steps() const { return steps_; }
  const Target& result() const { return levels_.back().stats; }
  GLuint result_counts() const { return levels_.back().counts; }
  // With moments: at attachment 2 of result()'s framebuffer.
  GLuint result_moments() const { return levels_.back().moments; }
  long long pixels() const { return static_cast<long long>(width_) * height_; }

 private:
  struct Level {
    Target stats;        // RGBA32F: (sum of log(delta + Lw), min Lw, max Lw, largest channel)
    GLuint counts = 0;   // RGBA32UI at attachment 1: (NaN, +Inf, -Inf, negative)
    GLuint moments = 0;  // RGBA32F at attachment 2, with moments: (sum Lw, min positive Lw)
  };
  void attach_moments(Level& level);
  void detach_attachment_2(const Target& target);
  Level make_level(int width, int height);
  void release_levels();
  void use_first(GLuint program, const FrameInput& input, float delta);
  GLuint first_program(bool sampled, const FrameInput& input);
  void first_level_by_fragments(const FrameInput& input, float delta, bool sampled);
  void first_level_by_compute(const FrameInput& input, float delta);

  Passes& passes_;
  const GladGLContext& gl_;
  ProgramVariants first_;           // the first pass (log_average.frag), by its defines
  ProgramVariants level_programs_;  // log_average_levels.frag, by MOMENTS
  GLuint compute_ = 0;
  bool moments_ = false;
  int samples_ = 0;
  bool sampled_ = false;
  unsigned frame_ = 0;  // moves the samples from frame to frame
  Pipeline::ComputePath path_ = Pipeline::ComputePath::Auto;
  bool use_compute_ = false;
  bool measured_ = false;  // Auto: both paths timed for this frame size
  int width_ = 0, height_ = 0;
  std::vector<Level> levels_;  // the reduction's levels, the first kBlock x kBlock blocks
  GLuint steps_ = 0;           // R32F at attachment 2 of the first level
};

}  // namespace tonemap::gpu
