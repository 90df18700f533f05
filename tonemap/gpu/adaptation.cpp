#include "gpu/adaptation.hpp"

#include <cmath>

#include "gpu/program.hpp"

namespace tonemap::gpu {

AdaptationStage::AdaptationStage(Passes& passes) : passes_(passes), gl_(passes.gl) {
  program_ = build_program(gl_, version_header(passes.gles), "adaptation.frag");
  for (Target& t : state_) t = make_float_target(gl_, 1, 1);
}

AdaptationStage::~AdaptationStage() {
  if (!gl_.DeleteProgram) return;
  for (Target& t : state_) release(gl_, t);
  gl_.DeleteProgram(program_);
}

void AdaptationStage::run(const Target& statistics, long long pixels, double dt, bool reset,
                          const AdaptationParams& params) {
  const int next = 1 - current_;
  passes_.timer.begin(kName);
  const GLuint p = program_;
  passes_.use(p);
  passes_.bind_texture(0, statistics.texture);
  passes_.bind_texture(1, state_[current_].texture);
  gl_.Uniform1i(passes_.uniform(p, "u_stats"), 0);
  gl_.Uniform1i(passes_.uniform(p, "u_previous"), 1);
  // 1 / N in double on the CPU: N may exceed float's exact integers.
  gl_.Uniform1f(passes_.uniform(p, "u_inverse_count"),
                static_cast<float>(1.0 / static_cast<double>(pixels)));
  gl_.Uniform1f(passes_.uniform(p, "u_dt"), static_cast<float>(dt));
  gl_.Uniform1f(passes_.uniform(p, "u_dt_max"),
                std::isinf(params.dt_max) ? -1.0f : static_cast<float>(params.dt_max));
  gl_.Uniform1f(passes_.uniform(p, "u_tau_up"), static_cast<float>(params.tau_up));
  gl_.Uniform1f(passes_.uniform(p, "u_tau_down"), static_cast<float>(params.tau_down));
  gl_.Uniform1i(passes_.uniform(p, "u_reset"), reset || !has_state_);
  passes_.draw_into(state_[next]);
  current_ = next;
  has_state_ = true;
}

}  // namespace tonemap::gpu
