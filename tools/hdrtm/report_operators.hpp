// hdrtm report --operators: the sampled operators' error against run time (Artusi et al.
// 2003): for every operator and strategy, over sample counts and over segment counts, the GPU
// path's display luminance against the exact operator on every pixel (mean and RMS %, pixels
// within one 8-bit code) and its frame's cost; Pareto fronts per operator and image; written
// as operators.csv, .json, .md and gnuplot PNGs beside the main report.
#pragma once

#include <string>
#include <vector>

#include "tonemap/gpu.hpp"
#include "tonemap/raster.hpp"

namespace hdrtm {

struct OperatorReport {
  std::vector<std::string> images;
  std::vector<std::string> sizes;  // WxH the images are resampled to
  int frames = 3;                  // timed per configuration
  std::string out;                 // the report's folder
  bool plots = true;
};

// Writes the files; returns the rows written.
size_t write_operator_report(const OperatorReport& report, tonemap::gpu::HeadlessContext& context,
                             tonemap::gpu::Pipeline& pipeline);

// The report's resampling: each output pixel the box mean of the input pixels it covers.
tonemap::Image resample(const tonemap::Image& in, int width, int height);

}  // namespace hdrtm
