// The gaussian stage on the GPU (reference/gaussian.cpp, docs/operator.md §6): the local
// operator's blurs of L, exact with the reference's weights at full resolution (as fragment
// passes, or their compute twin), or for large scales on a pyramid of L (BlurMethod::Pyramid:
// box-downsampled, blurred with the remaining variance, bilinearly upsampled).
#pragma once

#include <glad/gl.h>

#include <functional>
#include <vector>

#include "gpu/passes.hpp"
#include "tonemap/gpu.hpp"

namespace tonemap::gpu {

// The pyramid level 2^k at which the pyramid blurs `zone`: k = floor(log2(sigma / 1.5)), so
// that at least 1.5 low-resolution pixels of blur remain to be done there.
int pyramid_level(int zone);
// The Gaussian scale applied at level k so that downsampling (a box of 2^k), this blur and
// bilinear upsampling add up to the variance of the full-resolution kernel.
double pyramid_scale(int zone, int level);
// How far (pixels) the blur of `zone` reaches, as computed by `method`.
int blur_reach(int zone, BlurMethod method);
// The mean L1 offset sum_u W(p, u) (|ux - px| + |uy - py|) of the blur of `zone` as computed
// by `method` (the largest over the phases of p): zones = auto bounds |V - L| by it times the
// largest step between neighbours.
double blur_mean_offset(int zone, BlurMethod method);

class GaussianStage {
 public:
  static constexpr const char* kName = "gaussian";

  explicit GaussianStage(Passes& passes);
  ~GaussianStage();
  GaussianStage(const GaussianStage&) = delete;
  GaussianStage& operator=(const GaussianStage&) = delete;

  // Buffers and programs for blurs of zones 0..zones-1 of width x height frames stored as
  // `storage` (GL_R16F or GL_R32F); zones = 0 frees them.
  void configure(int width, int height, GLenum storage, BlurMethod method, int zones);

  // The blurs' compute twin (Pipeline::set_blur_path), where the storage format can be an
  // image (not r16f in ES). `allow` false keeps a frame on the fragment passes: conditional
  // rendering, which leaves out scales a frame does not need, does not apply to dispatches.
  bool set_path(Pipeline::ComputePath path);
  void allow_compute(bool allow) { compute_allowed_ = allow; }
  bool compute() const { return use_compute_ && compute_ && compute_allowed_; }
  // Auto: times the full-resolution blur of `zone` with the pass that reads it (`reader`: on
  // llvmpipe a pass after image stores is slower, so the blur alone would mislead) both ways, once
  // per configuration, and keeps the faster. Before the frame's passes.
  void choose_path(int zone, const Target& scaled, const Target& into,
                   const std::function<void()>& reader);

  // A new frame: the pyramid is built again as the scales reach its levels.
  void start_frame() { levels_built_ = 0; }
  // V_zone: the Gaussian of zone_scale(zone) of `scaled` (L, full resolution) into `into`.
  void blur(int zone, const Target& scaled, const Target& into);

 private:
  struct Level {
    Target scaled, tmp, blurred;  // L at 2^-k, a horizontal pass, the blurred level
  };
  void release_all();
  void set_uniforms(GLuint program, const std::vector<float>& weights);
  void separable(double scale, const Target& source, const Target& tmp, const Target& into);
  void by_fragments(const std::vector<float>& weights, const Target& source, const Target& tmp,
                    const Target& into);
  void by_compute(const std::vector<float>& weights, const Target& source, const Target& tmp,
                  const Target& into);
  void build_levels(int k, const Target& scaled);

  Passes& passes_;
  const GladGLContext& gl_;
  GLuint fragment_ = 0, compute_ = 0, downsample_ = 0, upsample_ = 0;
  Pipeline::ComputePath path_ = Pipeline::ComputePath::Auto;
  bool use_compute_ = false, measured_ = false, compute_allowed_ = true;
  GLenum storage_ = 0;
  BlurMethod method_ = BlurMethod::Exact;
  int width_ = 0, height_ = 0, zones_ = 0;
  Target tmp_;                 // the horizontal pass at full resolution
  std::vector<Level> levels_;  // levels_[k - 1]: 2^k times smaller
  int levels_built_ = 0;       // of this frame
};

}  // namespace tonemap::gpu
