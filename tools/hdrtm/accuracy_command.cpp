// hdrtm accuracy: the GPU pipeline against the reference, stage by stage, as a Markdown table
// (the table of docs/gpu.md).
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "gpu_choices.hpp"
#include "output.hpp"
#include "tonemap/accuracy.hpp"
#include "tonemap/io.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

struct AccuracyArgs {
  std::vector<std::string> inputs;
  std::vector<std::string> precisions{"fp32", "fp16"};
  std::string json;
  bool gles = false;
  std::string blur = "exact";
  tonemap::ToneMapParams params;
};

int run_accuracy(AccuracyArgs args) {
  if (args.params.zones == 0) args.params.zones = 8;
  args.params.validate();
  auto context = tonemap::gpu::HeadlessContext::create(args.gles ? tonemap::gpu::GlApi::OpenGLES
                                                                 : tonemap::gpu::GlApi::OpenGL);
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  nlohmann::json report = nlohmann::json::array();
  std::cout << "| image | precision | stage | RMS % | mean % | max abs |\n| --- | --- | --- | --- "
               "| --- | --- |\n";
  for (const std::string& input : args.inputs) {
    const tonemap::Image image = tonemap::read_image(input);
    for (const std::string& precision : args.precisions) {
      const auto errors = tonemap::gpu::stage_errors(
          *pipeline, image, args.params, precision_named(precision), blur_named(args.blur));
      for (const auto& e : errors) {
        char row[256];
        std::snprintf(row, sizeof row, "| %s | %s | %s | %.4g | %.4g | %.3g |\n", input.c_str(),
                      precision.c_str(), e.stage.c_str(), e.error.rms_percent, e.error.mean_percent,
                      e.error.max_abs);
        std::cout << row;
        report.push_back({{"input", input},
                          {"precision", precision},
                          {"stage", e.stage},
                          {"rms_percent", e.error.rms_percent},
                          {"mean_percent", e.error.mean_percent},
                          {"max_abs", e.error.max_abs}});
      }
    }
  }
  if (!args.json.empty()) write_json(args.json, report);
  return 0;
}

}  // namespace

Action add_accuracy_command(CLI::App& app) {
  auto args = std::make_shared<AccuracyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "accuracy", "Error of the GPU pipeline against the reference, stage by stage");
  cmd->add_option("inputs", args->inputs, "Input images")->required();
  using Id = tonemap::ParameterId;
  add_parameter_option(
      *cmd, Id::Zones,
      [a = args.get()](const std::string& v) { a->params.zones = tonemap::parse_zones(v).zones; })
      ->description(
          "Local-operator scales 1..8 (0, the default, means 8; not auto: the stages "
          "are compared at a fixed count)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            return text == "auto" ? refusal(text, "accuracy compares fixed counts, 0..8; 0 means 8")
                                  : "";
          },
          ""));
  add_parameter_list(*cmd, Id::Precision, args->precisions, "fp16 and/or fp32");
  add_parameter_option(*cmd, Id::Blur, [a = args.get()](const std::string& v) {
    a->blur = tonemap::parse_word(Id::Blur, v);
  });
  cmd->add_flag("--gles", args->gles, "An OpenGL ES 3.0 context instead of OpenGL 3.3 core");
  cmd->add_option("--json", args->json, "Write the rows as JSON to this file")
      ->check(non_empty_path());
  return [args] { return run_accuracy(*args); };
}

}  // namespace hdrtm
