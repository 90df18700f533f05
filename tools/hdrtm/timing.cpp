#include "timing.hpp"

#include "validators.hpp"

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "tonemap/encode.hpp"

namespace hdrtm {

std::pair<int, int> parse_size(const std::string& text) {
  const tonemap::FrameSize size = tonemap::parse_frame_size(text, 1, 16384);
  return {size.width, size.height};
}

void add_sweep_options(CLI::App& command, Sweep& sweep, const std::string& size_help) {
  using Id = tonemap::ParameterId;
  command.add_option("--size", sweep.sizes, size_help)->check(frame_size())->capture_default_str();
  add_parameter_list(command, Id::Zones, sweep.zones, "Zone counts 0..8 or auto (repeatable)");
  add_parameter_list(command, Id::Blur, sweep.blurs, "exact, pyramid and/or multiscale");
  add_parameter_list(command, Id::Precision, sweep.precisions, "fp16 and/or fp32");
  // The shim's HDRSHIM_STATISTICS (hdrtm map reads every pixel of a still).
  command
      .add_option("--statistics", sweep.statistics,
                  "The log-average from all, 1 or 4 pixels of each 8x8 block (repeatable)")
      ->check(parameter_check(Id::Statistics))
      ->capture_default_str();
  add_integer_option(command, "--frames", sweep.frames, 1, 1000,
                     "Timed frames per configuration (median)");
}

FrameTiming time_frames(tonemap::gpu::Pipeline& pipeline, tonemap::gpu::FrameBench& bench,
                        int frames) {
  FrameTiming out;
  pipeline.set_timing(false);
  const tonemap::gpu::FrameBench::Times t = bench.measure(pipeline, frames);
  out.frame_ms = t.frame_ms;
  out.copy_ms = t.copy_ms;
  out.frame_cpu_ms = t.frame_cpu_ms;
  out.copy_cpu_ms = t.copy_cpu_ms;
  pipeline.set_timing(true);
  std::vector<std::map<std::string, double>> runs;
  for (int f = 0; f < frames; ++f) {
    bench.frame_ms(pipeline, 1.0 / 60, false);
    runs.push_back(pipeline.last_stage_ms());
  }
  pipeline.set_timing(false);
  out.zones_run = pipeline.last_statistics().zones_run;
  for (const auto& [stage, unused] : runs.front()) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(r.count(stage) ? r.at(stage) : 0.0);
    std::sort(v.begin(), v.end());
    out.stage_ms[stage] = v[v.size() / 2];
  }
  return out;
}

double display_match(const tonemap::ImageD& a, const tonemap::ImageD& b) {
  const tonemap::Image8 ea = tonemap::encode_srgb8(a), eb = tonemap::encode_srgb8(b);
  size_t close = 0;
  for (size_t i = 0; i < ea.pixels(); ++i) {
    bool ok = true;
    for (int c = 0; c < std::min(ea.channels, 3); ++c)
      ok = ok && std::abs(int{ea.pixel(i)[c]} - int{eb.pixel(i)[c]}) <= 1;
    close += ok;
  }
  return ea.pixels() ? static_cast<double>(close) / static_cast<double>(ea.pixels()) : 1.0;
}

}  // namespace hdrtm
