// The shim's messages: one line each, prefixed "hdrshim:", to stderr or a file
// (HDRSHIM_LOG=LEVEL[:PATH]). Warnings about one cause are given once per process.
#pragma once

#include <string>

namespace hdrshim {

enum class LogLevel { Off, Error, Warn, Info, Debug };

void configure_log(LogLevel level, const std::string& path);
bool log_enabled(LogLevel level);
void log(LogLevel level, const std::string& message);
// Logs `message` the first time `key` is seen, and never again.
void log_once(LogLevel level, const std::string& key, const std::string& message);

}  // namespace hdrshim
