// The sampled path's stage (Artusi et al. 2003): N samples of the frame's luminance gathered
// by one pass (sample_luminance.frag) into a small float target, read back through pixel-pack
// buffers with the frame's adapted state and statistics; the operator runs on them on the
// CPU and its fitted curve becomes the display pass's lookup table (display.frag, CURVE).
// The samples' positions are the CPU twin's (sampling::Sampler::plan), so the GPU gathers
// exactly what tonemap::OperatorFrames reads.
#pragma once

#include <glad/gl.h>

#include <memory>
#include <vector>

#include "gpu/display.hpp"
#include "gpu/passes.hpp"
#include "gpu/program.hpp"
#include "gpu/sorted_samples.hpp"
#include "tonemap/curve.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/operators.hpp"
#include "tonemap/sampling.hpp"

namespace tonemap::gpu {

class SampledOperatorStage {
 public:
  static constexpr const char* kName = "sampled_operator";
  // Texels of the curve's table: uniform in log Lw from the first knot to the last.
  static constexpr int kTableSide = CurveTable::kSide;
  static constexpr int kTableSize = kTableSide * kTableSide;

  explicit SampledOperatorStage(Passes& passes);
  ~SampledOperatorStage();
  SampledOperatorStage(const SampledOperatorStage&) = delete;
  SampledOperatorStage& operator=(const SampledOperatorStage&) = delete;

  // A new operator, or reinhard02's parameters changed: the samples start again.
  void configure(const SampledOperator& op, const ToneMapParams& reinhard);

  // The frame's samples into the next read-back slot, with `state` (the adapted state, 1x1)
  // and `statistics` (the log-average stage's 1x1 result) of the same frame.
  void gather(const FrameInput& frame, const Target& state, const Target& statistics, double dt,
              bool reset);
  // Curves from slots that have arrived: without `wait`, those whose fences have passed;
  // with it, the newest queued too. Each arrival advances the operator (its time-dependent
  // state sees every frame's dt in order); the newest sets the table.
  void collect(bool wait);
  // Whether a curve has arrived since the last configure() (or reset).
  bool ready() const { return curve_ready_; }

  // What the display pass binds: the table (RG32F, kTableSide^2, as CurveTable says) and its
  // uniforms.
  const CurveTable& lookup() const { return lookup_; }
  const ToneCurve& curve() const { return curve_; }

 private:
  struct Slot {
    GLuint buffer = 0;
    GLsync fence = nullptr;
    double dt = 0;
    bool reset = false;
    size_t samples = 0;
    unsigned long long order = 0;  // when it was queued
  };
  void upload_rects(const sampling::Sampler::Plan& plan);
  void arrive(const Slot& slot, const void* mapped);
  void set_table();

  Passes& passes_;
  const GladGLContext& gl_;
  ProgramVariants programs_;  // sample_luminance.frag, by INPUT_SRGB and INPUT_EXPAND
  SampledOperator op_;
  std::unique_ptr<operators::GlobalOperator> operator_;
  // Operators with an adaptation model of their own read the frame's log-average; the others
  // the adapted one, so that every operator follows the scene in time as Reinhard's does.
  bool own_adaptation_ = false;
  std::unique_ptr<sampling::Sampler> sampler_;
  int width_ = 0, height_ = 0;
  size_t slots_ = 0;          // N of the current plan
  std::vector<GLint> rects_;  // per slot: x0, y0, x1, y1 of the box it averages
  GLuint rect_texture_ = 0;   // RGBA32I, kRowSlots x rows
  Target samples_;            // R32F, kRowSlots x rows
  Slot slots_ring_[2];
  int next_ = 0;
  unsigned long long queued_ = 0;
  std::vector<double> values_;  // the samples of the newest arrival, slot by slot
  SortedSamples sorted_;        // the same, ascending, kept from arrival to arrival
  ToneCurve curve_;
  CurveTable lookup_;
  bool curve_ready_ = false;
};

}  // namespace tonemap::gpu
