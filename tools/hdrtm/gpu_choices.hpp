// The GPU options' words (--precision fp16|fp32, --blur exact|pyramid|multiscale,
// --log-average-pass and
// --gaussian-pass auto|fragment|compute) as the pipeline's
// enums, in one place for every subcommand; the option checks admit only these words.
#pragma once

#include <string>

#include "tonemap/gpu.hpp"

namespace hdrtm {

inline tonemap::gpu::Precision precision_named(const std::string& name) {
  return name == "fp32" ? tonemap::gpu::Precision::Fp32 : tonemap::gpu::Precision::Fp16;
}

inline tonemap::gpu::BlurMethod blur_named(const std::string& name) {
  return tonemap::gpu::blur_method_named(name);
}

inline tonemap::gpu::Pipeline::ComputePath compute_path_named(const std::string& name) {
  using Path = tonemap::gpu::Pipeline::ComputePath;
  return name == "compute" ? Path::Compute : name == "fragment" ? Path::Fragment : Path::Auto;
}

inline std::string statistics_label(const std::string& word) {
  return word == "all" ? "all" : word + "/64";
}

}  // namespace hdrtm
