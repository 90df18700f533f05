// The local operator on the GPU (reference/local_operator.cpp, Eq. 4, 5; Goodnight et al.):
// L in the storage precision, the blurs at s_i = 1.6^i (the gaussian stage), and the
// cumulative selection of V_m two V buffers at a time, under a stencil test that closes each
// pixel once its zone is found (local_operator*.frag). With zones = auto, the settled blocks'
// pixels are closed first, and each further scale runs only while the previous step left a
// pixel open (conditional rendering: the GPU decides, the CPU never waits).
#pragma once

#include <glad/gl.h>

#include "gpu/gaussian.hpp"
#include "gpu/gaussian_packed.hpp"
#include "gpu/passes.hpp"
#include "gpu/settled_blocks.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/params.hpp"

namespace tonemap::gpu {

class LocalOperatorStage {
 public:
  static constexpr const char* kName = "local_operator";

  explicit LocalOperatorStage(Passes& passes);
  ~LocalOperatorStage();
  LocalOperatorStage(const LocalOperatorStage&) = delete;
  LocalOperatorStage& operator=(const LocalOperatorStage&) = delete;

  // Buffers for width x height frames of `params.zones` scales (0 frees them all).
  void configure(int width, int height, const ToneMapParams& params, Precision precision,
                 BlurMethod blur);
  bool configured() const { return storage_ != 0; }
  GaussianStage& gaussian() { return gaussian_; }
  // The multiscale blurs, where BlurMethod::Multiscale is configured (else null): the display
  // pass selects V_m from them.
  const PackedGaussians* packed() const { return multiscale_ ? &packed_ : nullptr; }

  // Auto blur path: times the blurs before the frame's passes (no timer query open).
  void choose_blur_path();
  // The frame's scales. `settled` (zones = auto) has run: `settled_query` counts its
  // unsettled blocks.
  void run(const FrameInput& input, const Target& state, SettledBlocksStage* settled,
           GLuint settled_query);
  // zones = auto: the scales the newest frame to reach the CPU ran (FrameStatistics).
  void note_zones_run(int zones) { last_zones_run_ = zones; }
  // Whether this frame checked after each scale whether a pixel was still open.
  bool stepwise() const { return stepwise_; }

  // What the stage tests read: L; V_m with 1 (RG); the largest scale's blur of L,
  // recomputed at every pixel (the frame computes it only where a pixel still needs it).
  const Target& scaled() const { return scaled_; }
  const Target& selection() const { return selection_; }
  const Target& largest_convolution();
  // The largest value of the local buffers: half's largest, or in fp32 2^120, so that no
  // blur, box sum or interpolation of them overflows to +Inf (inf - inf is NaN).
  float storage_max() const { return precision_ == Precision::Fp16 ? 65504.0f : 0x1p120f; }

 private:
  void release_all();
  void allocate_selection(int width, int height, GLenum storage);
  void scale(const FrameInput& input, const Target& state);
  void select(int zone, bool last);

  Passes& passes_;
  const GladGLContext& gl_;
  GaussianStage gaussian_;
  PackedGaussians packed_;
  bool multiscale_ = false;
  // local_operator_scale.frag for linear and sRGB input, each plain and expanded, when used
  GLuint scale_[4] = {0, 0, 0, 0};
  GLuint select_ = 0;
  GLenum storage_ = 0;  // GL_R16F or GL_R32F; 0 while there are no buffers
  Precision precision_ = Precision::Fp16;
  BlurMethod blur_ = BlurMethod::Exact;
  ToneMapParams params_;
  // L, V_i and V_{i+1}, the selection (V_m, 1), and a stencil buffer shared by the last three.
  Target scaled_, blurred_[2], selection_;
  GLuint stencil_ = 0;  // renderbuffer, DEPTH24_STENCIL8
  int current_ = 0;     // which of blurred_ holds V_i
  // zones = auto: after a frame with no scale (every block settled) the next checks once
  // whether the local operator is needed at all, not once a step (each check waits for the
  // GPU on a deferred renderer); so does one after a frame that needed every scale, except
  // every kProbeFrames-th, which looks again for an early stop. The result is the same.
  static constexpr int kProbeFrames = 8;
  int last_zones_run_ = -1;
  int frames_since_probe_ = 0;
  bool stepwise_ = false;
};

}  // namespace tonemap::gpu
