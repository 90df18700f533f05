// One value, three front ends: for every row of the parameter table, the launcher's option,
// hdrtm's option and the shim's variable accept the same values and refuse the same ones
// with the same message (the table's), the options with exit status 2.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "settings.hpp"
#include "test_support.hpp"
#include "tonemap/parameters.hpp"

namespace {

using tonemap::Parameter;
using Type = tonemap::ParameterType;

// Values a user might try that the row must refuse.
std::vector<std::string> bad_values(const Parameter& p) {
  switch (p.type) {
    case Type::Number:
    case Type::Seconds: {
      std::vector<std::string> v = {"", " 1", "1 ", "nan", "1e999", "0x10", "abc", "-1", "1,5"};
      if (!(std::isinf(p.bounds.hi) && !p.bounds.hi_open)) v.push_back("inf");
      if (std::isfinite(p.bounds.hi)) v.push_back(tonemap::shortest(p.bounds.hi * 1.5));
      return v;
    }
    case Type::Integer:
      return {"",
              " 300",
              "300.0",
              "1e3",
              "abc",
              tonemap::shortest(p.bounds.lo - 1),
              tonemap::shortest(p.bounds.hi + 1),
              "99999999999999999999"};
    case Type::Zones:
      return {"", " 3", "3.0", "9", "-1", "99999999999999999999", "AUTO"};
    case Type::White:
      return {"", "0", "-inf", "1e999", "Max", "nan"};
    case Type::Word:
      return {"", "x", " " + std::string(p.words.substr(0, p.words.find(' ')))};
    case Type::WordList:
      return {"", "finish,", "x", "finish, flush"};
    case Type::Switch:
      return {"", "2", " 1"};
    case Type::Text:
      return {""};
    case Type::NameList:
      return {"", ",", "a, b"};
    case Type::Frames:
      return {"", "garbage", "5-2", "99999999999999999999", "1,", " 3"};
    case Type::Size:
      return {"", "64", "70000x1", " 64x64"};
    case Type::Log:
      return {"", "loud", "warn:"};
  }
  return {};
}

// A value the row accepts.
std::string good_value(const Parameter& p) {
  switch (p.type) {
    case Type::Number:
    case Type::Seconds:
      return std::isfinite(p.bounds.hi) ? tonemap::shortest(p.bounds.hi / 2)
                                        : tonemap::shortest(p.bounds.lo + 0.25);
    case Type::Integer:
      return tonemap::shortest(p.bounds.hi);
    case Type::Zones:
      return "auto";
    case Type::White:
      return "max";
    case Type::Word:
    case Type::WordList:
      return std::string(p.words.substr(p.words.rfind(' ') + 1));
    case Type::Switch:
      return "0";
    case Type::Text:
      return "x y";
    case Type::NameList:
      return "a,b c";
    case Type::Frames:
      return "0,5-";
    case Type::Size:
      return "64x48";
    case Type::Log:
      return "info";
  }
  return {};
}

std::string launcher(const std::string& option, const std::string& value,
                     const std::string& variable) {
  return test::quote(LAUNCHER_PATH) + " " + option + " " + test::quote(value) +
         " -- sh -c 'printf %s \"$" + variable + "\"'";
}

std::string hdrtm_map(const std::string& option, const std::string& value) {
  return test::quote(test::hdrtm_path()) + " map /nonexistent/in.exr -o /nonexistent/out.png " +
         option + " " + test::quote(value);
}

TEST(FrontEnds, RefuseTheSameValuesWithTheSameMessage) {
  for (const Parameter& p : tonemap::parameters()) {
    for (const std::string& value : bad_values(p)) {
      const auto message = tonemap::check(p.id, value);
      ASSERT_TRUE(message) << p.name << " accepts " << tonemap::quoted(value);
      const std::string refusal = tonemap::quoted(value) + " is invalid (" + *message + ")";
      if (!p.launcher.empty() && p.launcher_flag_value.empty()) {
        const auto r = test::run(launcher(std::string(p.launcher), value, "HDRSHIM"));
        EXPECT_EQ(r.exit_code, 2) << p.launcher << " " << value << ": " << r.output;
        EXPECT_NE(r.output.find(std::string(p.launcher) + ": " + refusal), std::string::npos)
            << r.output;
      }
      if (!p.hdrtm.empty()) {
        const auto r = test::run(hdrtm_map(std::string(p.hdrtm), value));
        EXPECT_EQ(r.exit_code, 2) << p.hdrtm << " " << value << ": " << r.output;
        EXPECT_NE(r.output.find(std::string(p.hdrtm) + ": " + refusal), std::string::npos)
            << r.output;
      }
      if (!p.variable.empty()) {
        std::vector<std::string> warnings;
        hdrshim::parse_settings({{std::string(p.variable), value}}, warnings);
        ASSERT_EQ(warnings.size(), 1u) << p.variable << "=" << value;
        EXPECT_EQ(warnings[0].rfind(std::string(p.variable) + "=" + refusal, 0), 0u) << warnings[0];
      }
    }
  }
}

TEST(FrontEnds, AcceptTheSameValues) {
  for (const Parameter& p : tonemap::parameters()) {
    const std::string value = good_value(p);
    EXPECT_FALSE(tonemap::check(p.id, value)) << p.name << " " << value;
    if (!p.launcher.empty() && p.launcher_flag_value.empty()) {
      const auto r = test::run(launcher(std::string(p.launcher), value, std::string(p.variable)));
      EXPECT_EQ(r.exit_code, 0) << p.launcher << " " << value << ": " << r.output;
      EXPECT_EQ(r.output, value) << p.launcher;  // passed on as given
    }
    if (!p.hdrtm.empty()) {
      const auto r = test::run(hdrtm_map(std::string(p.hdrtm), value));
      EXPECT_EQ(r.exit_code, 1) << p.hdrtm << " " << value << ": " << r.output;
      EXPECT_NE(r.output.find("/nonexistent/in.exr: cannot open"), std::string::npos) << r.output;
    }
    if (!p.variable.empty()) {
      std::vector<std::string> warnings;
      hdrshim::parse_settings({{std::string(p.variable), value}}, warnings);
      EXPECT_TRUE(warnings.empty()) << p.variable << "=" << value << ": " << warnings[0];
    }
  }
}

// The operators' own parameters (made from operators::operator_list(), not the table): the
// launcher's option, hdrtm's and the variable refuse the same values with the same message.
TEST(FrontEnds, OperatorParametersRefuseTheSameValuesWithTheSameMessage) {
  for (const tonemap::OperatorSetting& s : tonemap::operator_settings()) {
    const tonemap::Bounds& b = s.parameter->bounds;
    for (const std::string& value :
         {std::string(""), std::string("nan"), std::string(" 1"), tonemap::shortest(b.hi * 2 + 1),
          tonemap::shortest(b.lo - 1)}) {
      std::string message;
      try {
        tonemap::parse_operator_value(s, value);
        ADD_FAILURE() << s.name << " accepts " << value;
        continue;
      } catch (const tonemap::ParameterError& e) {
        message = e.what();
      }
      const std::string refusal = tonemap::quoted(value) + " is invalid (" + message + ")";
      const auto r = test::run(launcher(s.option, value, "HDRSHIM"));
      EXPECT_EQ(r.exit_code, 2) << s.option << " " << value << ": " << r.output;
      EXPECT_NE(r.output.find(s.option + ": " + refusal), std::string::npos) << r.output;
      const auto h = test::run(hdrtm_map(s.option, value));
      EXPECT_EQ(h.exit_code, 2) << s.option << " " << value << ": " << h.output;
      EXPECT_NE(h.output.find(s.option + ": " + refusal), std::string::npos) << h.output;
      std::vector<std::string> warnings;
      hdrshim::parse_settings({{s.variable, value}}, warnings);
      ASSERT_EQ(warnings.size(), 1u) << s.variable << "=" << value;
      EXPECT_EQ(warnings[0].rfind(s.variable + "=" + refusal, 0), 0u) << warnings[0];
    }
    const std::string good = tonemap::shortest(b.hi);
    const auto r = test::run(launcher(s.option, good, s.variable));
    EXPECT_EQ(r.exit_code, 0) << s.option << " " << good << ": " << r.output;
    EXPECT_EQ(r.output, good) << s.option;
  }
}

TEST(FrontEnds, LauncherFlagsSetTheirValue) {
  for (const Parameter& p : tonemap::parameters()) {
    if (p.launcher_flag_value.empty()) continue;
    const auto r = test::run(test::quote(LAUNCHER_PATH) + " " + std::string(p.launcher) +
                             " -- sh -c 'printf %s \"$" + std::string(p.variable) + "\"'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output, p.launcher_flag_value);
    EXPECT_FALSE(tonemap::check(p.id, p.launcher_flag_value));
  }
}

}  // namespace
