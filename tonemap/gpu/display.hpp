// The frame's last pass (display.frag): Ld from the global operator (reference/
// global_operator.cpp, Eq. 3, 4) or from the local operator's V_m (Eq. 5), colour recovery
// (reference/color_recovery.cpp, Eq. 6) and the output encoding (reference/encode.cpp). Three
// stages fused into one pass so that the frame is read and written once; their GLSL is
// global_operator.glsl, color_recovery.glsl and encode.glsl.
#pragma once

#include <glad/gl.h>

#include <map>
#include <string>

#include "gpu/gaussian_packed.hpp"
#include "gpu/passes.hpp"
#include "gpu/program.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/params.hpp"

namespace tonemap::gpu {

// A sampled operator's curve as the display pass reads it (gpu/sampled_operator.cpp): Ld at
// kSide^2 points uniform in ln Lw, row by row, in an RG32F texture whose texel i holds points
// i and i + 1 (the last repeats its own): a pixel interpolates between them with one fetch.
struct CurveTable {
  static constexpr int kSide = 64;  // display.frag's kCurveSide
  GLuint table = 0;
  float log_first = 0, log_scale = 0;  // point index = (ln Lw - log_first) * log_scale
  float first_world = 0, first_display = 0, last_display = 0, at_zero = 0;
};

class DisplayStage {
 public:
  static constexpr const char* kName = "display";

  explicit DisplayStage(Passes& passes);
  DisplayStage(const DisplayStage&) = delete;
  DisplayStage& operator=(const DisplayStage&) = delete;

  // What the pass writes: the encodings of tonemap/gpu.hpp, or for the stage tests the
  // display luminance (Ld, Lw, 0, 1).
  enum class Output { Linear, Srgb, SrgbDither, DisplayLuminance };

  // The local operator's results, where it ran: (V_m, 1) and, for zones = auto, one texel
  // per block, 1 where V_m holds (the others take V = L).
  struct Local {
    GLuint selection = 0;  // or, with the multiscale blurs:
    const PackedGaussians* packed = nullptr;
    GLuint unsettled = 0;
    float storage_max = 0;
  };

  // Writes the frame into `destination` (its size) from the input and the adapted `state`.
  // `local` null: the global operator (with burn-out), or with `curve` a sampled operator's
  // curve (the frame's white and key then play no part). The pass is compiled for the
  // configuration the first time a frame uses it (display.frag's defines), so that no pixel
  // branches on a parameter.
  void draw(const FrameInput& input, const Target& state, const Local* local,
            const ToneMapParams& params, Output output, unsigned seed, const Target& destination,
            const CurveTable* curve = nullptr);

  // The frame ends: programs of configurations it did not draw go.
  void end_frame() { programs_.end_frame(); }

 private:
  Passes& passes_;
  const GladGLContext& gl_;
  ProgramVariants programs_;  // display.frag, by its defines
};

}  // namespace tonemap::gpu
