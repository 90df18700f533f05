// hdrtm bench: GPU milliseconds per stage for sizes x zones x blur x precision, each also in
// "copies" of a plain full-screen RGBA16F -> RGBA8 copy measured in the same run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "gpu_choices.hpp"
#include "output.hpp"
#include "timing.hpp"
#include "tonemap/gpu.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

struct BenchArgs {
  Sweep sweep{{"512x512", "1024x1024", "1920x1080", "3840x2160"}};
  std::string json;
  std::string log_average_pass = "auto";  // the log-average's first pass: auto, fragment, compute
  std::string gaussian_pass = "auto";     // the local operator's blurs: the same choice
  std::string scene = "hdr";
  int repeat = 1;  // the sweep this many times, interleaved; then medians of frame ms
};

// The frame to time. hdr: six orders of magnitude with structure at every scale; sky: a
// smooth bluish gradient over 2.8:1; flat: a constant grey (a blank or loading screen); black.
// The last three are low-dynamic-range scenes where zones = auto leaves the local operator out.
tonemap::Image bench_image(int width, int height, const std::string& scene) {
  tonemap::Image image(width, height, 3);
  if (scene != "hdr") {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const double u = static_cast<double>(x) / width, v = static_cast<double>(y) / height;
        const double l = scene == "sky" ? 0.2 * std::exp2(u + 0.5 * v) : scene == "flat" ? 0.5 : 0;
        const double rgb[3] = {0.7 * l, 0.85 * l, l};
        for (int c = 0; c < 3; ++c) image.at(x, y, c) = static_cast<float>(rgb[c]);
      }
    }
    return image;
  }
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

// After --repeat: per size and configuration, the median frame ms over the rounds and its
// ratio to the global operator's (timings on a shared machine vary from run to run).
void print_medians(const nlohmann::json& rows) {
  std::map<std::string, std::vector<double>> frame_ms;
  std::vector<std::string> order;
  for (const nlohmann::json& r : rows) {
    const std::string key =
        std::to_string(r["width"].get<int>()) + "x" + std::to_string(r["height"].get<int>()) +
        " | " + (r["zones"].is_string() ? r["zones"].get<std::string>() : r["zones"].dump()) +
        (r["zones"] == 0
             ? " | - | -"
             : " | " + r["blur"].get<std::string>() + " | " + r["precision"].get<std::string>());
    if (!frame_ms.count(key)) order.push_back(key);
    frame_ms[key].push_back(r["frame_ms"].get<double>());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::cout << "\n| size | zones | blur | precision | median frame ms | range | × global |\n"
               "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const std::string& key : order) {
    const std::vector<double>& v = frame_ms[key];
    const std::string size = key.substr(0, key.find(' '));
    const auto global = frame_ms.find(size + " | 0 | - | -");
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f–%.2f | %s |\n", key.c_str(), median(v),
                  *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end()),
                  global == frame_ms.end()
                      ? "-"
                      : (std::to_string(median(v) / median(global->second))).substr(0, 4).c_str());
    std::cout << line;
  }
}

int run_bench(const BenchArgs& args) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  if (!pipeline->set_timing(true)) throw std::runtime_error("GL timer queries are not available");
  if (!pipeline->set_log_average_path(compute_path_named(args.log_average_pass)))
    throw std::runtime_error("--log-average-pass compute: this context has no compute shaders");
  if (!pipeline->set_gaussian_path(compute_path_named(args.gaussian_pass)))
    throw std::runtime_error("--gaussian-pass compute: this context has no compute shaders");
  nlohmann::json rows = nlohmann::json::array();
  std::cout << "| size | zones | blur | precision | total ms | copies | copy ms | frame ms | "
               "stages (ms) |\n"
               "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const std::string& size : args.sweep.sizes) {
    const auto [w, h] = parse_size(size);
    const tonemap::Image image = bench_image(w, h, args.scene);
    const double copy = pipeline->copy_ms(w, h);
    for (int round = 0; round < args.repeat; ++round) {
      for (const std::string& zones_text : args.sweep.zones) {
        tonemap::ToneMapParams params;
        params.set_zones(zones_text);
        const int zones = params.zones;
        for (const std::string& blur : args.sweep.blurs) {
          for (const std::string& precision : args.sweep.precisions) {
            // The global operator has no blur and no intermediate precision: measured once.
            if (zones == 0 &&
                (blur != args.sweep.blurs.front() || precision != args.sweep.precisions.front()))
              continue;
            pipeline->set_parameters(params, {}, precision_named(precision), blur_named(blur));
            const StageTimes times = time_frames(*pipeline, image, args.sweep.frames);
            // The whole frame under one query: no glFinish per stage.
            pipeline->set_timing(true, false);
            const double frame_ms = time_frames(*pipeline, image, args.sweep.frames).total_ms;
            pipeline->set_timing(true, true);
            const std::map<std::string, double>& stages = times.stage_ms;
            const double total = times.total_ms;
            std::string detail;
            for (const auto& [stage, ms] : stages) {
              char item[64];
              std::snprintf(item, sizeof item, "%s%s %.2f", detail.empty() ? "" : ", ",
                            stage.c_str(), ms);
              detail += item;
            }
            std::string zones_label = zones_text;
            if (params.auto_zones) zones_label += " (" + std::to_string(times.zones_run) + " run)";
            char row[512];
            std::snprintf(row, sizeof row,
                          "| %dx%d | %s | %s | %s | %.2f | %.1f | %.2f | %.2f | %s |\n", w, h,
                          zones_label.c_str(), zones == 0 ? "-" : blur.c_str(),
                          zones == 0 ? "-" : precision.c_str(), total, total / copy, copy, frame_ms,
                          detail.c_str());
            std::cout << row << std::flush;
            rows.push_back(
                {{"width", w},
                 {"height", h},
                 {"zones", zones_json(params)},
                 {"zones_run", times.zones_run},
                 {"scene", args.scene},
                 {"blur", blur},
                 {"precision", precision},
                 {"stage_ms", stages},
                 {"total_ms", total},
                 {"frame_ms", frame_ms},
                 {"copy_ms", copy},
                 {"copies", total / copy},
                 {"log_average_pass", pipeline->compute_log_average() ? "compute" : "fragment"},
                 {"gaussian_pass", zones == 0                     ? "-"
                                   : pipeline->compute_gaussian() ? "compute"
                                                                  : "fragment"}});
          }
        }
      }
    }
  }
  if (args.repeat > 1) print_medians(rows);
  if (!args.json.empty()) write_json(args.json, rows);
  return 0;
}

}  // namespace

Action add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd =
      app.add_subcommand("bench", "GPU time per stage, in ms and in full-screen copies");
  add_sweep_options(*cmd, args->sweep, "Frame sizes WxH (repeatable)");
  cmd->add_option("--log-average-pass", args->log_average_pass,
                  "The log-average's first pass: auto (the faster, timed), fragment, compute")
      ->check(CLI::IsMember({"auto", "fragment", "compute"}))
      ->capture_default_str();
  cmd->add_option("--gaussian-pass", args->gaussian_pass,
                  "The local operator's blurs: auto (the faster, timed), fragment, compute")
      ->check(CLI::IsMember({"auto", "fragment", "compute"}))
      ->capture_default_str();
  cmd->add_option("--scene", args->scene,
                  "The frame: hdr (synthetic, 1e-3..1e3), or the low-dynamic-range sky (smooth "
                  "gradient), flat (constant grey), black")
      ->check(CLI::IsMember({"hdr", "sky", "flat", "black"}))
      ->capture_default_str();
  add_integer_option(*cmd, "--repeat", args->repeat, 1, 100,
                     "Run the sweep this many times, interleaved, then print median frame times");
  cmd->add_option("--json", args->json, "Write one object per configuration to this file")
      ->check(non_empty_path());
  return [args] { return run_bench(*args); };
}

}  // namespace hdrtm
