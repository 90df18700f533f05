// hdrtm parameters: the parameter table (tonemap/parameters.hpp) as Markdown, every column;
// docs/parameters.md holds its output (a test compares them). With --config, the shim's
// config file with every key commented out at its default: docs/hdrshim.conf.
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

// An operator's parameter's meaning, and whose it is.
std::string operator_doc(const tonemap::OperatorSetting& s) {
  return std::string(s.parameter->doc) + " (operator " + std::string(s.op->name) + ")";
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
  // The operators' own parameters, from operators::operator_list().
  for (const tonemap::OperatorSetting& s : tonemap::operator_settings()) {
    std::cout << "| " << s.name << " | " << code(s.variable) << " | " << code(s.option) << " | "
              << code(s.option) << " | `tmSetOperatorParameter` | "
              << (s.parameter->integer ? "integer" : "number") << " | " << tonemap::range_text(s)
              << " | " << code(tonemap::default_text(s)) << " | " << operator_doc(s) << " |\n";
  }
  return 0;
}

int run_config() {
  std::cout << "# hdrshim's config file: every key of the shim at its default, commented out.\n"
               "# Copy it to ~/.config/hdrshim/hdrshim.conf (every program), or\n"
               "# ~/.config/hdrshim/<executable>.conf (one program), or name it with\n"
               "# HDRSHIM_CONFIG_FILE; the HDRSHIM_* variables override it. Edits apply to\n"
               "# running programs within a frame or two (the tone mapping's keys; the others\n"
               "# at the next start). docs/shim.md, \"Config files\"; docs/parameters.md.\n";
  for (const tonemap::Parameter& p : tonemap::parameters()) {
    if (p.variable.empty()) continue;
    std::cout << "\n# " << p.doc << "\n# " << tonemap::type_name(p.type) << ", "
              << tonemap::range_text(p) << "; the variable " << p.variable << "\n";
    if (tonemap::check(p.id, p.default_text))  // not a value ("the clock", "none"): unset
      std::cout << "# unset: " << p.default_text << "\n#" << p.name << "=\n";
    else
      std::cout << "#" << p.name << "=" << p.default_text << "\n";
  }
  for (const tonemap::OperatorSetting& s : tonemap::operator_settings()) {
    std::cout << "\n# " << operator_doc(s) << "\n# "
              << (s.parameter->integer ? "integer" : "number") << ", " << tonemap::range_text(s)
              << "; the variable " << s.variable << "\n#" << s.name << "="
              << tonemap::default_text(s) << "\n";
  }
  return 0;
}

}  // namespace

Action add_parameters_command(CLI::App& app) {
  auto* command = app.add_subcommand(
      "parameters", "Print the parameter table: variables, options, setters, ranges, defaults");
  static bool config = false;
  command->add_flag("--config", config,
                    "Print the shim's config file instead, every key commented out at its default");
  return [] { return config ? run_config() : run_parameters(); };
}

}  // namespace hdrtm
