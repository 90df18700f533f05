#include "gpu/stage_timer.hpp"

namespace tonemap::gpu {

StageTimer::~StageTimer() {
  if (gl_.DeleteQueries && !pool_.empty())
    gl_.DeleteQueries(static_cast<GLsizei>(pool_.size()), pool_.data());
}

bool StageTimer::enable(bool on, bool per_stage) {
  per_stage_ = per_stage;
  on_ = on && (!gles_ || (gl_.EXT_disjoint_timer_query && gl_.GetQueryObjectui64vEXT));
  return on_;
}

void StageTimer::begin(const char* stage) {
  if (!enabled()) return;
  if (open_ && (!per_stage_ || queries_.back().first == stage)) return;
  end();
  if (queries_.size() == pool_.size()) {
    GLuint q = 0;
    gl_.GenQueries(1, &q);
    pool_.push_back(q);
  }
  const GLuint q = pool_[queries_.size()];
  queries_.emplace_back(stage, q);
  gl_.BeginQuery(GL_TIME_ELAPSED, q);
  open_ = true;
}

void StageTimer::end() {
  if (!open_) return;
  gl_.Finish();
  gl_.EndQuery(GL_TIME_ELAPSED);
  open_ = false;
}

void StageTimer::collect() {
  end();
  ms_.clear();
  for (const auto& [stage, q] : queries_) {
    GLuint64 ns = 0;
    if (gles_) {
      gl_.GetQueryObjectui64vEXT(q, GL_QUERY_RESULT, &ns);
    } else {
      gl_.GetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);
    }
    ms_[stage] += static_cast<double>(ns) * 1e-6;
  }
  queries_.clear();
  // EXT_disjoint_timer_query: a disjoint event (clock change, power state) spoils the frame.
  if (gles_) {
    GLint disjoint = 0;
    gl_.GetIntegerv(GL_GPU_DISJOINT_EXT, &disjoint);
    if (disjoint) ms_.clear();
  }
}

}  // namespace tonemap::gpu
