#include "gpu/display.hpp"

#include <cfloat>

#include "gpu/program.hpp"

namespace tonemap::gpu {

DisplayStage::DisplayStage(Passes& passes) : passes_(passes), gl_(passes.gl) {
  program_ = build_program(gl_, version_header(passes.gles), "display.frag");
}

DisplayStage::~DisplayStage() {
  if (gl_.DeleteProgram) gl_.DeleteProgram(program_);
}

void DisplayStage::draw(const FrameInput& input, const Target& state, const Local* local,
                        const ToneMapParams& params, Output output, unsigned seed,
                        const Target& destination) {
  passes_.timer.begin(kName);
  const GLuint p = program_;
  passes_.use(p);
  passes_.bind_texture(0, input.texture);
  passes_.bind_texture(1, state.texture);
  passes_.bind_texture(2, local ? local->selection : 0);
  passes_.bind_texture(3, local ? local->unsettled : 0);
  gl_.Uniform1i(passes_.uniform(p, "u_input"), 0);
  gl_.Uniform1i(passes_.uniform(p, "u_state"), 1);
  gl_.Uniform1i(passes_.uniform(p, "u_selection"), 2);
  gl_.Uniform1i(passes_.uniform(p, "u_unsettled"), 3);
  gl_.Uniform1i(passes_.uniform(p, "u_local"), local != nullptr);
  gl_.Uniform1i(passes_.uniform(p, "u_blocks"), local && local->unsettled);
  gl_.Uniform1f(passes_.uniform(p, "u_key"), static_cast<float>(params.key));
  // Burn-out is the global operator's alone (zones = 0).
  gl_.Uniform1i(passes_.uniform(p, "u_white_mode"),
                params.zones > 0 ? 0 : static_cast<int>(params.white.mode));
  gl_.Uniform1f(passes_.uniform(p, "u_white"), static_cast<float>(params.white.value));
  gl_.Uniform1f(passes_.uniform(p, "u_saturation"), static_cast<float>(params.saturation));
  gl_.Uniform1f(passes_.uniform(p, "u_largest_finite"), FLT_MAX);
  gl_.Uniform1f(passes_.uniform(p, "u_storage_max"), local ? local->storage_max : FLT_MAX);
  gl_.Uniform1i(passes_.uniform(p, "u_input_srgb"), input.srgb);
  gl_.Uniform1i(passes_.uniform(p, "u_encoding"), static_cast<int>(output));
  gl_.Uniform1ui(passes_.uniform(p, "u_seed"), seed);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, destination.framebuffer);
  gl_.Viewport(0, 0, destination.width, destination.height);
  gl_.DrawArrays(GL_TRIANGLES, 0, 3);  // counted by the pipeline: once a frame
}

}  // namespace tonemap::gpu
