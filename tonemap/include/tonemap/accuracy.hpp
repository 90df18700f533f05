// Error of the GPU pipeline against the reference, stage by stage (Goodnight et al. Table 2).
#pragma once

#include <string>
#include <vector>

#include "tonemap/gpu.hpp"
#include "tonemap/metrics.hpp"

namespace tonemap::gpu {

struct StageError {
  std::string stage;  // "scaled luminance", "convolution s=1", ..., "final image"
  ErrorMetrics error;
};

// Runs `image` through the reference and through `pipeline` (already in a current context)
// with `params` (zones > 0) and `precision`, and compares scaled luminance, the smallest and
// the largest convolution, V_m and the final linear image.
std::vector<StageError> stage_errors(Pipeline& pipeline, const Image& image,
                                     const ToneMapParams& params, Precision precision,
                                     BlurMethod blur = BlurMethod::Exact);

}  // namespace tonemap::gpu
