#include "gpu/stage_timer.hpp"

namespace tonemap::gpu {

namespace {

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

double finished_ms(const GladGLContext& gl, const std::function<void()>& work) {
  gl.Finish();
  const auto start = std::chrono::steady_clock::now();
  work();
  gl.Finish();
  return since(start);
}

void StageTimer::begin(const char* stage) {
  if (!enabled()) return;
  const std::string name = per_stage_ ? stage : "frame";
  if (open_ == name) return;
  end();
  gl_.Finish();
  open_ = name;
  start_ = std::chrono::steady_clock::now();
}

void StageTimer::end() {
  if (open_.empty()) return;
  gl_.Finish();
  frame_ms_[open_] += since(start_);
  open_.clear();
}

void StageTimer::collect() {
  end();
  ms_ = std::move(frame_ms_);
  frame_ms_.clear();
}

}  // namespace tonemap::gpu
