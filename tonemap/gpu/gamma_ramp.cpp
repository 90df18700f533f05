#include "gpu/gamma_ramp.hpp"

#include <stdexcept>
#include <vector>

namespace tonemap::gpu {

GammaRampStage::GammaRampStage(Passes& passes)
    : passes_(passes),
      gl_(passes.gl),
      programs_(passes.gl, version_header(passes.gles), "gamma_ramp.frag") {}

GammaRampStage::~GammaRampStage() {
  if (!gl_.DeleteTextures) return;  // abandoned: the context is gone
  gl_.DeleteTextures(1, &ramp_);
  release(gl_, target_);
}

void GammaRampStage::set_ramp(const GammaRamp& ramp) {
  if (!ramp.well_formed())
    throw std::invalid_argument("gamma ramp: the channels need the same size, >= 2");
  std::vector<float> texels(static_cast<size_t>(ramp.size()) * 4, 0.0f);
  for (int i = 0; i < ramp.size(); ++i)
    for (int c = 0; c < 3; ++c) texels[4 * i + c] = ramp.channel(c)[i] / 65535.0f;
  if (ramp.size() != size_) {
    gl_.DeleteTextures(1, &ramp_);
    ramp_ = make_texture(gl_, ramp.size(), 1, GL_RGBA32F, GL_RGBA, GL_FLOAT);
    size_ = ramp.size();
  }
  gl_.BindTexture(GL_TEXTURE_2D, ramp_);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  gl_.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, size_, 1, GL_RGBA, GL_FLOAT, texels.data());
}

FrameInput GammaRampStage::apply(const FrameInput& frame, Precision precision) {
  const GLenum format = precision == Precision::Fp16 ? GL_RGBA16F : GL_RGBA32F;
  fit_float_target(gl_, target_, target_format_, frame.width, frame.height, format);
  passes_.timer.begin(kName);
  const GLuint program =
      programs_.get(std::string("#define INPUT_SRGB ") + (frame.srgb ? "1" : "0") + "\n");
  passes_.use(program);
  passes_.bind_texture(0, frame.texture);
  passes_.bind_texture(1, ramp_);
  gl_.Uniform1i(passes_.uniform(program, "u_source"), 0);
  gl_.Uniform1i(passes_.uniform(program, "u_ramp"), 1);
  gl_.Uniform1i(passes_.uniform(program, "u_size"), size_);
  passes_.draw_into(target_);
  programs_.end_frame();
  last_ = {target_.texture, frame.width, frame.height, frame.srgb, std::nullopt};
  return last_;
}

}  // namespace tonemap::gpu
