// GPU time per stage with GL timer queries (OpenGL 3.3; ES with EXT_disjoint_timer_query),
// for benchmarks: while on, every frame waits for its queries.
#pragma once

#include <glad/gl.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace tonemap::gpu {

class StageTimer {
 public:
  StageTimer(const GladGLContext& gl, bool gles) : gl_(gl), gles_(gles) {}
  ~StageTimer();
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

  // Returns whether timing is on (false where the context has no timer queries). `per_stage`
  // false times the whole frame with one query instead (stage "frame").
  bool enable(bool on, bool per_stage);
  bool enabled() const { return on_ && !paused_; }
  bool per_stage() const { return per_stage_; }
  // Trials that time themselves (compute_is_faster) pause the stage queries.
  void pause(bool paused) { paused_ = paused; }

  // Starts timing `stage`; consecutive passes of one stage share a query (each query ends with
  // a glFinish: a deferred renderer such as llvmpipe runs passes only when flushed).
  void begin(const char* stage);
  void end();
  // After a frame: milliseconds per stage that ran.
  void collect();
  const std::map<std::string, double>& last_ms() const { return ms_; }
  void clear() { ms_.clear(); }

 private:
  const GladGLContext& gl_;
  bool gles_;
  bool on_ = false, per_stage_ = true, paused_ = false;
  std::vector<GLuint> pool_;
  std::vector<std::pair<std::string, GLuint>> queries_;
  std::map<std::string, double> ms_;
  bool open_ = false;
};

}  // namespace tonemap::gpu
