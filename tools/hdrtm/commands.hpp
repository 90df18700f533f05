// The subcommands of hdrtm: each registers its options and returns the action to run.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace hdrtm {

// An action returns the process exit status; it may throw std::exception for errors.
using Action = std::function<int()>;

Action add_map_command(CLI::App& app);
Action add_compare_command(CLI::App& app);
Action add_stats_command(CLI::App& app);
Action add_convert_command(CLI::App& app);
Action add_accuracy_command(CLI::App& app);
Action add_bench_command(CLI::App& app);
Action add_report_command(CLI::App& app);

}  // namespace hdrtm
