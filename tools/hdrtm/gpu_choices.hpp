// The GPU options' words (--precision fp16|fp32, --blur exact|pyramid) as the pipeline's
// enums, in one place for every subcommand; the option checks admit only these words.
#pragma once

#include <string>

#include "tonemap/gpu.hpp"

namespace hdrtm {

inline tonemap::gpu::Precision precision_named(const std::string& name) {
  return name == "fp32" ? tonemap::gpu::Precision::Fp32 : tonemap::gpu::Precision::Fp16;
}

inline tonemap::gpu::BlurMethod blur_named(const std::string& name) {
  return name == "pyramid" ? tonemap::gpu::BlurMethod::Pyramid : tonemap::gpu::BlurMethod::Exact;
}

}  // namespace hdrtm
