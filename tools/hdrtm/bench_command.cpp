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
#include "tonemap/gpu.hpp"

namespace hdrtm {

namespace {

struct BenchArgs {
  std::vector<std::string> sizes{"512x512", "1024x1024", "1920x1080", "3840x2160"};
  std::vector<int> zones{0, 1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<std::string> blurs{"exact", "pyramid"};
  std::vector<std::string> precisions{"fp16", "fp32"};
  int frames = 3;
  std::string json;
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

std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || x != 'x' || w <= 0 || h <= 0 || w > 16384 || h > 16384) {
    throw std::invalid_argument("--size: expected WxH with sides up to 16384, got '" + text + "'");
  }
  return {w, h};
}

int run_bench(const BenchArgs& args) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  if (!pipeline->set_timing(true)) throw std::runtime_error("GL timer queries are not available");
  nlohmann::json rows = nlohmann::json::array();
  std::cout << "| size | zones | blur | precision | total ms | copies | copy ms | stages (ms) |\n"
               "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const std::string& size : args.sizes) {
    const auto [w, h] = parse_size(size);
    const tonemap::Image image = bench_image(w, h);
    const double copy = pipeline->copy_ms(w, h);
    for (int zones : args.zones) {
      for (const std::string& blur : args.blurs) {
        for (const std::string& precision : args.precisions) {
          // The global operator has no blur and no intermediate precision: measured once.
          if (zones == 0 && (blur != args.blurs.front() || precision != args.precisions.front()))
            continue;
          tonemap::ToneMapParams params;
          params.zones = zones;
          pipeline->set_parameters(params, {}, precision_named(precision), blur_named(blur));
          std::vector<std::map<std::string, double>> runs;
          for (int f = 0; f < args.frames + 1; ++f) {  // the first frame warms up
            pipeline->process_linear(image, 1.0 / 60, f == 0);
            if (f > 0) runs.push_back(pipeline->last_stage_ms());
          }
          // Per stage, the median over the frames.
          std::map<std::string, double> stages;
          for (const auto& [stage, unused] : runs.front()) {
            std::vector<double> v;
            for (const auto& r : runs) v.push_back(r.at(stage));
            std::sort(v.begin(), v.end());
            stages[stage] = v[v.size() / 2];
          }
          double total = 0;
          std::string detail;
          for (const auto& [stage, ms] : stages) {
            total += ms;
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
                          {"copies", total / copy}});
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
  cmd->add_option("--size", args->sizes, "Frame sizes WxH (repeatable)")->capture_default_str();
  cmd->add_option("--zones", args->zones, "Zone counts (repeatable)")
      ->check(CLI::Range(0, 8))
      ->capture_default_str();
  cmd->add_option("--blur", args->blurs, "exact and/or pyramid")
      ->check(CLI::IsMember({"exact", "pyramid"}));
  cmd->add_option("--precision", args->precisions, "fp16 and/or fp32")
      ->check(CLI::IsMember({"fp16", "fp32"}));
  cmd->add_option("--frames", args->frames, "Measured frames per configuration (median)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--json", args->json, "Write one object per configuration to this file");
  return [args] { return run_bench(*args); };
}

}  // namespace hdrtm
