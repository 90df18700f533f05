// How hdrtm, hdrterrain and the hdrshim launcher end a command line they are not to run:
// CLI11's --help and --version (printed, exit 0), or a usage error said on stderr (exit 2).
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>

namespace hdrtm {

inline int usage_error(const std::string& program, const std::string& message) {
  std::cerr << program << ": usage error: " << message << "\n(see " << program << " --help)\n";
  return 2;
}

// Parses the command line into `app`: nothing when the program is to go on, else the exit code.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                             const std::string& program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" of exit code 0 to CLI11: it prints them.
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(program, e.what());
  }
  return std::nullopt;
}

}  // namespace hdrtm
