// hdrshim [options] -- program [args...]: runs a program with libhdrshim.so preloaded and the
// shim's settings in its environment (each option sets one HDRSHIM_* variable; see
// docs/shim.md). The program's exit code is ours; 127 when it cannot be started.
#include <unistd.h>
#include <cmath>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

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
      "the options below (each sets the HDRSHIM_* variable named in its help)"};
  app.footer("Example: hdrshim --zones 8 --stats frames.jsonl -- glxgears");
  std::map<std::string, std::string> env;
  auto set = [&](const char* option, const char* variable, const std::string& help,
                 CLI::Validator check = CLI::Validator()) {
    auto* o = app.add_option_function<std::string>(
        option, [&env, variable](const std::string& v) { env[variable] = v; },
        help + " (" + variable + ")");
    if (!check.get_description().empty() || check.get_name() != "") o->check(check);
    return o;
  };
  bool off = false;
  app.add_flag("--off", off, "Load the shim but do no tone mapping (HDRSHIM=0)");
  set("--key", "HDRSHIM_KEY", "Key value a, default 0.18", hdrtm::positive_number());
  set("--zones", "HDRSHIM_ZONES",
      "Local operator scales 0..8, or auto (up to 8, as many as a frame needs), default 0 "
      "(global)",
      hdrtm::zones_value());
  set("--zone-tolerance", "HDRSHIM_ZONE_TOLERANCE",
      "zones auto: display change below which scales are left out, default 1/255",
      hdrtm::number_in(std::nextafter(0.0, 1.0), 1, "in (0, 1]"));
  set("--epsilon", "HDRSHIM_EPSILON", "Activity threshold, default 0.05", hdrtm::positive_number());
  set("--phi", "HDRSHIM_PHI", "Sharpening, default 8", hdrtm::non_negative_number());
  set("--saturation", "HDRSHIM_SATURATION", "Colour saturation 0..1, default 0.6",
      hdrtm::number_in(0, 1, "a number from 0 to 1"));
  set("--white", "HDRSHIM_WHITE", "Burn-out: inf, max or a positive number, default inf",
      hdrtm::white_point());
  set("--tau-up", "HDRSHIM_TAU_UP", "Adaptation to brighter scenes, seconds, default 0.1",
      hdrtm::non_negative_number());
  set("--tau-down", "HDRSHIM_TAU_DOWN", "Adaptation to darker scenes, seconds, default 0.4",
      hdrtm::non_negative_number());
  set("--dt-max", "HDRSHIM_DT_MAX", "Largest adaptation step, seconds or inf, default 0.1",
      hdrtm::positive_number());
  set("--dt", "HDRSHIM_DT", "Fixed time step per frame, seconds (default: the clock)",
      hdrtm::non_negative_number());
  set("--precision", "HDRSHIM_PRECISION", "Intermediate buffers fp16 or fp32, default fp16",
      CLI::IsMember({"fp16", "fp32"}));
  set("--blur", "HDRSHIM_BLUR", "Local operator blur exact or pyramid, default exact",
      CLI::IsMember({"exact", "pyramid"}));
  set("--input", "HDRSHIM_INPUT", "What the program writes: auto, linear or srgb",
      CLI::IsMember({"auto", "linear", "srgb"}));
  set("--dither", "HDRSHIM_DITHER", "Dither the 8-bit output: 1 or 0, default 1",
      CLI::IsMember({"0", "1"}));
  set("--capture-dir", "HDRSHIM_CAPTURE_DIR", "Write captured frames (EXR, PNG, JSON) here");
  set("--capture-frames", "HDRSHIM_CAPTURE_FRAMES",
      "Frames to capture, like 0,5,10-20,100- (default all)");
  set("--stats", "HDRSHIM_STATS", "Write per-frame statistics as JSON lines to this file");
  set("--log", "HDRSHIM_LOG", "Log level off|error|warn|info|debug, optionally :FILE");
  set("--exclude", "HDRSHIM_EXCLUDE", "Programs left alone, by name (comma-separated)");
  set("--min-size", "HDRSHIM_MIN_SIZE", "Drawables smaller than WxH are left alone");
  set("--window-title", "HDRSHIM_WINDOW_TITLE",
      "Only windows whose title matches this pattern (* ? [...]) are tone-mapped, default *");
  set("--osmesa-frame", "HDRSHIM_OSMESA_FRAME",
      "Where OSMesa frames end: finish, flush, makecurrent (a list)");
  std::string library = default_library();
  app.add_option("--library", library, "The shim to preload (HDRSHIM_LIBRARY)")
      ->capture_default_str();
  std::vector<std::string> command;
  app.add_option("command", command, "The program and its arguments, after --")
      ->required()
      ->take_all();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "hdrshim: usage error: " << e.what() << "\n(see hdrshim --help)\n";
    return 2;
  }

  if (!std::filesystem::exists(as_loaded_here(library))) {
    std::cerr << "hdrshim: " << as_loaded_here(library) << " does not exist (use --library)\n";
    return 2;
  }
  if (off) env["HDRSHIM"] = "0";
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
