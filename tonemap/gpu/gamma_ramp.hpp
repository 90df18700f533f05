// The gamma-ramp pass (shaders/gamma_ramp.frag, reference/gamma_ramp.cpp): where the program
// set a gamma ramp, its frame read through it into a buffer of ours, which every later pass
// reads instead. Built, and its buffer allocated, only once a ramp is set.
#pragma once

#include <glad/gl.h>

#include "gpu/passes.hpp"
#include "gpu/program.hpp"
#include "tonemap/gamma_ramp.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

class GammaRampStage {
 public:
  static constexpr const char* kName = "gamma_ramp";

  explicit GammaRampStage(Passes& passes);
  ~GammaRampStage();
  GammaRampStage(const GammaRampStage&) = delete;
  GammaRampStage& operator=(const GammaRampStage&) = delete;

  // Uploads `ramp` (not empty; the channels of one size >= 2).
  void set_ramp(const GammaRamp& ramp);
  // The frame read through the ramp, in a buffer of `precision` of its size.
  FrameInput apply(const FrameInput& frame, Precision precision);
  // What the last apply() wrote.
  FrameInput last() const { return last_; }

 private:
  Passes& passes_;
  const GladGLContext& gl_;
  ProgramVariants programs_;
  GLuint ramp_ = 0;
  int size_ = 0;
  Target target_;
  GLenum target_format_ = 0;
  FrameInput last_;
};

}  // namespace tonemap::gpu
