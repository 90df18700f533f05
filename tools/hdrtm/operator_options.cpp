#include "operator_options.hpp"

#include "commands.hpp"
#include "tonemap/parameters.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace ops = tonemap::operators;

namespace {

const char* const kSamplingOptions[] = {"--sampling", "--samples", "--segments", "--sample-refresh",
                                        "--sample-filter"};

}  // namespace

void add_operator_options(CLI::App& cmd, OperatorOptions& o, bool with_name) {
  if (with_name) {
    // "reinhard", as the shim's HDRSHIM_OPERATOR takes it, is the same as no --operator.
    std::vector<std::string> names = {"reinhard"};
    for (const ops::OperatorInfo& info : ops::operator_list()) names.emplace_back(info.name);
    cmd.add_option("--operator", o.name,
                   "A global operator through the sampled path of Artusi et al. 2003 "
                   "(docs/operators.md); reinhard, or without it: Reinhard's operator as above")
        ->check(CLI::IsMember(names));
  }
  cmd.add_option("--sampling", o.sampling,
                 "With --operator: exact (the operator on every pixel), or the samples its curve "
                 "is fitted to: halton, downsample, random")
      ->check(CLI::IsMember({"exact", "halton", "downsample", "random"}))
      ->capture_default_str();
  tonemap::sampling::SamplingParams& s = o.frame.sampling;
  add_integer_option(cmd, "--samples", s.samples, tonemap::sampling::kMinSamples,
                     tonemap::sampling::kMaxSamples, "With --operator: samples per frame, N");
  add_integer_option(cmd, "--segments", o.frame.segments, 1, tonemap::kMaxSegments,
                     "With --operator: segments of the fitted curve");
  add_number_option(cmd, "--sample-refresh", s.refresh, tonemap::Bounds{0.0, 1.0, true, false},
                    "With --operator, a sequence: the fraction of the samples drawn anew each "
                    "frame (the rest are reused)");
  add_integer_option(cmd, "--sample-filter", s.filter_radius, 0, 16,
                     "With --operator --sampling random: the box filter's radius r, (2r+1)^2 "
                     "pixels");
  // Each operator's parameters, under the names the shim's settings give them too.
  for (const tonemap::OperatorSetting& setting : tonemap::operator_settings()) {
    const tonemap::OperatorSetting* s = &setting;
    const std::string key(s->parameter->key);
    const auto parse = [s](const std::string& text) {
      return tonemap::parse_operator_value(*s, text);
    };
    cmd.add_option_function<std::string>(
           s->option, [&o, key, parse](const std::string& text) { o.values[key] = parse(text); },
           std::string(s->parameter->doc) + " (--operator " + std::string(s->op->name) + "; " +
               s->parameter->bounds.text() + "; default " + tonemap::default_text(*s) + ")")
        ->check(check_with(parse))
        ->type_name(s->parameter->integer ? "INTEGER" : "NUMBER");
  }
}

tonemap::sampling::SamplingParams sampling_params(const OperatorOptions& o) {
  tonemap::sampling::SamplingParams sampling = o.frame.sampling;
  sampling.strategy = tonemap::sampling::strategy_named(o.sampling);
  return sampling;
}

std::unique_ptr<tonemap::OperatorFrames> make_operator_frames(
    const OperatorOptions& o, const tonemap::ToneMapParams& reinhard, const CLI::App& command) {
  if (o.name.empty() || o.name == "reinhard") {
    const std::string needs = " needs --operator (one of the global operators, not reinhard)";
    for (const char* option : kSamplingOptions) {
      if (command.count(option) > 0) throw UsageError(std::string(option) + needs);
    }
    if (!o.values.empty()) throw UsageError("--" + o.values.begin()->first + needs);
    return nullptr;
  }
  tonemap::OperatorFrameOptions frame = o.frame;
  frame.sampling = sampling_params(o);
  frame.delta = reinhard.delta;
  frame.saturation = reinhard.saturation;
  try {
    return std::make_unique<tonemap::OperatorFrames>(ops::make_operator(o.name, o.values, reinhard),
                                                     frame);
  } catch (const tonemap::ParameterError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace hdrtm
