// hdrtm's options for the global operators of tonemap/operators.hpp (map --operator, and the
// operators command): the operator, its sampled path, and every operator's own parameters.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "tonemap/operator_frame.hpp"
#include "tonemap/operators.hpp"

namespace hdrtm {

struct OperatorOptions {
  std::string name;  // empty or "reinhard": Reinhard's operator as before (map without --operator)
  std::string sampling = "halton";
  tonemap::OperatorFrameOptions frame;
  tonemap::operators::OperatorValues values;  // only those given
};

// --sampling, --samples, --segments, --sample-refresh, --sample-filter and each operator's
// parameters (--drago03-bias, ...). With `with_name`, --operator too.
void add_operator_options(CLI::App& command, OperatorOptions& options, bool with_name);

// --sampling's strategy with --samples, --sample-refresh and --sample-filter.
tonemap::sampling::SamplingParams sampling_params(const OperatorOptions& options);

// The operator and its frames; `reinhard` holds --key and --white (reinhard02), --delta and
// --saturation. Throws UsageError for a parameter of another operator, or a sampling option
// without --operator.
std::unique_ptr<tonemap::OperatorFrames> make_operator_frames(
    const OperatorOptions& options, const tonemap::ToneMapParams& reinhard,
    const CLI::App& command);

}  // namespace hdrtm
