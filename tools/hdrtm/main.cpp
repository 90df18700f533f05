// hdrtm: the offline tone mapper and its measuring tools.
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "hdrtm: usage error: " << e.what() << "\n(see hdrtm --help)\n";
    return 2;
  }
  try {
    for (const CLI::App* sub : app.get_subcommands()) return actions.at(sub)();
  } catch (const std::exception& e) {
    std::cerr << "hdrtm: error: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
