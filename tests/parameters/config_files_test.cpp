// The shim's config files (interpose/impl/config_files.cpp): where they are looked for, the
// lines they hold, what a bad line says, and their precedence: hdrshim.conf < the program's
// own file < HDRSHIM_CONFIG_FILE < HDRSHIM_CONFIG < the variables. Files in a temporary
// folder, no process environment.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config_files.hpp"
#include "settings.hpp"
#include "test_support.hpp"

namespace {

using hdrshim::Environment;

void write(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
}

TEST(ConfigFiles, LookedForUnderXdgConfigHomeOrHome) {
  EXPECT_EQ(hdrshim::config_paths({{"XDG_CONFIG_HOME", "/x"}, {"HOME", "/h"}}, "quake3"),
            (std::vector<std::string>{"/x/hdrshim/hdrshim.conf", "/x/hdrshim/quake3.conf"}));
  EXPECT_EQ(hdrshim::config_paths({{"HOME", "/h"}, {"HDRSHIM_CONFIG_FILE", "/c/my.conf"}}, "g"),
            (std::vector<std::string>{"/h/.config/hdrshim/hdrshim.conf",
                                      "/h/.config/hdrshim/g.conf", "/c/my.conf"}));
  // A relative XDG_CONFIG_HOME is invalid (the XDG spec): HOME's folder instead.
  EXPECT_EQ(hdrshim::config_paths({{"XDG_CONFIG_HOME", "rel"}, {"HOME", "/h"}}, ""),
            (std::vector<std::string>{"/h/.config/hdrshim/hdrshim.conf"}));
}

TEST(ConfigFiles, LinesCommentsAndBadLinesWithTheirNumbers) {
  Environment into;
  std::vector<std::string> warnings;
  hdrshim::read_config_text(
      "# a comment\n\n  key = 0.3  \nzones=auto\nzones=9\nkey=0.2\ncolour=1\ndelta=1e-4\n"
      "no equals sign\nexclude=steam,steamwebhelper\r\n",
      "/c/h.conf", false, into, warnings);
  EXPECT_EQ(into, (Environment{{"HDRSHIM_KEY", "0.2"},
                               {"HDRSHIM_ZONES", "auto"},
                               {"HDRSHIM_EXCLUDE", "steam,steamwebhelper"}}));
  ASSERT_EQ(warnings.size(), 4u);
  EXPECT_EQ(warnings[0],
            "/c/h.conf:5: zones='9' is invalid (out of range; expected 0..8 or "
            "auto); ignored");
  EXPECT_EQ(warnings[1].rfind("/c/h.conf:7: unknown key 'colour'", 0), 0u) << warnings[1];
  EXPECT_EQ(warnings[2], "/c/h.conf:8: delta is hdrtm's alone, not a setting of the shim; ignored");
  EXPECT_EQ(warnings[3], "/c/h.conf:9: expected key=value, found 'no equals sign'");
}

// The operators' own parameters by their names (drago03_bias), checked as their variables are.
TEST(ConfigFiles, OperatorParametersByTheirNames) {
  Environment into;
  std::vector<std::string> warnings;
  hdrshim::read_config_text(
      "operator=drago03\ndrago03_bias=0.7\nsamples=4096\nward97_bins=2.5\ndrago03-bias=0.6\n",
      "/c/h.conf", false, into, warnings);
  EXPECT_EQ(into, (Environment{{"HDRSHIM_OPERATOR", "drago03"},
                               {"HDRSHIM_DRAGO03_BIAS", "0.7"},
                               {"HDRSHIM_SAMPLES", "4096"}}));
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0],
            "/c/h.conf:4: ward97_bins='2.5' is invalid (not an integer; expected an integer in "
            "[2, 100000]); ignored");
  EXPECT_EQ(warnings[1].rfind("/c/h.conf:5: unknown key 'drago03-bias'", 0), 0u) << warnings[1];
  const hdrshim::Settings s = hdrshim::parse_settings(into, warnings);
  EXPECT_EQ(s.operator_name, "drago03");
  EXPECT_EQ(s.operator_values.at("drago03-bias"), 0.7);
  EXPECT_EQ(s.sampling.samples, 4096);
}

TEST(ConfigFiles, OneLineKeepsListsWhole) {
  Environment into;
  std::vector<std::string> warnings;
  hdrshim::read_config_text("zones=8,capture_frames=0,5,10-20,key=0.12,,exclude=a,b",
                            "HDRSHIM_CONFIG", true, into, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  EXPECT_EQ(into, (Environment{{"HDRSHIM_ZONES", "8"},
                               {"HDRSHIM_CAPTURE_FRAMES", "0,5,10-20"},
                               {"HDRSHIM_KEY", "0.12"},
                               {"HDRSHIM_EXCLUDE", "a,b"}}));
}

TEST(ConfigFiles, EachSourceOverTheOnesBeforeAndTheVariablesOverAll) {
  test::TempDir dir;
  const std::string home = dir.file("config");
  write(home + "/hdrshim/hdrshim.conf", "key=0.1\nzones=2\nsaturation=0.5\ndither=0\n");
  write(home + "/hdrshim/game.conf", "key=0.2\nzones=4\n");
  write(dir.file("run.conf"), "zones=6\n");
  Environment variables{{"XDG_CONFIG_HOME", home},
                        {"HDRSHIM_CONFIG_FILE", dir.file("run.conf")},
                        {"HDRSHIM_CONFIG", "saturation=0.7"},
                        {"HDRSHIM_DITHER", "1"}};
  std::vector<std::string> warnings;
  const hdrshim::Settings s =
      hdrshim::parse_settings(hdrshim::with_config(variables, "game", warnings), warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(s.params.key, 0.2);         // the program's file over hdrshim.conf
  EXPECT_EQ(s.params.zones, 6);         // HDRSHIM_CONFIG_FILE over the program's file
  EXPECT_EQ(s.params.saturation, 0.7);  // HDRSHIM_CONFIG over the files
  EXPECT_TRUE(s.dither);                // the variable over everything
  // Another program reads hdrshim.conf alone.
  const hdrshim::Settings other = hdrshim::parse_settings(
      hdrshim::with_config({{"XDG_CONFIG_HOME", home}}, "other", warnings), warnings);
  EXPECT_EQ(other.params.key, 0.1);
  EXPECT_EQ(other.params.zones, 2);
  // A named file that cannot be read says so; the others still apply.
  variables["HDRSHIM_CONFIG_FILE"] = dir.file("missing.conf");
  warnings.clear();
  const hdrshim::Settings missing =
      hdrshim::parse_settings(hdrshim::with_config(variables, "game", warnings), warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "HDRSHIM_CONFIG_FILE: cannot read " + dir.file("missing.conf"));
  EXPECT_EQ(missing.params.zones, 4);
}

}  // namespace
