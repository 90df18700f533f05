// hdrtm: the offline tone mapper and its measuring tools.
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>

#include "command_line.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hdrtm: Reinhard photographic tone mapping of HDR images and sequences"};
  app.require_subcommand(1);
  app.set_version_flag("--version", HDRSHIM_VERSION);
  std::map<const CLI::App*, hdrtm::Action> actions;
  auto add = [&](hdrtm::Action (*adder)(CLI::App&)) {
    hdrtm::Action action = adder(app);
    actions[app.get_subcommands({}).back()] = std::move(action);
  };
  add(hdrtm::add_map_command);
  add(hdrtm::add_compare_command);
  add(hdrtm::add_stats_command);
  add(hdrtm::add_convert_command);
  add(hdrtm::add_accuracy_command);
  add(hdrtm::add_bench_command);
  add(hdrtm::add_report_command);
  add(hdrtm::add_parameters_command);
  add(hdrtm::add_operators_command);
  add(hdrtm::add_look_command);

  if (const auto exit_code = hdrtm::parse_command_line(app, argc, argv, "hdrtm")) return *exit_code;
  try {
    for (const CLI::App* sub : app.get_subcommands()) return actions.at(sub)();
  } catch (const hdrtm::UsageError& e) {
    return hdrtm::usage_error("hdrtm", e.what());
  } catch (const std::exception& e) {
    std::cerr << "hdrtm: error: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
