// hdrtm stats: what an HDR image holds.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "output.hpp"
#include "tonemap/io.hpp"
#include "tonemap/statistics.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

struct StatsArgs {
  std::string input, json;
  double delta = 1e-5;
};

int run_stats(const StatsArgs& args) {
  const tonemap::ImageStatistics s =
      tonemap::image_statistics(tonemap::read_image(args.input), args.delta);
  std::cout << args.input << ": " << s.width << "x" << s.height << ", " << s.channels
            << " channels\n"
            << "  luminance min " << s.min_luminance << ", max " << s.max_luminance
            << ", min positive " << s.min_positive_luminance << ", log-average " << s.log_average
            << '\n'
            << "  dynamic range " << s.dynamic_range_log10 << " orders of magnitude ("
            << s.robust_dynamic_range_log10 << " between the 1st and 99th percentiles)\n"
            << "  pixels with NaN " << s.nan_pixels << ", Inf " << s.infinite_pixels
            << ", negative " << s.negative_pixels << ", zero luminance " << s.zero_luminance_pixels
            << '\n';
  if (!args.json.empty()) {
    write_json(args.json, {{"input", args.input},
                           {"width", s.width},
                           {"height", s.height},
                           {"channels", s.channels},
                           {"min_luminance", s.min_luminance},
                           {"max_luminance", s.max_luminance},
                           {"min_positive_luminance", s.min_positive_luminance},
                           {"log_average", s.log_average},
                           {"delta", args.delta},
                           {"dynamic_range_log10", s.dynamic_range_log10},
                           {"robust_dynamic_range_log10", s.robust_dynamic_range_log10},
                           {"percentile_1", s.percentile_1},
                           {"percentile_99", s.percentile_99},
                           {"nan_pixels", s.nan_pixels},
                           {"infinite_pixels", s.infinite_pixels},
                           {"negative_pixels", s.negative_pixels},
                           {"zero_luminance_pixels", s.zero_luminance_pixels}});
  }
  return 0;
}

}  // namespace

Action add_stats_command(CLI::App& app) {
  auto args = std::make_shared<StatsArgs>();
  CLI::App* cmd =
      app.add_subcommand("stats", "Size, luminance range, log-average and bad pixels of an image");
  cmd->add_option("input", args->input, "Input image")->required();
  cmd->add_option("--json", args->json, "Write the statistics as JSON to this file")
      ->check(non_empty_path());
  add_parameter_option(*cmd, tonemap::ParameterId::Delta, [a = args.get()](const std::string& v) {
    a->delta = tonemap::parse_number(tonemap::ParameterId::Delta, v);
  });
  return [args] { return run_stats(*args); };
}

}  // namespace hdrtm
