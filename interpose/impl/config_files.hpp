// Settings from files, as people who run games under MangoHud or vkBasalt expect them: a
// `key=value` line per parameter, by the parameter table's names (docs/parameters.md), in
//   $XDG_CONFIG_HOME/hdrshim/hdrshim.conf          (~/.config when XDG_CONFIG_HOME is unset)
//   $XDG_CONFIG_HOME/hdrshim/<executable>.conf     the program's own
//   HDRSHIM_CONFIG_FILE=path                       a file named for this run
//   HDRSHIM_CONFIG="zones=8,key=0.12"              one line, comma-separated
// each over the ones before, and the HDRSHIM_* variables over all of them. A bad line is
// reported with its file and line number and left out; the rest applies.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "settings.hpp"

namespace hdrshim {

// The files that may hold settings, lowest precedence first, whether or not they exist.
std::vector<std::string> config_paths(const Environment& variables, const std::string& program);

// Adds the variables `text` sets to `into` (a line each, `#` comments and blank lines
// skipped; with `one_line`, comma-separated items, where an item without `=` continues the
// value before it, so that lists stay whole: "capture_frames=0,5,key=0.2"). `where` names the
// source in warnings ("FILE:LINE: ...").
void read_config_text(std::string_view text, const std::string& where, bool one_line,
                      Environment& into, std::vector<std::string>& warnings);

// What the settings are parsed from: the files and HDRSHIM_CONFIG, then `variables` over them.
Environment with_config(const Environment& variables, const std::string& program,
                        std::vector<std::string>& warnings);

}  // namespace hdrshim
