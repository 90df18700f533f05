// The docs' tables of parameters agree with the parameter table: docs/parameters.md is
// `hdrtm parameters` word for word; the tables of docs/shim.md, docs/hdrtm.md and
// docs/operator.md list every row they should, with the table's option, default and range.
#include <gtest/gtest.h>

#include "config_files.hpp"

#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "test_support.hpp"
#include "tonemap/parameters.hpp"

namespace {

using tonemap::Parameter;

std::string doc(const std::string& name) {
  return test::read_text(std::string(DOCS_DIR) + "/" + name);
}

std::string without_backticks(std::string text) {
  std::string out;
  for (char c : text) {
    if (c != '`') out += c;
  }
  return out;
}

// The cells of each row of the Markdown table whose header row starts with `header`, trimmed,
// "\|" read as "|"; the header and the separator row left out.
std::vector<std::vector<std::string>> table_rows(const std::string& text,
                                                 const std::string& header) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  bool inside = false;
  for (std::string line; std::getline(lines, line);) {
    if (!inside) {
      inside = line.rfind(header, 0) == 0;
      if (inside) std::getline(lines, line);  // | --- | --- |
      continue;
    }
    if (line.empty() || line[0] != '|') break;
    std::vector<std::string> cells;
    std::string cell;
    for (size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
        cell += '|';
        ++i;
      } else if (line[i] == '|') {
        const size_t first = cell.find_first_not_of(' '), last = cell.find_last_not_of(' ');
        cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    rows.push_back(cells);
  }
  EXPECT_FALSE(rows.empty()) << "no table under '" << header << "'";
  return rows;
}

TEST(Docs, ParametersMdIsWhatHdrtmParametersPrints) {
  const auto printed = test::run(test::quote(test::hdrtm_path()) + " parameters");
  ASSERT_EQ(printed.exit_code, 0) << printed.output;
  const std::string text = doc("parameters.md");
  const std::string begin = "<!-- hdrtm parameters: begin -->\n",
                    end = "<!-- hdrtm parameters: end -->";
  const size_t from = text.find(begin), to = text.find(end);
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(text.substr(from + begin.size(), to - from - begin.size()), printed.output)
      << "run: scripts/update-parameters-doc";
}

// The example config file that ships is what `hdrtm parameters --config` prints, and the shim
// reads it whole without a warning once its keys are uncommented.
TEST(Docs, ExampleConfigIsTheTablesAndParsesClean) {
  const auto printed = test::run(test::quote(test::hdrtm_path()) + " parameters --config");
  ASSERT_EQ(printed.exit_code, 0) << printed.output;
  const std::string text = doc("hdrshim.conf");
  EXPECT_EQ(text, printed.output) << "run: scripts/update-parameters-doc";
  std::string uncommented;
  size_t keys = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.size() > 1 && line[0] == '#' && line[1] != ' ' && line.back() != '=') {
      uncommented += line.substr(1) + "\n";
      ++keys;
    }
  }
  hdrshim::Environment into;
  std::vector<std::string> warnings;
  hdrshim::read_config_text(uncommented, "hdrshim.conf", false, into, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(into.size(), keys);
  size_t shim_rows = tonemap::operator_settings().size();
  for (const Parameter& p : tonemap::parameters()) shim_rows += !p.variable.empty();
  EXPECT_GE(keys + 3, shim_rows) << "every key, but those unset by default";
}

const tonemap::OperatorSetting* operator_setting(const std::string& variable) {
  for (const tonemap::OperatorSetting& s : tonemap::operator_settings()) {
    if (s.variable == variable) return &s;
  }
  return nullptr;
}

TEST(Docs, ShimTableHasEveryVariableWithItsOptionDefaultAndRange) {
  std::map<std::string, const Parameter*> by_variable;
  for (const Parameter& p : tonemap::parameters()) {
    if (!p.variable.empty()) by_variable[std::string(p.variable)] = &p;
  }
  std::set<std::string> listed;
  for (const auto& cells : table_rows(doc("shim.md"), "| variable | option | default | range |")) {
    ASSERT_GE(cells.size(), 5u);
    const std::string variable = without_backticks(cells[0]);
    listed.insert(variable);
    if (variable == "HDRSHIM_IMPL") continue;  // read by the libc-only front, in C
    // Where settings come from (config_files.hpp), not settings of the table.
    if (variable == "HDRSHIM_CONFIG" || variable == "HDRSHIM_CONFIG_FILE") continue;
    if (const tonemap::OperatorSetting* s = operator_setting(variable)) {  // HDRSHIM_DRAGO03_BIAS
      EXPECT_EQ(without_backticks(cells[1]), s->option) << variable;
      EXPECT_EQ(without_backticks(cells[2]), tonemap::default_text(*s)) << variable;
      EXPECT_EQ(without_backticks(cells[3]), tonemap::range_text(*s)) << variable;
      continue;
    }
    ASSERT_TRUE(by_variable.count(variable)) << variable << " is not in the parameter table";
    const Parameter& p = *by_variable[variable];
    EXPECT_EQ(without_backticks(cells[1]), p.launcher.empty() ? "—" : std::string(p.launcher))
        << variable;
    EXPECT_EQ(without_backticks(cells[2]), p.default_text) << variable;
    EXPECT_EQ(without_backticks(cells[3]), tonemap::range_text(p)) << variable;
  }
  for (const auto& [variable, p] : by_variable) EXPECT_TRUE(listed.count(variable)) << variable;
  for (const tonemap::OperatorSetting& s : tonemap::operator_settings())
    EXPECT_TRUE(listed.count(s.variable)) << s.variable;
}

// The option a cell names: "`--key A`" is --key, "`-o, --output OUT`" is -o.
std::string option_of(const std::string& cell) {
  const std::string text = without_backticks(cell);
  return text.substr(0, text.find_first_of(" ,"));
}

TEST(Docs, HdrtmMapTableHasEveryOptionWithItsDefaultAndRange) {
  std::map<std::string, std::vector<std::string>> documented;
  for (const auto& cells : table_rows(doc("hdrtm.md"), "| option | default | range | meaning |"))
    documented[option_of(cells[0])] = cells;
  for (const Parameter& p : tonemap::parameters()) {
    if (p.hdrtm.empty()) continue;
    ASSERT_TRUE(documented.count(std::string(p.hdrtm))) << p.hdrtm << " is not in docs/hdrtm.md";
    const auto& cells = documented[std::string(p.hdrtm)];
    EXPECT_EQ(without_backticks(cells[1]), tonemap::hdrtm_default(p)) << p.hdrtm;
    EXPECT_EQ(without_backticks(cells[2]), tonemap::range_text(p)) << p.hdrtm;
  }
}

TEST(Docs, OperatorTableHasEveryOperatorParameter) {
  std::set<std::string> listed;
  for (const auto& cells :
       table_rows(doc("operator.md"), "| parameter | `hdrtm map` flag | default | range |")) {
    const std::string flag = without_backticks(cells[1]);
    const Parameter* row = nullptr;
    for (const Parameter& p : tonemap::parameters()) {
      if (p.hdrtm == flag) row = &p;
    }
    ASSERT_NE(row, nullptr) << flag << " is not in the parameter table";
    listed.insert(flag);
    EXPECT_EQ(without_backticks(cells[2]), tonemap::hdrtm_default(*row)) << flag;
    EXPECT_EQ(without_backticks(cells[3]), tonemap::range_text(*row)) << flag;
  }
  // Every parameter of the operator: all of hdrtm's but the GPU's storage and blur choices.
  for (const Parameter& p : tonemap::parameters()) {
    if (p.hdrtm.empty() || p.id == tonemap::ParameterId::Precision ||
        p.id == tonemap::ParameterId::Blur)
      continue;
    EXPECT_TRUE(listed.count(std::string(p.hdrtm))) << p.hdrtm;
  }
}

// The setters the table names are those tm.h declares.
TEST(Docs, TmSettersAreTheTablesSetters) {
  const std::string header = test::read_text(TM_HEADER);
  std::set<std::string> declared, named;
  const std::regex setter(R"(TMstatus (tmSet\w+)\()");
  for (std::sregex_iterator it(header.begin(), header.end(), setter), end; it != end; ++it)
    declared.insert((*it)[1]);
  for (const Parameter& p : tonemap::parameters()) {
    if (!p.setter.empty()) named.insert(std::string(p.setter));
  }
  named.insert("tmSetOperatorParameter");  // the operators' own parameters, by key
  EXPECT_EQ(declared, named);
}

}  // namespace
