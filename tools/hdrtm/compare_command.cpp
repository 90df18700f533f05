// hdrtm compare: error of a test image against a reference (Goodnight et al. Eq. 7, 8).
#include <cmath>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "output.hpp"
#include "tonemap/io.hpp"
#include "tonemap/metrics.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

struct CompareArgs {
  std::string reference, test, json;
  tonemap::CompareOptions options;
};

int run_compare(const CompareArgs& args) {
  const tonemap::ImageD reference =
      tonemap::convert_raster<double>(tonemap::read_image(args.reference));
  const tonemap::ImageD test = tonemap::convert_raster<double>(tonemap::read_image(args.test));
  const tonemap::ErrorMetrics m = tonemap::compare(reference, test, args.options);
  std::cout << "RMS " << m.rms_percent << " %, mean " << m.mean_percent << " %, max abs "
            << m.max_abs << ", PSNR " << m.psnr_db << " dB (" << m.samples << " samples";
  if (m.skipped > 0) std::cout << ", " << m.skipped << " non-finite skipped";
  std::cout << ")\n";
  if (!args.json.empty()) {
    write_json(args.json, {{"reference", args.reference},
                           {"test", args.test},
                           {"rms_percent", m.rms_percent},
                           {"mean_percent", m.mean_percent},
                           {"max_abs", m.max_abs},
                           {"psnr_db", finite_or_null(m.psnr_db)},
                           {"samples", m.samples},
                           {"skipped_nonfinite", m.skipped},
                           {"floor", args.options.floor},
                           {"border", args.options.border},
                           {"luminance", args.options.luminance},
                           {"clip", args.options.clip}});
  }
  return 0;
}

}  // namespace

Action add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd =
      app.add_subcommand("compare", "Error of TEST against REF: RMS %, mean %, max abs, PSNR");
  cmd->add_option("reference", args->reference, "Reference image")->required();
  cmd->add_option("test", args->test, "Test image of the same size")->required();
  cmd->add_option("--json", args->json, "Write the metrics as JSON to this file")
      ->check(non_empty_path());
  cmd->add_flag("--luminance", args->options.luminance,
                "Compare Rec. 709 luminance instead of R, G and B");
  cmd->add_flag("--clip", args->options.clip,
                "Clamp both images to [0, 1] first (compare display values)");
  add_integer_option(*cmd, "--border", args->options.border, 0, 32768,
                     "Leave out pixels this close to an edge");
  add_number_option(*cmd, "--floor", args->options.floor, {0, HUGE_VAL, true, true},
                    "Smallest |reference| a relative error divides by");
  return [args] { return run_compare(*args); };
}

}  // namespace hdrtm
