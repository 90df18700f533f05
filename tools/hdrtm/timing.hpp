// What bench and report share: frame sizes from the command line, and a pipeline's GPU time
// per stage over a few frames.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tonemap/gpu.hpp"

namespace hdrtm {

// "WxH" with sides 1..16384; throws tonemap::ParameterError.
std::pair<int, int> parse_size(const std::string& text);

// The configurations bench and report sweep, and the frames each is timed over.
struct Sweep {
  std::vector<std::string> sizes;
  std::vector<std::string> zones{"0", "1", "2", "3", "4", "5", "6", "7", "8", "auto"};
  std::vector<std::string> blurs{"exact", "pyramid"};
  std::vector<std::string> precisions{"fp16", "fp32"};
  int frames = 3;
};

// --size, --zones, --blur, --precision and --frames for `sweep`.
void add_sweep_options(CLI::App& command, Sweep& sweep, const std::string& size_help);

struct StageTimes {
  std::map<std::string, double> stage_ms;  // per stage, the median over the frames
  double total_ms = 0;
  tonemap::ImageD last;  // the last frame's linear result
  int zones_run = 0;     // the last frame's scales computed
};

// Runs `frames` timed frames of `image` (after one warm-up) through `pipeline`, whose
// timing must be on.
StageTimes time_frames(tonemap::gpu::Pipeline& pipeline, const tonemap::Image& image, int frames);

// The fraction of pixels whose 8-bit sRGB encodings (each channel) differ by at most one code.
double display_match(const tonemap::ImageD& a, const tonemap::ImageD& b);

}  // namespace hdrtm
