// What bench and report share: frame sizes from the command line, and a pipeline's GPU time
// per stage over a few frames.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tonemap/frame_bench.hpp"
#include "tonemap/gpu.hpp"

namespace hdrtm {

// "WxH" with sides 1..16384; throws tonemap::ParameterError.
std::pair<int, int> parse_size(const std::string& text);

// The configurations bench and report sweep, and the frames each is timed over.
struct Sweep {
  std::vector<std::string> sizes;
  std::vector<std::string> zones{"0", "1", "2", "3", "4", "5", "6", "7", "8", "auto"};
  std::vector<std::string> blurs{"exact", "pyramid", "multiscale"};
  std::vector<std::string> precisions{"fp16", "fp32"};
  // The log-average's pixels of each 8x8 block (HDRSHIM_STATISTICS): all, 1 or 4.
  std::vector<std::string> statistics{"all"};
  int frames = 3;
};

// --size, --zones, --blur, --precision, --statistics and --frames for `sweep`.
void add_sweep_options(CLI::App& command, Sweep& sweep, const std::string& size_help);

// What a configuration costs on one frame, by the wall clock (tonemap/frame_bench.hpp): the
// whole frame and the copy unit (medians of interleaved runs), and the stages one by one
// (each bounded by a glFinish, so they add up to more than the frame).
struct FrameTiming {
  double frame_ms = 0, copy_ms = 0;
  double frame_cpu_ms = 0, copy_cpu_ms = 0;  // the process's CPU time (FrameBench::Times)
  std::map<std::string, double> stage_ms;    // medians over the frames
  int zones_run = 0;                         // the last frame's scales computed
  double copies() const { return frame_ms / copy_ms; }
};

// Times `pipeline` (parameters set) on `bench`'s frame: `frames` frames and copies
// alternating after a warm-up, then as many frames with the stages timed.
FrameTiming time_frames(tonemap::gpu::Pipeline& pipeline, tonemap::gpu::FrameBench& bench,
                        int frames);

// The fraction of pixels whose 8-bit sRGB encodings (each channel) differ by at most one code.
double display_match(const tonemap::ImageD& a, const tonemap::ImageD& b);

}  // namespace hdrtm
