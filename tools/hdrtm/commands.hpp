// The subcommands of hdrtm: each registers its options and returns the action to run.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>

namespace hdrtm {

// An action returns the process exit status; it may throw std::exception for errors.
using Action = std::function<int()>;

// A command line wrong in a way its options alone do not show (a sequence written to one
// file): exit status 2, as for CLI11's parse errors.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

Action add_map_command(CLI::App& app);
Action add_compare_command(CLI::App& app);
Action add_stats_command(CLI::App& app);
Action add_convert_command(CLI::App& app);
Action add_accuracy_command(CLI::App& app);
Action add_bench_command(CLI::App& app);
Action add_report_command(CLI::App& app);
Action add_parameters_command(CLI::App& app);
Action add_operators_command(CLI::App& app);
Action add_look_command(CLI::App& app);

}  // namespace hdrtm
