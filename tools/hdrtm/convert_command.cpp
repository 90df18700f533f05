// hdrtm convert: between the supported formats, e.g. to feed peers that read only PFM.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "output.hpp"
#include "tonemap/io.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

struct ConvertArgs {
  std::string input, output;
  bool clamp_negative = false;
};

int run_convert(const ConvertArgs& args) {
  tonemap::Image image = tonemap::read_image(args.input);
  size_t clamped = 0;
  if (args.clamp_negative) {
    for (float& v : image.data) {
      if (v < 0) {
        v = 0;
        ++clamped;
      }
    }
  }
  write_image(args.output, image, false);
  std::cout << args.input << " -> " << args.output << ": " << image.width << "x" << image.height;
  if (args.clamp_negative) std::cout << ", " << clamped << " negative samples set to 0";
  std::cout << '\n';
  return 0;
}

}  // namespace

Action add_convert_command(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd =
      app.add_subcommand("convert", "Convert between OpenEXR, Radiance .hdr, PFM and PNG");
  cmd->add_option("input", args->input, "Input image")->required();
  cmd->add_option("-o,--output", args->output, "Output file, format from its extension")
      ->required()
      ->check(non_empty_path());
  cmd->add_flag("--clamp-negative", args->clamp_negative, "Set negative samples to 0");
  return [args] { return run_convert(*args); };
}

}  // namespace hdrtm
