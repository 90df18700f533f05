// hdrshim [options] -- program [args...]: runs a program with libhdrshim.so preloaded and the
// shim's settings in its environment (each option sets one HDRSHIM_* variable; see
// docs/shim.md). The program's exit code is ours; 127 when it cannot be started.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "tonemap/parameters.hpp"
#include "validators.hpp"

namespace {

// The folder of this executable, to find the shim in the build beside it.
std::filesystem::path executable_folder() {
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : self.parent_path();
}

// ../$LIB/libhdrshim.so, with $LIB left for the dynamic linker to expand in each process: the
// 64-bit shim for 64-bit programs, the 32-bit one for 32-bit programs (cmake/Multilib.cmake).
std::string default_library() {
  if (const char* env = std::getenv("HDRSHIM_LIBRARY"); env && *env) return env;
  return (executable_folder() / ".." / HDRSHIM_PRELOAD_DIR / "libhdrshim.so")
      .lexically_normal()
      .string();
}

// The library a 64-bit process will load for `preload`: $LIB as this process's dynamic linker
// expands it.
std::string as_loaded_here(std::string preload) {
  for (const std::string token : {"${LIB}", "$LIB"}) {
    for (size_t at; (at = preload.find(token)) != std::string::npos;)
      preload.replace(at, token.size(), HDRSHIM_LIB_DIR);
  }
  return preload;
}

// LD_PRELOAD with `library` first, not added twice (a launcher started under itself, or a
// user who preloads it already).
std::string preload_with(const std::string& library, const char* existing) {
  const std::string name = std::filesystem::path(library).filename().string();
  std::vector<std::string> entries;
  std::stringstream items(existing ? existing : "");
  std::string item;
  while (items >> item) {  // ld.so splits on spaces and colons
    std::stringstream parts(item);
    std::string part;
    while (std::getline(parts, part, ':')) {
      if (!part.empty() && std::filesystem::path(part).filename().string() != name)
        entries.push_back(part);
    }
  }
  std::string out = library;
  for (const std::string& e : entries) out += ":" + e;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs a program with HDR tone mapping: libhdrshim.so preloaded, configured by "
      "the options below (each sets the HDRSHIM_* variable named in its help).\n"
      "  hdrshim [OPTIONS] [--] PROGRAM [ARGS...]"};
  app.footer(
      "Examples: hdrshim --zones 8 --stats frames.jsonl -- glxgears\n"
      "          hdrshim %command%    (Steam's launch options)");
  // Every variable of the parameter table has its option here, checked as the shim reads it.
  std::map<std::string, std::string> env;
  for (const tonemap::Parameter& p : tonemap::parameters()) {
    if (p.launcher.empty() || p.variable.empty()) continue;
    const std::string variable(p.variable);
    if (!p.launcher_flag_value.empty()) {
      const std::string value(p.launcher_flag_value);
      app.add_flag_callback(
          std::string(p.launcher), [&env, variable, value] { env[variable] = value; },
          std::string(p.doc) + " (" + variable + "=" + value + ")");
      continue;
    }
    app.add_option_function<std::string>(
           std::string(p.launcher), [&env, variable](const std::string& v) { env[variable] = v; },
           hdrtm::parameter_help(p, p.default_text) + " (" + variable + ")")
        ->type_name(hdrtm::value_name(p))
        ->check(hdrtm::parameter_check(p.id));
  }
  // And every operator's own parameters (--drago03-bias), from the operators' list.
  for (const tonemap::OperatorSetting& s : tonemap::operator_settings()) {
    const std::string variable = s.variable;
    app.add_option_function<std::string>(
           s.option, [&env, variable](const std::string& v) { env[variable] = v; },
           std::string(s.parameter->doc) + " (--operator " + std::string(s.op->name) + "; " +
               tonemap::range_text(s) + "; default " + tonemap::default_text(s) + ") (" + variable +
               ")")
        ->type_name(s.parameter->integer ? "INTEGER" : "NUMBER")
        ->check(hdrtm::check_with(
            [&s](const std::string& text) { tonemap::parse_operator_value(s, text); }));
  }
  std::string library = default_library();
  app.add_option("--library", library, "The shim to preload (HDRSHIM_LIBRARY)")
      ->check(hdrtm::non_empty_path())
      ->capture_default_str();
  app.set_version_flag("--version", HDRSHIM_VERSION);
  // The program and its arguments follow the options, with or without `--`: Steam's launch
  // options say `hdrshim %command%`, as `mangohud %command%`. Parsing stops at the first word
  // that is not an option of ours, so the program's own options stay its own.
  app.prefix_command();
  if (const auto exit_code = hdrtm::parse_command_line(app, argc, argv, "hdrshim"))
    return *exit_code;
  std::vector<std::string> command = app.remaining();
  if (!command.empty() && command.front() == "--") command.erase(command.begin());
  if (command.empty())
    return hdrtm::usage_error("hdrshim",
                              "no program to run: hdrshim [OPTIONS] [--] PROGRAM [ARGS]");

  if (!std::filesystem::exists(as_loaded_here(library))) {
    std::cerr << "hdrshim: " << as_loaded_here(library) << " does not exist (use --library)\n";
    return 2;
  }
  for (const auto& [name, value] : env) setenv(name.c_str(), value.c_str(), 1);
  const std::string preload = preload_with(library, std::getenv("LD_PRELOAD"));
  setenv("LD_PRELOAD", preload.c_str(), 1);

  std::vector<char*> args;
  for (std::string& a : command) args.push_back(a.data());
  args.push_back(nullptr);
  execvp(args[0], args.data());
  std::cerr << "hdrshim: cannot run " << command[0] << ": " << std::strerror(errno) << '\n';
  return 127;
}
