// The process's settings: the variables and the config files, read at the first call, and
// read again when a config file changes (inotify on their folders, polled from the frame path:
// one non-blocking read a frame, none when no folder exists).
#include <fcntl.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <utility>

#include "config_files.hpp"
#include "settings.hpp"
#include "tonemap/parameters.hpp"

namespace hdrshim {

namespace {

// What the settings are read from besides the table's variables.
constexpr const char* kConfigVariables[] = {"XDG_CONFIG_HOME", "HOME", "HDRSHIM_CONFIG",
                                            "HDRSHIM_CONFIG_FILE"};

Environment process_variables() {
  Environment environment;
  for (const tonemap::Parameter& p : tonemap::parameters()) {
    if (p.variable.empty()) continue;
    const std::string name(p.variable);
    if (const char* value = std::getenv(name.c_str())) environment[name] = value;
  }
  for (const tonemap::OperatorSetting& s : tonemap::operator_settings()) {
    if (const char* value = std::getenv(s.variable.c_str())) environment[s.variable] = value;
  }
  for (const char* name : kConfigVariables) {
    if (const char* value = std::getenv(name)) environment[name] = value;
  }
  return environment;
}

// The program's executable's file name (its per-program config file), and its name as the
// kernel knows it (HDRSHIM_EXCLUDE: 15 characters).
std::string executable_name() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) return "";
  const std::string full(path, static_cast<size_t>(n));
  return full.substr(full.rfind('/') + 1);
}

std::string comm_name() {
  std::string name;
  if (FILE* f = std::fopen("/proc/self/comm", "r")) {
    char text[64] = {};
    if (std::fgets(text, sizeof text, f)) name = text;
    std::fclose(f);
    while (!name.empty() && (name.back() == '\n' || name.back() == '\r')) name.pop_back();
  }
  return name;
}

struct Process {
  Environment variables = process_variables();
  std::string program = executable_name();
  std::atomic<const Settings*> current{nullptr};  // readings are never freed: references stay
  std::atomic<std::uint64_t> generation{0};
  std::mutex reload;
  int inotify = -1;
  std::set<std::string> watched;  // the config files' paths
};

Process& process() {
  static Process* p = new Process;  // never destroyed: hooks may run during exit
  return *p;
}

Settings read_settings(Process& p, std::vector<std::string>& warnings) {
  return parse_settings(with_config(p.variables, p.program, warnings), warnings);
}

// Which config files there are, for a player who wants to know where a game's own goes.
std::string config_files_text(const Process& p) {
  std::string text = "config files, each over the one before:";
  for (const std::string& path : config_paths(p.variables, p.program))
    text += " " + path + (access(path.c_str(), R_OK) == 0 ? " (read)" : " (none)");
  return text;
}

// Watches the folders of the config files that exist, for writes, renames and removals of the
// files (editors replace a file by renaming another over it).
void watch(Process& p) {
  for (const std::string& path : config_paths(p.variables, p.program)) {
    const std::string dir = path.substr(0, path.rfind('/') + 1);
    if (dir.empty()) continue;
    if (p.inotify < 0) p.inotify = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (p.inotify < 0) return;
    if (inotify_add_watch(p.inotify, dir.c_str(),
                          IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE | IN_DELETE | IN_MOVED_FROM) >=
        0)
      p.watched.insert(path);
  }
}

// Whether an event since the last call concerns one of the files.
bool files_changed(Process& p) {
  alignas(inotify_event) char buffer[4096];
  bool changed = false;
  for (;;) {
    const ssize_t n = read(p.inotify, buffer, sizeof buffer);
    if (n <= 0) break;
    for (ssize_t at = 0; at < n;) {
      const auto* event = reinterpret_cast<const inotify_event*>(buffer + at);
      if (event->len > 0) {
        for (const std::string& path : p.watched) {
          if (path.compare(path.rfind('/') + 1, std::string::npos, event->name) == 0)
            changed = true;
        }
      }
      at += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
    }
  }
  return changed;
}

// Makes `next` the process's settings (the reading it replaces stays, for the references
// taken to it) and tells the contexts, by the generation. Under `p.reload`.
void publish(Process& p, Settings next) {
  p.current.store(new Settings(std::move(next)), std::memory_order_release);
  p.generation.fetch_add(1, std::memory_order_acq_rel);
}

}  // namespace

const Settings& settings() {
  static const Settings* first = [] {
    Process& p = process();
    std::vector<std::string> warnings;
    auto* parsed = new Settings(read_settings(p, warnings));
    configure_log(parsed->log_level, parsed->log_path);
    for (const std::string& warning : warnings) log(LogLevel::Warn, warning);
    log(LogLevel::Info, config_files_text(p));
    if (parsed->enabled && !parsed->exclude.empty()) {
      const std::string name = comm_name();
      if (excluded(*parsed, name)) {
        parsed->enabled = false;
        log(LogLevel::Info, "HDRSHIM_EXCLUDE names " + name + ": passing everything through");
      }
    }
    if (parsed->enabled) watch(p);
    p.current.store(parsed, std::memory_order_release);
    return parsed;
  }();
  const Settings* now = process().current.load(std::memory_order_acquire);
  return now ? *now : *first;
}

void reload_settings_if_changed() {
  settings();
  Process& p = process();
  if (p.inotify < 0) return;
  const std::unique_lock lock(p.reload, std::try_to_lock);
  if (!lock.owns_lock() || !files_changed(p)) return;
  std::vector<std::string> warnings;
  const Settings fresh = read_settings(p, warnings);
  for (const std::string& warning : warnings) log(LogLevel::Warn, warning);
  // The tone mapping's parameters change live; what decides which programs, contexts and
  // windows are tone-mapped, where captures go and the buffers' precision stay as they were.
  Settings next = *p.current.load(std::memory_order_acquire);
  next.params = fresh.params;
  next.adaptation = fresh.adaptation;
  next.fixed_dt = fresh.fixed_dt;
  next.blur = fresh.blur;
  next.statistics_samples = fresh.statistics_samples;
  next.operator_name = fresh.operator_name;
  next.sampling = fresh.sampling;
  next.segments = fresh.segments;
  next.operator_values = fresh.operator_values;
  next.input = fresh.input;
  next.input_scale = fresh.input_scale;
  next.expansion = fresh.expansion;
  next.expand_lift = fresh.expand_lift;
  next.saturation_given = fresh.saturation_given;
  next.gamut_given = fresh.gamut_given;
  next.gamma_ramp = fresh.gamma_ramp;
  next.dither = fresh.dither;
  next.hud = fresh.hud;  // shown, hidden, moved or changed from the next frame
  log(LogLevel::Info,
      "a config file changed: tone mapping with " +
          (next.operator_name.empty() ? "key " + tonemap::shortest(next.params.key) + ", " +
                                            next.params.zones_text() + " zones"
                                      : "the operator " + next.operator_name));
  publish(p, std::move(next));
}

void cycle_zones() {
  settings();
  Process& p = process();
  const std::lock_guard lock(p.reload);
  Settings next = *p.current.load(std::memory_order_acquire);
  tonemap::ToneMapParams& params = next.params;
  params.set_zones(params.zones == 0 ? "auto" : params.auto_zones ? "8" : "0");
  log(LogLevel::Info, "the cycle key: " + params.zones_text() + " zones");
  publish(p, std::move(next));
}

std::uint64_t settings_generation() {
  return process().generation.load(std::memory_order_acquire);
}

}  // namespace hdrshim
