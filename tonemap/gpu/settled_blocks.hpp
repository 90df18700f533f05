// The settled-blocks stage on the GPU (reference/settled_blocks.cpp, docs/operator.md §6a),
// for zones = auto: per 8x8 block, whether some choice of scale could still move a display
// value by the tolerance (settled_blocks*.frag); settled blocks take the global operator and
// their pixels are closed before the first scale.
#pragma once

#include <glad/gl.h>

#include "gpu/log_average.hpp"
#include "gpu/passes.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/params.hpp"

namespace tonemap::gpu {

class SettledBlocksStage {
 public:
  static constexpr const char* kName = "settled_blocks";

  explicit SettledBlocksStage(Passes& passes);
  ~SettledBlocksStage();
  SettledBlocksStage(const SettledBlocksStage&) = delete;
  SettledBlocksStage& operator=(const SettledBlocksStage&) = delete;

  // Buffers of one texel per block (0 x 0 frees them).
  void configure(int blocks_wide, int blocks_high);
  bool configured() const { return unsettled_.texture != 0; }
  // The reach and mean offset of the blurs of `params.zones` scales by `blur` (gaussian.hpp).
  void set_parameters(const ToneMapParams& params, BlurMethod blur, Precision precision);

  // Marks the unsettled blocks of the frame from the log-average stage's first level (with its
  // steps) and the adapted state; returns the occlusion query that counts them.
  GLuint run(const LogAverageStage& log_average, const Target& state);
  // Closes (stencil 1) the pixels of settled blocks in `selection`'s stencil buffer.
  void mark_settled(const Target& selection);
  // Counts the pixels of `selection` still open (stencil 0) into the query returned.
  GLuint count_open(const Target& selection);

  // One R8 texel per block: 1 where unsettled.
  GLuint unsettled() const { return unsettled_.texture; }

 private:
  void release_all();

  Passes& passes_;
  const GladGLContext& gl_;
  GLuint window_ = 0, settle_ = 0, stencil_ = 0;
  Target window_tmp_, unsettled_;
  int reach_ = 0;  // the largest blur's reach in blocks
  double mean_offset_ = 0;
  float key_ = 0, max_lift_ = 0, saturation_ = 0, tolerance_ = 0, storage_max_ = 0,
        storage_slack_ = 0;
};

}  // namespace tonemap::gpu
