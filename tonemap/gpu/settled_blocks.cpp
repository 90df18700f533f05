#include "gpu/settled_blocks.hpp"

#include <algorithm>
#include <cfloat>

#include "gpu/gaussian.hpp"
#include "gpu/program.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::gpu {

static_assert(LogAverageStage::kBlock == kSettleBlock, "blocks are the log-average's");

SettledBlocksStage::SettledBlocksStage(Passes& passes) : passes_(passes), gl_(passes.gl) {}

SettledBlocksStage::~SettledBlocksStage() {
  if (gl_.DeleteProgram) release_all();
}

void SettledBlocksStage::release_all() {
  release(gl_, window_tmp_);
  release(gl_, unsettled_);
  for (GLuint* p : {&window_, &settle_, &stencil_}) {
    gl_.DeleteProgram(*p);
    *p = 0;
  }
}

void SettledBlocksStage::configure(int blocks_wide, int blocks_high) {
  if (configured() && unsettled_.width == blocks_wide && unsettled_.height == blocks_high) return;
  release_all();
  if (blocks_wide == 0) return;
  const std::string header = version_header(passes_.gles);
  window_ = build_program(gl_, header, "settled_blocks_window.frag");
  settle_ = build_program(gl_, header, "settled_blocks.frag");
  stencil_ = build_program(gl_, header, "settled_blocks_stencil.frag");
  window_tmp_ = make_target(gl_, blocks_wide, blocks_high, GL_RGBA32F, GL_RGBA, GL_FLOAT);
  unsettled_ = make_target(gl_, blocks_wide, blocks_high, GL_R8, GL_RED, GL_UNSIGNED_BYTE);
}

void SettledBlocksStage::set_parameters(const ToneMapParams& params, BlurMethod blur,
                                        Precision precision) {
  int reach = 0;
  double mean_offset = 0;
  for (int z = 0; z < params.zones; ++z) {
    reach = std::max(reach, blur_reach(z, blur));
    mean_offset = std::max(mean_offset, blur_mean_offset(z, blur));
  }
  reach_ = (reach + kSettleBlock - 1) / kSettleBlock;
  mean_offset_ = mean_offset;
  key_ = static_cast<float>(params.key);
  max_lift_ = static_cast<float>(std::min(params.max_lift, double{FLT_MAX}));
  saturation_ = static_cast<float>(params.saturation);
  tolerance_ = static_cast<float>(params.zone_tolerance);
  storage_max_ = precision == Precision::Fp16 ? 65504.0f : 0x1p120f;
  // Half rounds to 2^-11 relative at each store: L, and up to three passes of each blur.
  storage_slack_ = precision == Precision::Fp16 ? 4.0f / 2048.0f : 0.0f;
}

// The window of every block along x, then along y with the decision.
GLuint SettledBlocksStage::run(const LogAverageStage& log_average, const Target& state) {
  passes_.timer.begin(kName);
  passes_.use(window_);
  passes_.bind_texture(0, log_average.blocks().texture);
  passes_.bind_texture(1, log_average.steps());
  gl_.Uniform1i(passes_.uniform(window_, "u_stats"), 0);
  gl_.Uniform1i(passes_.uniform(window_, "u_step"), 1);
  gl_.Uniform1i(passes_.uniform(window_, "u_reach"), reach_);
  passes_.draw_into(window_tmp_);
  const GLuint p = settle_;
  passes_.use(p);
  passes_.bind_texture(0, window_tmp_.texture);
  passes_.bind_texture(1, log_average.blocks().texture);
  passes_.bind_texture(2, state.texture);
  gl_.Uniform1i(passes_.uniform(p, "u_window"), 0);
  gl_.Uniform1i(passes_.uniform(p, "u_stats"), 1);
  gl_.Uniform1i(passes_.uniform(p, "u_state"), 2);
  gl_.Uniform1i(passes_.uniform(p, "u_reach"), reach_);
  gl_.Uniform1f(passes_.uniform(p, "u_mean_offset"), static_cast<float>(mean_offset_));
  gl_.Uniform1f(passes_.uniform(p, "u_key"), key_);
  gl_.Uniform1f(passes_.uniform(p, "u_max_lift"), max_lift_);
  gl_.Uniform1f(passes_.uniform(p, "u_saturation"), saturation_);
  gl_.Uniform1f(passes_.uniform(p, "u_tolerance"), tolerance_);
  gl_.Uniform1f(passes_.uniform(p, "u_storage_max"), storage_max_);
  gl_.Uniform1f(passes_.uniform(p, "u_storage_slack"), storage_slack_);
  const GLfloat zero[4] = {0, 0, 0, 0};
  gl_.BindFramebuffer(GL_FRAMEBUFFER, unsettled_.framebuffer);
  gl_.ClearBufferfv(GL_COLOR, 0, zero);
  const GLuint q = passes_.begin_occlusion();
  passes_.draw_into(unsettled_);
  passes_.end_occlusion();
  return q;
}

void SettledBlocksStage::mark_settled(const Target& selection) {
  passes_.timer.begin(kName);
  passes_.use(stencil_);
  passes_.bind_texture(0, unsettled_.texture);
  gl_.Uniform1i(passes_.uniform(stencil_, "u_unsettled"), 0);
  gl_.Uniform1i(passes_.uniform(stencil_, "u_mark"), 1);
  gl_.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  gl_.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  passes_.draw_into(selection);
  gl_.StencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  gl_.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

// Timed with the selection step it follows (a stage query ends with a finish).
GLuint SettledBlocksStage::count_open(const Target& selection) {
  passes_.use(stencil_);
  gl_.Uniform1i(passes_.uniform(stencil_, "u_mark"), 0);
  gl_.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  const GLuint q = passes_.begin_occlusion();
  passes_.draw_into(selection);
  passes_.end_occlusion();
  gl_.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  return q;
}

}  // namespace tonemap::gpu
