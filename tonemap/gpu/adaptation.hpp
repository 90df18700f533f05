// The adaptation stage on the GPU (reference/adaptation.cpp, docs/operator.md §8): the
// adapted log-luminance kept in a 1x1 texture and advanced each frame towards the log-average
// (adaptation.frag), so that no frame waits for a read-back.
#pragma once

#include <glad/gl.h>

#include "gpu/passes.hpp"
#include "tonemap/adaptation.hpp"

namespace tonemap::gpu {

class AdaptationStage {
 public:
  static constexpr const char* kName = "adaptation";

  explicit AdaptationStage(Passes& passes);
  ~AdaptationStage();
  AdaptationStage(const AdaptationStage&) = delete;
  AdaptationStage& operator=(const AdaptationStage&) = delete;

  // Advances the state by dt towards the frame's log-average: `statistics` is the log-average
  // stage's 1x1 result over `pixels` pixels. The first frame, or `reset`, adopts it.
  void run(const Target& statistics, long long pixels, double dt, bool reset,
           const AdaptationParams& params);

  // 1x1 RGBA32F: (l, exp(l) = the adapted L̄w, this frame's max Lw, the target held).
  const Target& state() const { return state_[current_]; }

 private:
  Passes& passes_;
  const GladGLContext& gl_;
  GLuint program_ = 0;
  Target state_[2];  // ping-pong: each frame reads one and writes the other
  int current_ = 0;
  bool has_state_ = false;
};

}  // namespace tonemap::gpu
