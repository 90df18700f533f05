#include "config_files.hpp"

#include <fstream>
#include <sstream>

#include "tonemap/parameters.hpp"

namespace hdrshim {

namespace {

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

const tonemap::Parameter* row_named(std::string_view name) {
  for (const tonemap::Parameter& p : tonemap::parameters()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

// One `key=value`: checked against the table, added to `into` under its variable.
void read_item(std::string_view item, const std::string& where, Environment& into,
               std::vector<std::string>& warnings) {
  const auto equals = item.find('=');
  if (equals == std::string_view::npos) {
    warnings.push_back(where + ": expected key=value, found " + tonemap::quoted(item));
    return;
  }
  const std::string key(trimmed(item.substr(0, equals)));
  const std::string value(trimmed(item.substr(equals + 1)));
  const tonemap::Parameter* row = row_named(key);
  const tonemap::OperatorSetting* setting = tonemap::operator_setting_named(key);
  if (!row && setting && setting->name == key) {  // an operator's own: drago03_bias
    try {
      tonemap::parse_operator_value(*setting, value);
    } catch (const tonemap::ParameterError& e) {
      warnings.push_back(where + ": " + key + "=" + tonemap::quoted(value) + " is invalid (" +
                         e.what() + "); ignored");
      return;
    }
    into[setting->variable] = value;
    return;
  }
  if (!row) {
    warnings.push_back(where + ": unknown key " + tonemap::quoted(key) +
                       " (the keys are the names of docs/parameters.md); ignored");
    return;
  }
  if (row->variable.empty()) {
    warnings.push_back(where + ": " + key +
                       " is hdrtm's alone, not a setting of the shim; ignored");
    return;
  }
  if (const auto problem = tonemap::check(row->id, value)) {
    warnings.push_back(where + ": " + key + "=" + tonemap::quoted(value) + " is invalid (" +
                       *problem + "); ignored");
    return;
  }
  into[std::string(row->variable)] = value;
}

std::string folder(const Environment& variables) {
  const auto xdg = variables.find("XDG_CONFIG_HOME");
  if (xdg != variables.end() && !xdg->second.empty() && xdg->second[0] == '/')
    return xdg->second + "/hdrshim";
  const auto home = variables.find("HOME");
  if (home != variables.end() && !home->second.empty()) return home->second + "/.config/hdrshim";
  return "";
}

}  // namespace

std::vector<std::string> config_paths(const Environment& variables, const std::string& program) {
  std::vector<std::string> paths;
  const std::string dir = folder(variables);
  if (!dir.empty()) {
    paths.push_back(dir + "/hdrshim.conf");
    if (!program.empty() && program.find('/') == std::string::npos && program[0] != '.')
      paths.push_back(dir + "/" + program + ".conf");
  }
  const auto file = variables.find("HDRSHIM_CONFIG_FILE");
  if (file != variables.end() && !file->second.empty()) paths.push_back(file->second);
  return paths;
}

void read_config_text(std::string_view text, const std::string& where, bool one_line,
                      Environment& into, std::vector<std::string>& warnings) {
  if (one_line) {
    std::vector<std::string> items;
    size_t start = 0;
    while (start <= text.size()) {
      const size_t comma = std::min(text.find(',', start), text.size());
      const std::string_view piece = text.substr(start, comma - start);
      const bool continues = !items.empty() && piece.find('=') == std::string_view::npos;
      if (!trimmed(piece).empty()) {  // empty items are nothing
        if (continues)
          items.back() += "," + std::string(piece);  // a list's next item
        else
          items.emplace_back(piece);
      }
      start = comma + 1;
    }
    for (const std::string& item : items) read_item(item, where, into, warnings);
    return;
  }
  size_t number = 0, start = 0;
  while (start < text.size()) {
    const size_t end = std::min(text.find('\n', start), text.size());
    ++number;
    const std::string_view line = trimmed(text.substr(start, end - start));
    start = end + 1;
    if (line.empty() || line[0] == '#') continue;
    read_item(line, where + ":" + std::to_string(number), into, warnings);
  }
}

Environment with_config(const Environment& variables, const std::string& program,
                        std::vector<std::string>& warnings) {
  Environment from_files;
  for (const std::string& path : config_paths(variables, program)) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      if (variables.count("HDRSHIM_CONFIG_FILE") && variables.at("HDRSHIM_CONFIG_FILE") == path)
        warnings.push_back("HDRSHIM_CONFIG_FILE: cannot read " + path);
      continue;
    }
    std::ostringstream text;
    text << in.rdbuf();
    read_config_text(text.str(), path, false, from_files, warnings);
  }
  if (const auto line = variables.find("HDRSHIM_CONFIG"); line != variables.end())
    read_config_text(line->second, "HDRSHIM_CONFIG", true, from_files, warnings);
  Environment result = variables;
  for (const auto& [name, value] : from_files) result.emplace(name, value);  // variables win
  return result;
}

}  // namespace hdrshim
