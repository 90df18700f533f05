// hdrtm bench: GPU milliseconds per stage for sizes x zones x blur x precision, each also in
// "copies" of a plain full-screen RGBA16F -> RGBA8 copy measured in the same run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "gpu_choices.hpp"
#include "output.hpp"
#include "timing.hpp"
#include "tonemap/gpu.hpp"

namespace hdrtm {

namespace {

struct BenchArgs {
  Sweep sweep{{"512x512", "1024x1024", "1920x1080", "3840x2160"}};
  std::string json;
  std::string reduction = "auto";  // the first reduction pass: auto, fragment or compute
};

// A synthetic HDR frame over six orders of magnitude with structure at every scale.
tonemap::Image bench_image(int width, int height) {
  tonemap::Image image(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double u = static_cast<double>(x) / width, v = static_cast<double>(y) / height;
      const double l =
          std::pow(10.0, 6.0 * u - 3.0) * (1.5 + std::sin(40.0 * v) * std::cos(23.0 * u));
      image.at(x, y, 0) = static_cast<float>(l);
      image.at(x, y, 1) = static_cast<float>(0.7 * l);
      image.at(x, y, 2) = static_cast<float>(0.4 * l * (1.0 + v));
    }
  }
  return image;
}

int run_bench(const BenchArgs& args) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  if (!pipeline->set_timing(true)) throw std::runtime_error("GL timer queries are not available");
  using Path = tonemap::gpu::Pipeline::ReductionPath;
  const Path path = args.reduction == "compute"    ? Path::Compute
                    : args.reduction == "fragment" ? Path::Fragment
                                                   : Path::Auto;
  if (!pipeline->set_reduction_path(path))
    throw std::runtime_error("--reduction compute: this context has no compute shaders");
  nlohmann::json rows = nlohmann::json::array();
  std::cout << "| size | zones | blur | precision | total ms | copies | copy ms | stages (ms) |\n"
               "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const std::string& size : args.sweep.sizes) {
    const auto [w, h] = parse_size(size);
    const tonemap::Image image = bench_image(w, h);
    const double copy = pipeline->copy_ms(w, h);
    for (int zones : args.sweep.zones) {
      for (const std::string& blur : args.sweep.blurs) {
        for (const std::string& precision : args.sweep.precisions) {
          // The global operator has no blur and no intermediate precision: measured once.
          if (zones == 0 &&
              (blur != args.sweep.blurs.front() || precision != args.sweep.precisions.front()))
            continue;
          tonemap::ToneMapParams params;
          params.zones = zones;
          pipeline->set_parameters(params, {}, precision_named(precision), blur_named(blur));
          const StageTimes times = time_frames(*pipeline, image, args.sweep.frames);
          const std::map<std::string, double>& stages = times.stage_ms;
          const double total = times.total_ms;
          std::string detail;
          for (const auto& [stage, ms] : stages) {
            char item[64];
            std::snprintf(item, sizeof item, "%s%s %.2f", detail.empty() ? "" : ", ", stage.c_str(),
                          ms);
            detail += item;
          }
          char row[512];
          std::snprintf(row, sizeof row, "| %dx%d | %d | %s | %s | %.2f | %.1f | %.2f | %s |\n", w,
                        h, zones, zones == 0 ? "-" : blur.c_str(),
                        zones == 0 ? "-" : precision.c_str(), total, total / copy, copy,
                        detail.c_str());
          std::cout << row << std::flush;
          rows.push_back({{"width", w},
                          {"height", h},
                          {"zones", zones},
                          {"blur", blur},
                          {"precision", precision},
                          {"stage_ms", stages},
                          {"total_ms", total},
                          {"copy_ms", copy},
                          {"copies", total / copy},
                          {"reduction", pipeline->compute() ? "compute" : "fragment"}});
        }
      }
    }
  }
  if (!args.json.empty()) write_json(args.json, rows);
  return 0;
}

}  // namespace

Action add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd =
      app.add_subcommand("bench", "GPU time per stage, in ms and in full-screen copies");
  add_sweep_options(*cmd, args->sweep, "Frame sizes WxH (repeatable)");
  cmd->add_option("--reduction", args->reduction,
                  "First reduction pass: auto (the faster, timed), fragment, compute")
      ->check(CLI::IsMember({"auto", "fragment", "compute"}))
      ->capture_default_str();
  cmd->add_option("--json", args->json, "Write one object per configuration to this file");
  return [args] { return run_bench(*args); };
}

}  // namespace hdrtm
