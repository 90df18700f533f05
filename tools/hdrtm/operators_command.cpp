// hdrtm operators: the global operators' sampled path against their exact versions on real
// images (error of display values per operator and strategy), and what each costs on the CPU
// at one frame size (docs/operators.md's tables).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>

#include "commands.hpp"
#include "operator_options.hpp"
#include "output.hpp"
#include "timing.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/frame_bench.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"
#include "tonemap/reference.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

namespace ops = tonemap::operators;
namespace sp = tonemap::sampling;

struct OperatorsArgs {
  std::vector<std::string> inputs;
  std::string size = "1920x1080";
  int repeats = 3;
  int flicker_frames = 16;
  int gpu_frames = 5;  // of the GPU table; 0: none
  std::string json;
  OperatorOptions op;  // samples, segments, refresh, filter, operator parameters
};

constexpr sp::Strategy kSampled[] = {sp::Strategy::Halton, sp::Strategy::Downsample,
                                     sp::Strategy::Random};

tonemap::OperatorFrameOptions frame_options(const OperatorsArgs& args, sp::Strategy s) {
  tonemap::OperatorFrameOptions o = args.op.frame;
  o.sampling.strategy = s;
  o.color = false;  // display luminance: what the error is of, and the operator's own cost
  return o;
}

tonemap::Plane display(const OperatorsArgs& args, std::string_view name, sp::Strategy s,
                       const tonemap::Image& image) {
  tonemap::OperatorFrames frames(ops::make_operator(name, args.op.values), frame_options(args, s));
  return frames.process(image, 0.0, true).display;
}

// The first input resampled (nearest) to width x height: a real frame at the measured size.
tonemap::Image resized(const tonemap::Image& in, int width, int height) {
  tonemap::Image out(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const float* p = &in.at(static_cast<int>(static_cast<long long>(x) * in.width / width),
                              static_cast<int>(static_cast<long long>(y) * in.height / height));
      std::copy(p, p + 3, &out.at(x, y));
    }
  }
  return out;
}

// The best of `repeats` runs of one frame, in ms.
double best_ms(const OperatorsArgs& args, std::string_view name, sp::Strategy s,
               const tonemap::Image& image) {
  tonemap::OperatorFrames frames(ops::make_operator(name, args.op.values), frame_options(args, s));
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < args.repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    frames.process(image, 0.0, true);
    best = std::min(
        best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count());
  }
  return best;
}

// Flicker: the curve's frame-to-frame change, in 8-bit codes of sRGB-encoded display value,
// averaged over 64 luminances log-spaced over the first frame's non-black range and over the
// frames after the first. `pan`: a window of a quarter of the image moving 1/64 of its width a
// frame (the scene changes); otherwise the whole image every frame (nothing changes).
double flicker(const OperatorsArgs& args, std::string_view name, sp::Strategy s, double refresh,
               const tonemap::Image& image, bool pan) {
  tonemap::OperatorFrameOptions o = frame_options(args, s);
  o.sampling.refresh = refresh;
  tonemap::OperatorFrames frames(ops::make_operator(name, args.op.values), o);
  const int w = image.width / 2, h = image.height / 2;
  std::vector<double> grid, previous;
  double sum = 0.0;
  for (int f = 0; f < args.flicker_frames; ++f) {
    tonemap::Image window(w, h, 3);
    const int x0 = pan ? f * image.width / 64 % (image.width - w) : 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float* p = &image.at(x0 + x, y);
        std::copy(p, p + 3, &window.at(x, y));
      }
    }
    const tonemap::OperatorFrame frame = frames.process(window, 1.0 / 30, f == 0);
    if (grid.empty()) {
      const tonemap::Plane l = tonemap::luminance(window);
      const auto stats = ops::frame_statistics(l.data, o.delta);
      for (int i = 0; i < 64; ++i) {
        grid.push_back(stats.min_positive * std::pow(stats.max / stats.min_positive, i / 63.0));
      }
    }
    std::vector<double> now;
    for (double lw : grid) {
      now.push_back(255.0 * tonemap::srgb_encode(std::clamp(frames.display(lw), 0.0, 1.0)));
    }
    if (!previous.empty()) {
      double change = 0.0;
      for (size_t i = 0; i < now.size(); ++i) change += std::abs(now[i] - previous[i]);
      sum += change / static_cast<double>(now.size());
    }
    previous = std::move(now);
  }
  return sum / (args.flicker_frames - 1);
}

// The GPU pipeline on `frame` as the shim runs it (an RGBA16F texture to dithered 8-bit sRGB,
// a frame late: tonemap/frame_bench.hpp), Reinhard's global operator and every operator by
// every strategy, in full-screen copies; beside it the exact CPU operator's time (`times`).
nlohmann::json gpu_times(const OperatorsArgs& args, const tonemap::Image& frame,
                         const nlohmann::json& times) {
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  tonemap::gpu::FrameBench bench(context->loader(), frame);
  pipeline->set_parameters({});
  std::printf(
      "\nGPU time of the same frame as the shim runs it (texture to dithered sRGB, "
      "median of %d, interleaved with copies); Reinhard's global operator timed again "
      "before each operator:\n\n",
      args.gpu_frames);
  // Copies, not milliseconds, compare rows: each row's copies are timed beside its frames,
  // while the machine's speed drifts from row to row.
  std::printf(
      "| operator | sampling | frame ms | copies | global's copies | more copies | "
      "sampled_operator ms | exact CPU ms / frame ms |\n| --- | --- | --- | --- | --- | "
      "--- | --- | --- |\n");
  nlohmann::json rows = nlohmann::json::array();
  for (const ops::OperatorInfo& info : ops::operator_list()) {
    pipeline->set_operator({});
    const FrameTiming global = time_frames(*pipeline, bench, args.gpu_frames);
    rows.push_back({{"operator", "reinhard"},
                    {"sampling", "-"},
                    {"before", info.name},
                    {"frame_ms", global.frame_ms},
                    {"copy_ms", global.copy_ms},
                    {"copies", global.copies()},
                    {"stage_ms", global.stage_ms}});
    double exact_ms = 0;
    for (const nlohmann::json& t : times)
      if (t["operator"] == info.name) exact_ms = t["exact_ms"].get<double>();
    for (sp::Strategy s : kSampled) {
      tonemap::gpu::SampledOperator op;
      op.name = std::string(info.name);
      op.values = args.op.values;
      op.sampling = args.op.frame.sampling;
      op.sampling.strategy = s;
      op.segments = args.op.frame.segments;
      pipeline->set_operator(op);
      const FrameTiming t = time_frames(*pipeline, bench, args.gpu_frames);
      const double stage =
          t.stage_ms.count("sampled_operator") ? t.stage_ms.at("sampled_operator") : 0.0;
      std::printf("| %s | %s | %.2f | %.2f | %.2f | %+.2f | %.2f | %.1f |\n", op.name.c_str(),
                  std::string(sp::strategy_name(s)).c_str(), t.frame_ms, t.copies(),
                  global.copies(), t.copies() - global.copies(), stage, exact_ms / t.frame_ms);
      rows.push_back({{"operator", op.name},
                      {"sampling", sp::strategy_name(s)},
                      {"frame_ms", t.frame_ms},
                      {"copy_ms", t.copy_ms},
                      {"copies", t.copies()},
                      {"stage_ms", t.stage_ms},
                      {"exact_cpu_ms", exact_ms}});
    }
  }
  return rows;
}

int run_operators(const OperatorsArgs& args) {
  args.op.frame.sampling.validate();
  for (const ops::OperatorInfo& info : ops::operator_list()) {
    ops::make_operator(info.name, {});  // the defaults are valid
  }
  nlohmann::json report = {{"samples", args.op.frame.sampling.samples},
                           {"segments", args.op.frame.segments},
                           {"errors", nlohmann::json::array()},
                           {"times", nlohmann::json::array()}};
  std::printf("Sampled against exact, %d samples, %d segments (display values):\n\n",
              args.op.frame.sampling.samples, args.op.frame.segments);
  std::printf("| image | operator | sampling | mean %% | RMS %% | within one code %% |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  std::vector<tonemap::Image> images;
  for (const std::string& input : args.inputs) {
    images.push_back(tonemap::read_image(input));
    const tonemap::Image& image = images.back();
    for (const ops::OperatorInfo& info : ops::operator_list()) {
      const tonemap::Plane exact = display(args, info.name, sp::Strategy::Exact, image);
      for (sp::Strategy s : kSampled) {
        const tonemap::DisplayError e =
            tonemap::display_error(exact, display(args, info.name, s, image));
        const std::string strategy(sp::strategy_name(s));
        std::printf("| %s | %s | %s | %.3f | %.3f | %.2f |\n", input.c_str(),
                    std::string(info.name).c_str(), strategy.c_str(), e.mean_percent, e.rms_percent,
                    100.0 * e.within_one_code);
        report["errors"].push_back({{"image", input},
                                    {"operator", info.name},
                                    {"sampling", strategy},
                                    {"mean_percent", e.mean_percent},
                                    {"rms_percent", e.rms_percent},
                                    {"within_one_code", e.within_one_code}});
      }
    }
  }
  std::printf(
      "\nFlicker: the curve's mean change a frame, 8-bit codes (%s, a %dx%d window, "
      "%d frames; pan: 1/64 of the width a frame):\n\n",
      args.inputs.front().c_str(), images.front().width / 2, images.front().height / 2,
      args.flicker_frames);
  std::printf(
      "| operator | sampling | static, all new | static, 1/8 new | pan, all new | pan, "
      "1/8 new | pan, exact |\n| --- | --- | --- | --- | --- | --- | --- |\n");
  report["flicker"] = nlohmann::json::array();
  for (const ops::OperatorInfo& info : ops::operator_list()) {
    const double exact = flicker(args, info.name, sp::Strategy::Exact, 1.0, images.front(), true);
    for (sp::Strategy s : kSampled) {
      double f[4];
      for (int i = 0; i < 4; ++i) {
        f[i] = flicker(args, info.name, s, i % 2 ? 0.125 : 1.0, images.front(), i >= 2);
      }
      const std::string strategy(sp::strategy_name(s));
      std::printf("| %s | %s | %.4f | %.4f | %.4f | %.4f | %.4f |\n",
                  std::string(info.name).c_str(), strategy.c_str(), f[0], f[1], f[2], f[3], exact);
      report["flicker"].push_back({{"operator", info.name},
                                   {"sampling", strategy},
                                   {"static_all_new", f[0]},
                                   {"static_eighth_new", f[1]},
                                   {"pan_all_new", f[2]},
                                   {"pan_eighth_new", f[3]},
                                   {"pan_exact", exact}});
    }
  }
  const tonemap::FrameSize size = tonemap::parse_frame_size(args.size, 1, 16384);
  const tonemap::Image frame = resized(images.front(), size.width, size.height);
  std::printf("\nCPU time of one %dx%d frame (%s resampled), display luminance, best of %d:\n\n",
              size.width, size.height, args.inputs.front().c_str(), args.repeats);
  std::printf("| operator | exact ms | halton ms | downsample ms | random ms | exact / halton |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  for (const ops::OperatorInfo& info : ops::operator_list()) {
    const double exact = best_ms(args, info.name, sp::Strategy::Exact, frame);
    double sampled[3];
    for (int i = 0; i < 3; ++i) sampled[i] = best_ms(args, info.name, kSampled[i], frame);
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.2f |\n", std::string(info.name).c_str(),
                exact, sampled[0], sampled[1], sampled[2], exact / sampled[0]);
    report["times"].push_back({{"operator", info.name},
                               {"exact_ms", exact},
                               {"halton_ms", sampled[0]},
                               {"downsample_ms", sampled[1]},
                               {"random_ms", sampled[2]}});
  }
  if (args.gpu_frames > 0) report["gpu"] = gpu_times(args, frame, report["times"]);
  if (!args.json.empty()) write_json(args.json, report);
  return 0;
}

}  // namespace

Action add_operators_command(CLI::App& app) {
  auto args = std::make_shared<OperatorsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "operators",
      "The global operators: sampled path against exact on images, and CPU time per frame");
  cmd->add_option("inputs", args->inputs, "Input images (the first is also the timed frame)")
      ->required();
  cmd->add_option("--size", args->size, "Timed frame size, WxH")
      ->check(frame_size())
      ->capture_default_str();
  add_integer_option(*cmd, "--repeats", args->repeats, 1, 100, "Timed runs per case (best kept)");
  add_integer_option(*cmd, "--flicker-frames", args->flicker_frames, 2, 1000,
                     "Frames of the flicker sequences");
  add_integer_option(*cmd, "--gpu-frames", args->gpu_frames, 0, 1000,
                     "Frames timed per case of the GPU table (0: no GPU table)");
  cmd->add_option("--json", args->json, "Write the tables as JSON to this file")
      ->check(non_empty_path());
  add_operator_options(*cmd, args->op, false);
  return [args, cmd] {
    if (cmd->count("--sampling") > 0) throw UsageError("--sampling: every strategy is measured");
    return run_operators(*args);
  };
}

}  // namespace hdrtm
