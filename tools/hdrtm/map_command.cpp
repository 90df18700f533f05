// hdrtm map: tone-maps one image, or a sequence with time-dependent adaptation.
#include <chrono>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "frame_pattern.hpp"
#include "gpu_choices.hpp"
#include "operator_options.hpp"
#include "output.hpp"
#include "tonemap/adaptation.hpp"
#include "tonemap/cpu.hpp"
#include "tonemap/gpu.hpp"
#include "tonemap/io.hpp"
#include "tonemap/pipeline.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

struct MapOptions {
  std::vector<std::string> inputs;
  std::string output;
  std::string json;
  bool dither = false;
  double dt = 1.0 / 30.0;
  long long first_frame = 0;
  std::string backend = "cpu";
  bool gles = false;
  std::string gl = "egl";
  std::string precision = "fp16";
  std::string blur = "exact";
  tonemap::ToneMapParams params;
  tonemap::AdaptationParams adaptation;
  OperatorOptions op;
  const CLI::App* command = nullptr;
};

// The GPU back-end: a headless EGL context and the pipeline in it.
struct GpuBackend {
  std::unique_ptr<tonemap::gpu::HeadlessContext> context;
  std::unique_ptr<tonemap::gpu::Pipeline> pipeline;
};

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

// What the command line asks that the options alone cannot check: an output that names
// every frame, frame numbers that fit. Throws UsageError.
void check_outputs(const MapOptions& options) {
  try {
    const FramePattern pattern(options.output);
    const long long frames = static_cast<long long>(options.inputs.size());
    if (frames > 1 && !pattern.numbered()) {
      throw UsageError(
          "several inputs need an output pattern with a frame number, e.g. out_%04d.png");
    }
    const long long last = std::numeric_limits<long long>::max() - frames;
    if (options.first_frame > last) {
      throw UsageError("--first-frame: " + std::to_string(frames) +
                       " frames from there pass the largest frame number; at most " +
                       std::to_string(last));
    }
    tonemap::format_from_extension(pattern.name(options.first_frame));
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& e) {  // the pattern's or the extension's
    throw UsageError(std::string("-o: ") + e.what());
  }
}

int run_map(const MapOptions& options) {
  check_outputs(options);
  const tonemap::ToneMapParams& params = options.params;
  params.validate();
  const bool sequence = options.inputs.size() > 1;
  const FramePattern pattern(options.output);
  if (params.zones > 0 && params.white.mode != tonemap::White::Mode::Infinite) {
    std::cerr << "hdrtm: note: --white applies to the global operator only (--zones 0); ignored\n";
  }
  tonemap::Adaptation adaptation(options.adaptation);
  // --operator: the global operators' path, in double precision on the CPU; with --backend
  // gpu, the pipeline's sampled stage instead (checked here all the same, for the messages).
  std::unique_ptr<tonemap::OperatorFrames> operator_frames =
      make_operator_frames(options.op, params, *options.command);
  const bool gpu_operator = operator_frames && options.backend == "gpu";
  if (gpu_operator) {
    if (options.op.sampling == "exact") {
      throw UsageError(
          "--sampling exact runs the operator on every pixel, which only the CPU does; with "
          "--backend gpu take halton, downsample or random, or leave out --backend gpu");
    }
    operator_frames.reset();
  }
  GpuBackend gpu;
  if (options.backend == "gpu") {
    gpu.context = tonemap::gpu::HeadlessContext::create(
        options.gles ? tonemap::gpu::GlApi::OpenGLES : tonemap::gpu::GlApi::OpenGL,
        options.gl == "osmesa" ? tonemap::gpu::HeadlessBackend::OSMesa
                               : tonemap::gpu::HeadlessBackend::Egl);
    gpu.pipeline = tonemap::gpu::Pipeline::create(gpu.context->loader());
    gpu.pipeline->set_parameters(params, options.adaptation, precision_named(options.precision),
                                 blur_named(options.blur));
    if (gpu_operator)
      gpu.pipeline->set_operator(tonemap::gpu::SampledOperator::named(
          options.op.name, options.op.values, sampling_params(options.op),
          options.op.frame.segments));
    // Per-stage GPU times for the JSON report (each timed pass waits for the GPU).
    if (!options.json.empty()) gpu.pipeline->set_timing(true);
  }

  nlohmann::json frames = nlohmann::json::array();
  double total_ms = 0.0;
  int width = 0, height = 0;
  for (size_t i = 0; i < options.inputs.size(); ++i) {
    const std::string& input = options.inputs[i];
    tonemap::Image image = tonemap::read_image(input);
    if (i == 0) {
      width = image.width;
      height = image.height;
    } else if (image.width != width || image.height != height) {
      throw tonemap::IoError(input, "is " + std::to_string(image.width) + "x" +
                                        std::to_string(image.height) + ", but the sequence is " +
                                        std::to_string(width) + "x" + std::to_string(height));
    }
    const std::string output = pattern.name(options.first_frame + static_cast<long long>(i));
    const auto start = std::chrono::steady_clock::now();
    tonemap::FrameResult result;
    std::optional<tonemap::Image8> encoded;  // the GPU encodes 8-bit output itself
    bool mapped_in_place = false;            // the streamed global operator's float output
    const bool png = tonemap::format_from_extension(output) == tonemap::FileFormat::Png;
    tonemap::OperatorFrame operator_frame;
    if (operator_frames) {
      // A single image starts adapted; a sequence adapts frame by frame (pattanaik00).
      operator_frame = operator_frames->process(image, options.dt, !sequence || i == 0);
      result.image = std::move(operator_frame.image);
      result.sanitized = operator_frame.sanitized;
      result.log_average = operator_frame.log_average;
      result.key_luminance = operator_frame.log_average;
      result.white = std::numeric_limits<double>::infinity();
    } else if (gpu.pipeline) {
      // The GPU keeps its own adaptation state; a single image starts adapted every time.
      const bool reset = !sequence || i == 0;
      if (png) {
        encoded = gpu.pipeline->process_srgb8(image, options.dt, reset, options.dither,
                                              static_cast<unsigned>(i));
      } else {
        result.image = gpu.pipeline->process_linear(image, options.dt, reset);
      }
      const tonemap::gpu::FrameStatistics stats = gpu.pipeline->last_statistics();
      result.sanitized = stats.sanitized;  // counted on the GPU
      result.log_average = stats.log_average;
      result.key_luminance = stats.key_luminance;
      result.zones_run = stats.zones_run;
      result.white = gpu_operator ? std::numeric_limits<double>::infinity()
                     : params.white.mode == tonemap::White::Mode::Value ? params.white.value
                     : params.white.mode == tonemap::White::Mode::Max
                         ? params.key / stats.key_luminance * stats.max_luminance
                         : std::numeric_limits<double>::infinity();
      if (gpu_operator) operator_frame.curve = gpu.pipeline->last_curve();
    } else {
      // A single image is mapped on its own; a sequence maps each frame with the adapted key.
      tonemap::KeyLuminance key;
      if (sequence)
        key = [&](double log_average) { return adaptation.update(log_average, options.dt); };
      if (options.backend == "cpu") {
        // The fast path maps the image in place (docs/hdrtm.md, memory).
        result = tonemap::cpu::tone_map(image, params, key);
        if (png) {
          encoded = tonemap::cpu::encode_srgb8(image, options.dither, static_cast<unsigned>(i), {});
        } else {
          mapped_in_place = true;
        }
      } else if (params.zones == 0) {
        // Streamed, without planes of doubles (docs/hdrtm.md, memory); the same result.
        result = map_global(image, params, key, png ? &encoded : nullptr, options.dither,
                            static_cast<unsigned>(i));
        mapped_in_place = !png;
      } else {
        result = tonemap::tone_map(image, params, key);
      }
    }
    const double ms = elapsed_ms(start);
    total_ms += ms;
    if (encoded) {
      tonemap::write_png(output, *encoded);
    } else if (mapped_in_place) {
      write_image(output, image, options.dither, static_cast<unsigned>(i));
    } else {
      write_result(output, result.image, options.dither, static_cast<unsigned>(i));
    }

    std::cout << input << " -> " << output << ": " << image.width << "x" << image.height
              << ", log-average " << result.log_average;
    if (sequence && !operator_frames && !gpu_operator)
      std::cout << ", adapted " << result.key_luminance;
    if (operator_frames) {
      std::cout << ", " << options.op.name << " " << options.op.sampling;
      if (!operator_frame.curve.log_luminance.empty()) {
        std::cout << " (" << operator_frame.new_samples << " new of " << operator_frame.samples
                  << " samples, " << operator_frame.curve.segments() << " segments)";
      }
    } else if (gpu_operator) {
      std::cout << ", " << options.op.name << " " << options.op.sampling << " on the GPU ("
                << options.op.frame.sampling.samples << " samples, "
                << operator_frame.curve.segments() << " segments)";
    } else {
      std::cout << ", zones " << params.zones_text();
      if (params.auto_zones) std::cout << " (" << result.zones_run << " run)";
    }
    std::cout << ", " << ms << " ms";
    if (result.sanitized.total() > 0)
      std::cout << ", " << result.sanitized.total() << " samples sanitised";
    std::cout << '\n';

    nlohmann::json frame = {
        {"input", input},
        {"output", output},
        {"log_average", result.log_average},
        {"key_luminance", result.key_luminance},
        {"white", finite_or_null(result.white)},
        {"time_ms", ms},
        {"sanitized",
         {{"nan", result.sanitized.nan},
          {"positive_infinity", result.sanitized.positive_infinity},
          {"negative_infinity", result.sanitized.negative_infinity},
          {"negative", result.sanitized.negative}}},
    };
    if (operator_frames) {
      frame["samples"] = operator_frame.samples;
      frame["new_samples"] = operator_frame.new_samples;
    }
    if (operator_frames || gpu_operator) {
      frame["curve"] = {{"log_luminance", operator_frame.curve.log_luminance},
                        {"display", operator_frame.curve.display}};
    }
    if (!result.zone_counts.empty()) frame["zone_counts"] = result.zone_counts;
    if (params.zones > 0) frame["zones_run"] = result.zones_run;
    if (gpu.pipeline) {
      const tonemap::gpu::FrameStatistics stats = gpu.pipeline->last_statistics();
      frame["passes"] = stats.passes;
      if (params.auto_zones) {
        frame["blocks"] = stats.blocks;
        frame["unsettled_blocks"] = stats.unsettled_blocks;
      }
    }
    if (params.auto_zones) frame["settled_pixels"] = result.settled_pixels;
    if (gpu.pipeline && !options.json.empty()) {
      nlohmann::json stage_ms = nlohmann::json::object();
      for (const auto& [stage, value] : gpu.pipeline->last_stage_ms()) stage_ms[stage] = value;
      frame["gpu_ms"] = stage_ms;
    }
    frames.push_back(std::move(frame));
  }

  if (!options.json.empty()) {
    nlohmann::json report = {
        {"width", width},
        {"height", height},
        {"log_average", frames[0]["log_average"]},
        {"zones", zones_json(params)},
        {"backend", options.backend},
        {"time_ms", total_ms},
        {"parameters",
         {{"key", params.key},
          {"phi", params.phi},
          {"epsilon", params.epsilon},
          {"saturation", params.saturation},
          {"white", params.white.to_string()},
          {"zone_tolerance", params.zone_tolerance},
          {"delta", params.delta},
          {"dither", options.dither}}},
        {"frames", frames},
    };
    if (operator_frames || gpu_operator) {
      report["operator"] = {{"name", options.op.name},
                            {"sampling", options.op.sampling},
                            {"samples", options.op.frame.sampling.samples},
                            {"segments", options.op.frame.segments},
                            {"sample_refresh", options.op.frame.sampling.refresh},
                            {"parameters", options.op.values}};
    }
    if (gpu.pipeline) {
      report["gl_api"] = options.gles ? "gles" : "gl";
      report["gl"] = options.gl;
      report["precision"] = options.precision;
      report["blur"] = options.blur;
    }
    if (sequence) {
      report["adaptation"] = {{"dt", options.dt},
                              {"tau_up", options.adaptation.tau_up},
                              {"tau_down", options.adaptation.tau_down},
                              {"dt_max", finite_or_null(options.adaptation.dt_max)}};
    }
    write_json(options.json, report);
  }
  return 0;
}

}  // namespace

Action add_map_command(CLI::App& app) {
  auto options = std::make_shared<MapOptions>();
  CLI::App* cmd = app.add_subcommand("map", "Tone-map an HDR image, or a sequence of frames");
  cmd->add_option(
         "inputs", options->inputs,
         "Input images (OpenEXR, Radiance .hdr, PFM, float TIFF, PNG); several form a sequence")
      ->required();
  cmd->add_option("-o,--output", options->output,
                  "Output file (.png: 8-bit sRGB; .exr/.pfm/.hdr: linear float); for a sequence a "
                  "pattern such as out_%04d.png")
      ->required()
      ->check(non_empty_path());
  using Id = tonemap::ParameterId;
  tonemap::ToneMapParams& p = options->params;
  add_parameter_option(*cmd, Id::Zones, [&p](const std::string& v) { p.set_zones(v); });
  add_parameter_option(*cmd, Id::ZoneTolerance, [&p](const std::string& v) {
    p.zone_tolerance = tonemap::parse_number(Id::ZoneTolerance, v);
  });
  add_parameter_option(*cmd, Id::Key,
                       [&p](const std::string& v) { p.key = tonemap::parse_number(Id::Key, v); });
  add_parameter_option(*cmd, Id::Phi,
                       [&p](const std::string& v) { p.phi = tonemap::parse_number(Id::Phi, v); });
  add_parameter_option(*cmd, Id::Epsilon, [&p](const std::string& v) {
    p.epsilon = tonemap::parse_number(Id::Epsilon, v);
  });
  add_parameter_option(*cmd, Id::Saturation, [&p](const std::string& v) {
    p.saturation = tonemap::parse_number(Id::Saturation, v);
  });
  add_parameter_option(*cmd, Id::MaxLift, [&p](const std::string& v) {
    p.max_lift = tonemap::parse_number(Id::MaxLift, v);
  });
  add_parameter_option(*cmd, Id::Gamut,
                       [&p](const std::string& v) { p.gamut = tonemap::parse_gamut(v); });
  add_parameter_option(*cmd, Id::White,
                       [&p](const std::string& v) { p.white = tonemap::parse_white(v); });
  add_parameter_option(*cmd, Id::Delta, [&p](const std::string& v) {
    p.delta = tonemap::parse_number(Id::Delta, v);
  });
  cmd->add_flag("--dither", options->dither, "Dither the 8-bit output (+-1 LSB triangular noise)");
  cmd->add_option("--json", options->json, "Write a JSON report to this file")
      ->check(non_empty_path());
  cmd->add_option("--backend", options->backend,
                  "cpu: the fast float path on every core; reference: the double-precision "
                  "reference; gpu: the GL pipeline (headless EGL)")
      ->check(CLI::IsMember({"cpu", "reference", "gpu"}))
      ->capture_default_str();
  add_parameter_option(*cmd, Id::Precision, [o = options.get()](const std::string& v) {
    o->precision = tonemap::parse_word(Id::Precision, v);
  });
  add_parameter_option(*cmd, Id::Blur, [o = options.get()](const std::string& v) {
    o->blur = tonemap::parse_word(Id::Blur, v);
  });
  cmd->add_option("--gl", options->gl,
                  "With --backend gpu: the headless context, EGL surfaceless or OSMesa")
      ->check(CLI::IsMember({"egl", "osmesa"}))
      ->capture_default_str();
  cmd->add_flag("--gles", options->gles,
                "With --backend gpu: an OpenGL ES 3 context instead of OpenGL 3.3 core");
  tonemap::AdaptationParams& a = options->adaptation;
  add_parameter_option(*cmd, Id::Dt, [o = options.get()](const std::string& v) {
    o->dt = tonemap::parse_number(Id::Dt, v);
  });
  add_parameter_option(*cmd, Id::TauUp, [&a](const std::string& v) {
    a.tau_up = tonemap::parse_number(Id::TauUp, v);
  });
  add_parameter_option(*cmd, Id::TauDown, [&a](const std::string& v) {
    a.tau_down = tonemap::parse_number(Id::TauDown, v);
  });
  add_parameter_option(*cmd, Id::DtMax, [&a](const std::string& v) {
    a.dt_max = tonemap::parse_number(Id::DtMax, v);
  });
  add_integer_option(*cmd, "--first-frame", options->first_frame, 0,
                     std::numeric_limits<long long>::max(),
                     "Sequence: number of the first output frame");
  add_operator_options(*cmd, options->op, true);
  options->command = cmd;
  return [options] { return run_map(*options); };
}

}  // namespace hdrtm
