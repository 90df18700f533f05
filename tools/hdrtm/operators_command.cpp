// hdrtm operators: the global operators' sampled path against their exact versions on real
// images (error of display values per operator and strategy), and what each costs on the CPU
// at one frame size (docs/operators.md's tables).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>

#include "commands.hpp"
#include "operator_options.hpp"
#include "output.hpp"
#include "tonemap/io.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

namespace ops = tonemap::operators;
namespace sp = tonemap::sampling;

struct OperatorsArgs {
  std::vector<std::string> inputs;
  std::string size = "1920x1080";
  int repeats = 3;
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
  cmd->add_option("--json", args->json, "Write the tables as JSON to this file")
      ->check(non_empty_path());
  add_operator_options(*cmd, args->op, false);
  return [args, cmd] {
    if (cmd->count("--sampling") > 0) throw UsageError("--sampling: every strategy is measured");
    return run_operators(*args);
  };
}

}  // namespace hdrtm
