// The expand pass (shaders/expand.frag, reference/expand.cpp): a program's 8-bit display values
// expanded into radiance (Banterle et al. 2006) in a buffer of ours, which every later pass
// reads as linear input. Built, and its buffer allocated, only once an expansion is set.
#pragma once

#include <glad/gl.h>

#include "gpu/passes.hpp"
#include "gpu/program.hpp"
#include "tonemap/expand.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

class ExpandStage {
 public:
  static constexpr const char* kName = "expand";

  explicit ExpandStage(Passes& passes);
  ~ExpandStage();
  ExpandStage(const ExpandStage&) = delete;
  ExpandStage& operator=(const ExpandStage&) = delete;

  // The frame expanded into a linear buffer of `precision` of its size.
  FrameInput apply(const FrameInput& frame, const Expansion& expansion, Precision precision);
  // What the last apply() wrote.
  FrameInput last() const { return last_; }

 private:
  Passes& passes_;
  const GladGLContext& gl_;
  ProgramVariants programs_;
  Target target_;
  GLenum target_format_ = 0;
  FrameInput last_;
};

}  // namespace tonemap::gpu
