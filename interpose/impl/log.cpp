#include "log.hpp"

#include <cstdio>
#include <mutex>
#include <set>

namespace hdrshim {

namespace {

std::mutex mutex;
LogLevel threshold = LogLevel::Warn;
FILE* target = nullptr;  // nullptr: stderr
std::set<std::string> seen;

const char* level_name(LogLevel level) {
  switch (level) {
    case LogLevel::Error:
      return "error";
    case LogLevel::Warn:
      return "warning";
    case LogLevel::Info:
      return "info";
    default:
      return "debug";
  }
}

}  // namespace

void configure_log(LogLevel level, const std::string& path) {
  const std::lock_guard lock(mutex);
  threshold = level;
  if (!path.empty() && path != "stderr") {
    target = std::fopen(path.c_str(), "a");
    if (!target)
      std::fprintf(stderr, "hdrshim: warning: cannot open the log file %s; logging to stderr\n",
                   path.c_str());
  }
}

bool log_enabled(LogLevel level) {
  return level != LogLevel::Off && level <= threshold;
}

void log(LogLevel level, const std::string& message) {
  if (!log_enabled(level)) return;
  const std::lock_guard lock(mutex);
  FILE* out = target ? target : stderr;
  std::fprintf(out, "hdrshim: %s: %s\n", level_name(level), message.c_str());
  std::fflush(out);
}

void log_once(LogLevel level, const std::string& key, const std::string& message) {
  {
    const std::lock_guard lock(mutex);
    if (!seen.insert(key).second) return;
  }
  log(level, message);
}

}  // namespace hdrshim
