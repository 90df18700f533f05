// hdrterrain render-bench: the renderer's speed table (docs/terrain.md "Speed").
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace hdrterrain {

struct RenderBenchArgs {
  std::string data, json, sizes = "1024x768,512x384";
  int frames = 10;  // a path's, spread over its 600
  double tau = 1.0;
};

CLI::App* add_render_bench_command(CLI::App& app, RenderBenchArgs& args);
int run_render_bench(const RenderBenchArgs& args);

}  // namespace hdrterrain
