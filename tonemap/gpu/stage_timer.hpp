// Time per stage by the wall clock, for benchmarks: each stage's passes are bounded by a
// glFinish before and after, so what is measured is the work done, on any driver. (llvmpipe's
// GL_TIME_ELAPSED queries report a fraction of a full-screen pass's time, and a deferred
// renderer runs batched passes only when flushed; docs/gpu.md, "Measuring".) While on, every
// stage waits for the GPU: not for interactive use.
#pragma once

#include <glad/gl.h>

#include <chrono>
#include <functional>
#include <map>
#include <string>

namespace tonemap::gpu {

class StageTimer {
 public:
  explicit StageTimer(const GladGLContext& gl) : gl_(gl) {}

  // `per_stage` false times the whole frame as one interval instead (stage "frame").
  void enable(bool on, bool per_stage) {
    on_ = on;
    per_stage_ = per_stage;
  }
  bool enabled() const { return on_ && !paused_; }
  bool per_stage() const { return per_stage_; }
  // Trials that time themselves (compute_is_faster) pause the stage timing.
  void pause(bool paused) { paused_ = paused; }

  // Starts timing `stage` (finishing what came before); consecutive passes of one stage share
  // an interval.
  void begin(const char* stage);
  void end();
  // After a frame: milliseconds per stage that ran.
  void collect();
  const std::map<std::string, double>& last_ms() const { return ms_; }
  void clear() { ms_.clear(); }

 private:
  const GladGLContext& gl_;
  bool on_ = false, per_stage_ = true, paused_ = false;
  std::string open_;  // the stage being timed, "" when none
  std::chrono::steady_clock::time_point start_;
  std::map<std::string, double> frame_ms_, ms_;
};

// Milliseconds of the wall clock that `work` takes, bounded by glFinish on both sides.
double finished_ms(const GladGLContext& gl, const std::function<void()>& work);

}  // namespace tonemap::gpu
