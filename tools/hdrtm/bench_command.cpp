// hdrtm bench: milliseconds per frame, and per stage, for sizes (or real images) x zones x blur
// x precision, by the wall clock as the shim runs a frame, each also in "copies" of a plain
// full-screen RGBA16F -> RGBA8 copy measured interleaved with it (tonemap/frame_bench.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "gpu_choices.hpp"
#include "output.hpp"
#include "timing.hpp"
#include "tonemap/frame_bench.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

struct BenchArgs {
  // The statistics as the shim reads them by default.
  Sweep sweep = [] {
    Sweep s{{"512x512", "1024x1024", "1920x1080", "3840x2160"}};
    s.statistics = {"1"};
    return s;
  }();
  std::string json;
  std::string log_average_pass = "auto";  // the log-average's first pass: auto, fragment, compute
  std::string gaussian_pass = "auto";     // the local operator's blurs: the same choice
  std::string scene = "hdr";
  std::vector<std::string> images;  // real images, each at its own size
  bool sizes_given = false;         // --size with --image: both
  std::string input = "linear";     // what the frame holds: linear radiance or sRGB values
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

// After --repeat: per frame and configuration, the median frame ms and copies over the rounds
// and the frame's ratio to the global operator's (timings on a shared machine vary from run to
// run).
void print_medians(const nlohmann::json& rows) {
  // "scene | size", "zones | blur | precision", "statistics"
  auto parts = [](const nlohmann::json& r) {
    const std::string frame = r["scene"].get<std::string>() + " | " +
                              std::to_string(r["width"].get<int>()) + "x" +
                              std::to_string(r["height"].get<int>());
    const std::string zones =
        (r["zones"].is_string() ? r["zones"].get<std::string>() : r["zones"].dump()) +
        (r["zones"] == 0
             ? " | - | -"
             : " | " + r["blur"].get<std::string>() + " | " + r["precision"].get<std::string>());
    const std::string options = r["statistics"].get<std::string>();
    return std::array<std::string, 3>{frame, zones, options};
  };
  std::map<std::string, std::vector<double>> frame_ms, copies;
  std::vector<std::array<std::string, 3>> order;
  auto key_of = [](const std::array<std::string, 3>& p) {
    return p[0] + " | " + p[1] + " | " + p[2];
  };
  for (const nlohmann::json& r : rows) {
    const auto p = parts(r);
    const std::string key = key_of(p);
    if (!frame_ms.count(key)) order.push_back(p);
    frame_ms[key].push_back(r["frame_ms"].get<double>());
    copies[key].push_back(r["copies"].get<double>());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::cout << "\n| scene | size | zones | blur | precision | statistics | median frame ms | "
               "range | median copies | x global |\n| --- | --- | --- | --- | --- | --- | --- | "
               "--- | --- | --- |\n";
  for (const auto& p : order) {
    const std::string key = key_of(p);
    const std::vector<double>& v = frame_ms[key];
    const auto global = frame_ms.find(key_of({p[0], "0 | - | -", p[2]}));
    char line[400];
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f-%.2f | %.2f | %s |\n", key.c_str(),
                  median(v), *std::min_element(v.begin(), v.end()),
                  *std::max_element(v.begin(), v.end()), median(copies[key]),
                  global == frame_ms.end()
                      ? "-"
                      : (std::to_string(median(v) / median(global->second))).substr(0, 4).c_str());
    std::cout << line;
  }
}

// A frame to time: a synthetic scene at a size, or a real image at its own.
struct BenchFrame {
  std::string scene;
  tonemap::Image image;
};

std::vector<BenchFrame> bench_frames(const BenchArgs& args) {
  std::vector<BenchFrame> frames;
  if (args.images.empty() || args.sizes_given) {
    for (const std::string& size : args.sweep.sizes) {
      const auto [w, h] = parse_size(size);
      frames.push_back({args.scene, bench_image(w, h, args.scene)});
    }
  }
  for (const std::string& path : args.images)
    frames.push_back({std::filesystem::path(path).filename().string(), tonemap::read_image(path)});
  return frames;
}

// One configuration of the sweep.
struct BenchConfig {
  tonemap::ToneMapParams params;
  std::string blur, precision;
  std::string statistics;  // all, 1, 4
};

// zones x blur x precision x statistics; the global operator has no blur and no intermediate
// precision: it is measured once per statistics.
std::vector<BenchConfig> configurations(const BenchArgs& args) {
  std::vector<BenchConfig> out;
  for (const std::string& zones_text : args.sweep.zones) {
    tonemap::ToneMapParams params;
    params.set_zones(zones_text);
    for (const std::string& blur : args.sweep.blurs) {
      for (const std::string& precision : args.sweep.precisions) {
        if (params.zones == 0 &&
            (blur != args.sweep.blurs.front() || precision != args.sweep.precisions.front()))
          continue;
        for (const std::string& statistics : args.sweep.statistics)
          out.push_back({params, blur, precision, statistics});
      }
    }
  }
  return out;
}

int run_bench(const BenchArgs& args) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  if (!pipeline->set_log_average_path(compute_path_named(args.log_average_pass)))
    throw std::runtime_error("--log-average-pass compute: this context has no compute shaders");
  if (!pipeline->set_gaussian_path(compute_path_named(args.gaussian_pass)))
    throw std::runtime_error("--gaussian-pass compute: this context has no compute shaders");
  pipeline->set_input_encoding(args.input == "srgb");
  nlohmann::json rows = nlohmann::json::array();
  std::cout << "| scene | size | zones | blur | precision | statistics | frame ms | copy ms "
               "| copies | stages (ms, each bounded by a finish) |\n"
               "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const BenchFrame& frame : bench_frames(args)) {
    const int w = frame.image.width, h = frame.image.height;
    tonemap::gpu::FrameBench bench(context->loader(), frame.image);
    for (int round = 0; round < args.repeat; ++round) {
      for (const BenchConfig& config : configurations(args)) {
        pipeline->set_parameters(config.params, {}, precision_named(config.precision),
                                 blur_named(config.blur));
        pipeline->set_statistics_sampling(
            tonemap::gpu::statistics_sampling_named(config.statistics));
        const FrameTiming t = time_frames(*pipeline, bench, args.sweep.frames);
        std::string detail;
        for (const auto& [stage, ms] : t.stage_ms) {
          char item[64];
          std::snprintf(item, sizeof item, "%s%s %.2f", detail.empty() ? "" : ", ", stage.c_str(),
                        ms);
          detail += item;
        }
        const bool global = config.params.zones == 0;
        std::string zones_label = config.params.zones_text();
        if (config.params.auto_zones) zones_label += " (" + std::to_string(t.zones_run) + " run)";
        char row[640];
        std::snprintf(
            row, sizeof row, "| %s | %dx%d | %s | %s | %s | %s | %.2f | %.3f | %.2f | %s |\n",
            frame.scene.c_str(), w, h, zones_label.c_str(), global ? "-" : config.blur.c_str(),
            global ? "-" : config.precision.c_str(), statistics_label(config.statistics).c_str(),
            t.frame_ms, t.copy_ms, t.copies(), detail.c_str());
        std::cout << row << std::flush;
        rows.push_back(
            {{"width", w},
             {"height", h},
             {"zones", zones_json(config.params)},
             {"zones_run", t.zones_run},
             {"scene", frame.scene},
             {"input", args.input},
             {"blur", config.blur},
             {"precision", config.precision},
             {"statistics", statistics_label(config.statistics)},
             {"statistics_sampled", pipeline->statistics_sampled()},
             {"stage_ms", t.stage_ms},
             {"frame_ms", t.frame_ms},
             {"copy_ms", t.copy_ms},
             {"copies", t.copies()},
             {"cpu_copies", t.frame_cpu_ms / t.copy_cpu_ms},
             {"log_average_pass", pipeline->compute_log_average() ? "compute" : "fragment"},
             {"gaussian_pass", global                         ? "-"
                               : pipeline->compute_gaussian() ? "compute"
                                                              : "fragment"}});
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
  cmd->add_option("--image", args->images,
                  "A real image to time at its own size (repeatable); with --size, the synthetic "
                  "scene at those sizes too")
      ->check(CLI::ExistingFile);
  cmd->add_option("--input", args->input,
                  "What the frame holds: linear radiance, or srgb-encoded display values (a "
                  "program that never enabled GL_FRAMEBUFFER_SRGB, decoded first)")
      ->check(CLI::IsMember({"linear", "srgb"}))
      ->capture_default_str();
  add_integer_option(*cmd, "--repeat", args->repeat, 1, 100,
                     "Run the sweep this many times, interleaved, then print median frame times");
  cmd->add_option("--json", args->json, "Write one object per configuration to this file")
      ->check(non_empty_path());
  const CLI::Option* sizes = cmd->get_option("--size");
  return [args, sizes] {
    args->sizes_given = sizes->count() > 0;
    return run_bench(*args);
  };
}

}  // namespace hdrtm
