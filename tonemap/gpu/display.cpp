#include "gpu/display.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "tonemap/reference.hpp"

#include "gpu/program.hpp"

namespace tonemap::gpu {

DisplayStage::DisplayStage(Passes& passes)
    : passes_(passes),
      gl_(passes.gl),
      programs_(passes.gl, version_header(passes.gles), "display.frag") {
  // The global operator into dithered sRGB, the shim's default: a shader that does not build
  // fails here.
  programs_.get(
      "#define LOCAL 0\n#define BLOCKS 0\n#define WHITE_MODE 0\n#define SATURATION 2\n"
      "#define OUTPUT 2\n#define INPUT_SRGB 0\n#define INPUT_EXPAND 0\n#define CURVE 0\n#define "
      "GAMUT 0\n#define LOG_DOMAIN 1\n#define VERTEX_STATE\n");
}

void DisplayStage::draw(const FrameInput& input, const Target& state, const Local* local,
                        const ToneMapParams& params, Output output, unsigned seed,
                        const Target& destination, const CurveTable* curve) {
  passes_.timer.begin(kName);
  // Burn-out is the global operator's alone (zones = 0).
  if (curve) local = nullptr;
  const int white_mode = params.zones > 0 || curve ? 0 : static_cast<int>(params.white.mode);
  const int saturation = params.saturation == 0 ? 0 : params.saturation == 1 ? 1 : 2;
  const PackedGaussians* packed = local ? local->packed : nullptr;
  std::string defines;
  if (packed) {
    defines = "#define ZONES " + std::to_string(packed->zones()) + "\n" +
              packed_layout_defines(packed->zones());
    // ES filters fp32 textures only with OES_texture_float_linear.
    if (passes_.gles && local->storage_max > 65504.0f && !gl_.OES_texture_float_linear)
      defines += "#define MANUAL_BILINEAR 1\n";
    else
      defines += "#define MANUAL_BILINEAR 0\n";
  }
  defines += "#define LOCAL " + std::to_string(packed ? 2 : local != nullptr) +
             "\n#define BLOCKS " + std::to_string(local && local->unsettled) +
             "\n#define WHITE_MODE " + std::to_string(white_mode) + "\n#define SATURATION " +
             std::to_string(saturation) + "\n#define OUTPUT " +
             std::to_string(static_cast<int>(output)) + "\n" + input_defines(input) +
             "#define CURVE " + std::to_string(curve != nullptr) + "\n#define GAMUT " +
             std::to_string(static_cast<int>(params.gamut)) + "\n";
  // Colour recovery and the encoding in the log domain where the output is 8-bit sRGB and
  // nothing needs the linear colour between them (display.frag, LOG_DOMAIN).
  const bool srgb_output = output == Output::Srgb || output == Output::SrgbDither;
  const bool log_domain = saturation == 2 && srgb_output && params.gamut == Gamut::Clip;
  // The state's scales from the vertex shader (fullscreen.vert).
  defines += "#define LOG_DOMAIN " + std::to_string(log_domain) + "\n#define VERTEX_STATE\n";
  const GLuint p = programs_.get(defines);
  passes_.use(p);
  passes_.set_input_uniforms(p, input);
  passes_.bind_texture(0, input.texture);
  passes_.bind_texture(1, state.texture);
  passes_.bind_texture(2, local ? local->selection : 0);
  passes_.bind_texture(3, local ? local->unsettled : 0);
  gl_.Uniform1i(passes_.uniform(p, "u_input"), 0);
  gl_.Uniform1i(passes_.uniform(p, "u_state"), 1);
  gl_.Uniform1i(passes_.uniform(p, "u_selection"), 2);
  gl_.Uniform1i(passes_.uniform(p, "u_unsettled"), 3);
  gl_.Uniform1f(passes_.uniform(p, "u_key"), static_cast<float>(params.key));
  gl_.Uniform1f(passes_.uniform(p, "u_max_lift"),
                static_cast<float>(std::min(params.max_lift, double{FLT_MAX})));
  gl_.Uniform1f(passes_.uniform(p, "u_white"), static_cast<float>(params.white.value));
  gl_.Uniform1f(passes_.uniform(p, "u_saturation"), static_cast<float>(params.saturation));
  gl_.Uniform1f(passes_.uniform(p, "u_largest_finite"), FLT_MAX);
  gl_.Uniform1f(passes_.uniform(p, "u_storage_max"), local ? local->storage_max : FLT_MAX);
  gl_.Uniform1ui(passes_.uniform(p, "u_seed"), seed);
  if (packed) {
    for (int k = 0; k < PackedGaussians::kLevels; ++k) {
      passes_.bind_texture(4 + k, packed->level(k));
      gl_.Uniform1i(passes_.uniform(p, ("u_level" + std::to_string(k)).c_str()), 4 + k);
    }
    float sharpening[kMaxZones];
    for (int i = 0; i < packed->zones(); ++i) {
      const double s = zone_scale(i);
      sharpening[i] = static_cast<float>(std::exp2(params.phi) * params.key / (s * s));
    }
    gl_.Uniform1fv(passes_.uniform(p, "u_sharpening"), packed->zones(), sharpening);
    gl_.Uniform1f(passes_.uniform(p, "u_epsilon"), static_cast<float>(params.epsilon));
  }
  if (curve) {
    passes_.bind_texture(4, curve->table);
    gl_.Uniform1i(passes_.uniform(p, "u_curve"), 4);
    gl_.Uniform4f(passes_.uniform(p, "u_curve_range"), curve->log_first, curve->log_scale,
                  curve->first_world, curve->first_display);
    gl_.Uniform2f(passes_.uniform(p, "u_curve_ends"), curve->at_zero, curve->last_display);
  }
  gl_.BindFramebuffer(GL_FRAMEBUFFER, destination.framebuffer);
  gl_.Viewport(0, 0, destination.width, destination.height);
  gl_.DrawArrays(GL_TRIANGLES, 0, 3);  // counted by the pipeline: once a frame
}

}  // namespace tonemap::gpu
