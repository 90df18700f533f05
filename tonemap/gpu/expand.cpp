#include "gpu/expand.hpp"

#include <string>

namespace tonemap::gpu {

ExpandStage::ExpandStage(Passes& passes)
    : passes_(passes),
      gl_(passes.gl),
      programs_(passes.gl, version_header(passes.gles), "expand.frag") {
  programs_.get("#define INPUT_SRGB 1\n");  // a shader that does not build fails here
}

ExpandStage::~ExpandStage() {
  if (!gl_.DeleteTextures) return;  // abandoned: the context is gone
  release(gl_, target_);
}

FrameInput ExpandStage::apply(const FrameInput& frame, const Expansion& expansion,
                              Precision precision) {
  const GLenum format = precision == Precision::Fp16 ? GL_RGBA16F : GL_RGBA32F;
  fit_float_target(gl_, target_, target_format_, frame.width, frame.height, format);
  passes_.timer.begin(kName);
  const GLuint program =
      programs_.get(std::string("#define INPUT_SRGB ") + (frame.srgb ? "1" : "0") + "\n");
  passes_.use(program);
  passes_.bind_texture(0, frame.texture);
  gl_.Uniform1i(passes_.uniform(program, "u_source"), 0);
  gl_.Uniform1f(passes_.uniform(program, "u_peak_over_white"),
                static_cast<float>(expansion.peak / expansion.white));
  gl_.Uniform1f(passes_.uniform(program, "u_inverse_white_squared"),
                static_cast<float>(1.0 / (expansion.white * expansion.white)));
  passes_.draw_into(target_);
  programs_.end_frame();
  last_ = {target_.texture, frame.width, frame.height, false};
  return last_;
}

}  // namespace tonemap::gpu
