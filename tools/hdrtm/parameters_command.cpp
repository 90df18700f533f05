// hdrtm parameters: the parameter table (tonemap/parameters.hpp) as Markdown, every column;
// docs/parameters.md holds its output (a test compares them).
#include <iostream>
#include <string>

#include "commands.hpp"
#include "tonemap/parameters.hpp"

namespace hdrtm {

namespace {

// A table cell: code in backticks, "—" for none.
std::string code(std::string_view text) {
  return text.empty() ? "—" : "`" + std::string(text) + "`";
}

int run_parameters() {
  std::cout
      << "| name | variable | launcher | hdrtm | setter | type | range | default | meaning |\n"
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const tonemap::Parameter& p : tonemap::parameters()) {
    std::string launcher = code(p.launcher);
    if (!p.launcher_flag_value.empty())
      launcher += " (sets " + std::string(p.launcher_flag_value) + ")";
    std::string defaults = code(p.default_text);
    if (!p.hdrtm_default.empty()) defaults += ", hdrtm " + code(p.hdrtm_default);
    if (!p.fallback.empty()) defaults += "; a bad value: " + code(p.fallback);
    std::cout << "| " << p.name << " | " << code(p.variable) << " | " << launcher << " | "
              << code(p.hdrtm) << " | " << code(p.setter) << " | " << tonemap::type_name(p.type)
              << " | " << tonemap::range_text(p) << " | " << defaults << " | " << p.doc << " |\n";
  }
  return 0;
}

}  // namespace

Action add_parameters_command(CLI::App& app) {
  app.add_subcommand("parameters",
                     "Print the parameter table: variables, options, setters, ranges, defaults");
  return [] { return run_parameters(); };
}

}  // namespace hdrtm
