// libhdrshim.so end to end: real programs run under the shim, checked from the outside.
#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "fixed_function_lighting.hpp"
#include "hooks.h"
#include "shim_test_support.hpp"
#include "test_support.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/expand.hpp"
#include "tonemap/gamma_ramp.hpp"
#include "tonemap/io.hpp"
#include "tonemap/pipeline.hpp"

namespace {

using namespace shim_test;

// --- Exports and linkage ------------------------------------------------------------------

// The dynamic symbols `library` defines.
std::set<std::string> exports_of(const std::string& library) {
  const auto nm = test::run("nm -D --defined-only " + test::quote(library));
  EXPECT_EQ(nm.exit_code, 0) << nm.output;
  std::set<std::string> exported;
  std::istringstream lines(nm.output);
  for (std::string line; std::getline(lines, line);) {
    const std::string name = line.substr(line.find_last_of(' ') + 1);
    if (!name.empty()) exported.insert(name);
  }
  return exported;
}

void expect_exports_only_the_interposed_names(const std::string& shim) {
  std::set<std::string> expected = {"dlsym"};
#define NAME(ret, name, params, args) expected.insert(#name);
#define NAME_VOID(name, params, args) expected.insert(#name);
  HDRSHIM_HOOKS(NAME, NAME_VOID)
  EXPECT_EQ(exports_of(shim), expected) << shim;
}

// libhdrshim_impl.so, beside the front library: its entry point and nothing else (no weak
// std:: template instances another library could bind to).
void expect_implementation_exports_its_entry_alone(const std::string& shim) {
  const std::string impl =
      std::filesystem::path(shim).replace_filename("libhdrshim_impl.so").string();
  EXPECT_EQ(exports_of(impl), std::set<std::string>{HDRSHIM_IMPL_ENTRY}) << impl;
  // What it loads into the program's process: GL, OpenEXR and PNG for captures, no libtiff
  // (hdrtm's read-only format, tonemap_files) and no other image library.
  const auto readelf = test::run("readelf -d " + test::quote(impl) + " | grep NEEDED");
  EXPECT_EQ(readelf.output.find("libtiff"), std::string::npos) << readelf.output;
  EXPECT_NE(readelf.output.find("libOpenEXR"), std::string::npos) << readelf.output;
}

void expect_depends_on_libc_alone(const std::string& shim) {
  const auto readelf = test::run("readelf -d " + test::quote(shim) + " | grep NEEDED");
  EXPECT_NE(readelf.output.find("libc.so.6"), std::string::npos) << readelf.output;
  std::istringstream lines(readelf.output);
  int needed = 0;
  for (std::string line; std::getline(lines, line);) ++needed;
  EXPECT_EQ(needed, 1) << readelf.output;
}

TEST(Shim, ExportsOnlyTheInterposedNames) {
  expect_exports_only_the_interposed_names(SHIM_PATH);
}

TEST(Shim, DependsOnLibcAlone) {
  expect_depends_on_libc_alone(SHIM_PATH);
}

TEST(Shim, ImplementationExportsItsEntryPointAlone) {
  expect_implementation_exports_its_entry_alone(SHIM_PATH);
}

// --- OSMesa ---------------------------------------------------------------------------------

class Osmesa : public ::testing::Test {
 protected:
  test::TempDir dir;
  std::string scene(const std::string& out, int frames = 3, const std::string& mode = "single") {
    return program("osmesa_scene") + " " + test::quote(dir.file(out)) + " " +
           std::to_string(frames) + " " + mode;
  }
};

TEST_F(Osmesa, OutputIsTheReferenceOfWhatWasDrawn) {
  const auto r =
      run_with(with(kExact, {{"HDRSHIM_CAPTURE_DIR", dir.file("capture")}}), scene("shim.ppm"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The captured input is what the program drew (fp16 storage: 2^-11 relative).
  const tonemap::Image input = tonemap::read_image(dir.file("capture/ctx0-frame000002-input.exr"));
  ASSERT_EQ(input.width, 64);
  const int y = 40;  // bands in the lower half; image rows run top-down
  for (int b = 0; b < 6; ++b) {
    const double v = std::pow(10.0, b - 3);
    EXPECT_NEAR(input.at(b * 10 + 5, y, 0), v, v * 1e-3) << "band " << b;
    EXPECT_NEAR(input.at(b * 10 + 5, y, 2), 0.6 * v, v * 1e-3) << "band " << b;
  }
  EXPECT_NEAR(input.at(6, 48 - 24 - 4 - 2, 0), 1000.0, 1.0);
  expect_capture_matches_reference(dir.file("capture"), 2);
  // The program's own buffer holds exactly what was captured as the output.
  EXPECT_EQ(max_difference(read_ppm(dir.file("shim.ppm")),
                           read_image8(dir.file("capture/ctx0-frame000002-output.png"))),
            0);
}

// HDRSHIM_INPUT_SCALE: the frame is tone-mapped as the reference maps it with every value
// scaled, and the statistics are in the scaled units. At 1e-3 the darkest bands (1e-6 after
// scaling) fall below the log-average's guard delta, so the picture does change.
TEST_F(Osmesa, InputScaleIsTheReferenceOfTheScaledFrame) {
  const double scale = 1e-3;
  const auto r = run_with(
      with(kExact, {{"HDRSHIM_CAPTURE_DIR", dir.file("capture")}, {"HDRSHIM_INPUT_SCALE", "1e-3"}}),
      scene("shim.ppm"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string base = dir.file("capture/ctx0-frame000002");
  const tonemap::Image input = tonemap::read_image(base + "-input.exr");
  const auto statistics = nlohmann::json::parse(test::read_text(base + "-stats.json"));
  ASSERT_EQ(statistics.at("input"), "linear");
  tonemap::Image scaled = input;
  for (float& v : scaled.data) v = static_cast<float>(v * scale);
  const Rgb8 output = read_image8(base + "-output.png");
  EXPECT_LE(max_difference(reference_of(scaled), output), 1);
  EXPECT_GE(max_difference(reference_of(input), output), 3) << "the scale changed nothing";
  const double log_average =
      tonemap::log_average(tonemap::luminance(scaled), tonemap::ToneMapParams{}.delta);
  EXPECT_NEAR(statistics.at("log_average").get<double>(), log_average, log_average * 1e-3);
}

// Config files (docs/shim.md, "Config files"): hdrshim.conf < the program's own file < the
// variables, a bad line reported with its file and line while the rest applies.
TEST_F(Osmesa, ConfigFilesInTheirOrderUnderTheVariables) {
  const std::string home = dir.file("config");
  std::filesystem::create_directories(home + "/hdrshim");
  std::ofstream(home + "/hdrshim/hdrshim.conf") << "zones=2\nkey=abc\n";
  const auto zones_of = [&](const Env& env) {
    const auto r =
        run_with(with(env, {{"XDG_CONFIG_HOME", home}, {"HDRSHIM_STATS", dir.file("stats.jsonl")}}),
                 scene("out.ppm", 1));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(home + "/hdrshim/hdrshim.conf:2: key='abc' is invalid"),
              std::string::npos)
        << r.output;
    const auto line = nlohmann::json::parse(lines_of(dir.file("stats.jsonl")).back());
    std::filesystem::remove(dir.file("stats.jsonl"));
    return line.at("zones").get<int>();
  };
  EXPECT_EQ(zones_of({}), 2);
  std::ofstream(home + "/hdrshim/osmesa_scene.conf") << "zones=4\n";
  EXPECT_EQ(zones_of({}), 4);
  EXPECT_EQ(zones_of({{"HDRSHIM_CONFIG", "zones=5"}}), 5);
  EXPECT_EQ(zones_of({{"HDRSHIM_CONFIG", "zones=5"}, {"HDRSHIM_ZONES", "6"}}), 6);
  // At HDRSHIM_LOG=info the shim names the files it looks for, and which it read, so that a
  // player can find where a game's own goes.
  const auto r =
      run_with(with({}, {{"XDG_CONFIG_HOME", home}, {"HDRSHIM_LOG", "info"}}), scene("out.ppm", 1));
  EXPECT_NE(
      r.output.find("config files, each over the one before: " + home +
                    "/hdrshim/hdrshim.conf (read) " + home + "/hdrshim/osmesa_scene.conf (read)"),
      std::string::npos)
      << r.output;
}

// Live reload: the file is rewritten (by renaming a new one over it, as editors do) while the
// program runs; within a few frames the frames are tone-mapped with the new zones, each as
// the reference maps it, and they stay so.
TEST_F(Osmesa, EditingTheConfigFileChangesTheRunningProgram) {
  const std::string conf = dir.file("live.conf"), stats = dir.file("stats.jsonl");
  std::ofstream(conf) << "zones=0\n";
  const std::string script =
      "env HDRSHIM_CONFIG_FILE=" + test::quote(conf) + " HDRSHIM_STATS=" + test::quote(stats) +
      " HDRSHIM_DITHER=0 HDRSHIM_DT=0.016 HDRSHIM_CAPTURE_FRAMES=0,299 HDRSHIM_CAPTURE_DIR=" +
      test::quote(dir.file("capture")) + " LD_PRELOAD=" + test::quote(SHIM_PATH) + " " +
      scene("out.ppm", 300) + " & pid=$!; " + shell_wait_for_lines(stats) +
      "lines 5; echo zones=2 > " + test::quote(conf + ".new") + " && mv " +
      test::quote(conf + ".new") + " " + test::quote(conf) + "; wait $pid";
  const auto r = test::run("sh -c " + test::quote(script));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> lines = lines_of(stats);
  ASSERT_EQ(lines.size(), 300u);
  int changes = 0, previous = 0;
  for (const std::string& line : lines) {
    const int zones = nlohmann::json::parse(line).at("zones").get<int>();
    changes += zones != previous;
    previous = zones;
  }
  EXPECT_EQ(changes, 1) << "zones went from 0 to 2 once, and stayed";
  EXPECT_EQ(previous, 2);
  expect_capture_matches_reference(dir.file("capture"), 0, 0);
  expect_capture_matches_reference(dir.file("capture"), 299, 2);
}

TEST_F(Osmesa, DisabledIsPassThroughAndEnabledDiffers) {
  ASSERT_EQ(run_with({}, scene("plain.ppm"), false).exit_code, 0);
  const auto off = run_with({{"HDRSHIM", "0"}}, scene("off.ppm"));
  ASSERT_EQ(off.exit_code, 0) << off.output;
  ASSERT_EQ(run_with(kExact, scene("on.ppm")).exit_code, 0);
  const Rgb8 plain = read_ppm(dir.file("plain.ppm"));
  EXPECT_EQ(max_difference(plain, read_ppm(dir.file("off.ppm"))), 0);
  EXPECT_GT(max_difference(plain, read_ppm(dir.file("on.ppm"))), 100);
}

// What the program reads from its own buffer after glFinish is the tone-mapped frame, with or
// without statistics and captures (their stage timing once hid that the buffer stayed black
// without them: Mesa copies the private context's frame into the program's memory only while
// its window-system buffer is bound for drawing), and its capture.
TEST_F(Osmesa, TheProgramsBufferHoldsTheToneMappedFrameWithoutStatistics) {
  ASSERT_EQ(run_with(kExact, scene("bare.ppm")).exit_code, 0);
  ASSERT_EQ(run_with(with(kExact, {{"HDRSHIM_STATS", dir.file("stats.jsonl")},
                                   {"HDRSHIM_CAPTURE_DIR", dir.file("capture")}}),
                     scene("observed.ppm"))
                .exit_code,
            0);
  const Rgb8 bare = read_ppm(dir.file("bare.ppm")), observed = read_ppm(dir.file("observed.ppm"));
  EXPECT_EQ(max_difference(bare, observed), 0);
  EXPECT_GT(*std::max_element(bare.data.begin(), bare.data.end()), 100) << "not black";
}

TEST_F(Osmesa, TwoThreadsAndRecreatedContextsGiveTheSameFrames) {
  ASSERT_EQ(run_with(kExact, scene("single.ppm")).exit_code, 0);
  const auto threads = run_with(kExact, scene("threads.ppm", 3, "threads"));
  ASSERT_EQ(threads.exit_code, 0) << threads.output;
  const auto cycles = run_with(kExact, scene("cycles.ppm", 3, "cycles"));
  ASSERT_EQ(cycles.exit_code, 0) << cycles.output;
  const Rgb8 single = read_ppm(dir.file("single.ppm"));
  EXPECT_EQ(max_difference(single, read_ppm(dir.file("threads.ppm"))), 0);
  EXPECT_EQ(max_difference(single, read_ppm(dir.file("threads.ppm.1"))), 0);
  EXPECT_EQ(max_difference(single, read_ppm(dir.file("cycles.ppm"))), 0);
}

TEST_F(Osmesa, LocalOperatorMatchesTheReference) {
  const auto r = run_with(with(kExact, {{"HDRSHIM_ZONES", "8"},
                                        {"HDRSHIM_PRECISION", "fp32"},
                                        {"HDRSHIM_CAPTURE_DIR", dir.file("capture")}}),
                          scene("local.ppm"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_capture_matches_reference(dir.file("capture"), 2, 8);
}

// zones = auto under the shim: the frame matches the 8-zone reference to one code, and the
// statistics say how many scales ran.
TEST_F(Osmesa, AutoZonesMatchTheReferenceAndReportTheirWork) {
  const auto r = run_with(with(kExact, {{"HDRSHIM_ZONES", "auto"},
                                        {"HDRSHIM_PRECISION", "fp32"},
                                        {"HDRSHIM_STATS", dir.file("stats.jsonl")},
                                        {"HDRSHIM_CAPTURE_DIR", dir.file("capture")}}),
                          scene("auto.ppm", 3));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_capture_matches_reference(dir.file("capture"), 2, 8);
  const auto lines = lines_of(dir.file("stats.jsonl"));
  ASSERT_EQ(lines.size(), 3u);
  const auto last = nlohmann::json::parse(lines.back());
  EXPECT_EQ(last["zones"], "auto");
  EXPECT_GE(last["zones_run"].get<int>(), 1);  // the bands' edges need the local operator
  EXPECT_GT(last["passes"].get<int>(), 8);
  const auto bad =
      run_with(with(kExact, {{"HDRSHIM_ZONES", "automatic"}, {"HDRSHIM_ZONE_TOLERANCE", "2"}}),
               scene("bad.ppm"));
  ASSERT_EQ(bad.exit_code, 0) << bad.output;
  EXPECT_NE(bad.output.find("HDRSHIM_ZONES='automatic'"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("HDRSHIM_ZONE_TOLERANCE='2'"), std::string::npos) << bad.output;
}

TEST_F(Osmesa, StatisticsLinesDescribeEveryFrame) {
  const auto r =
      run_with(with(kExact, {{"HDRSHIM_STATS", dir.file("stats.jsonl")}}), scene("s.ppm", 4));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = lines_of(dir.file("stats.jsonl"));
  ASSERT_EQ(lines.size(), 4u);
  const auto last = nlohmann::json::parse(lines.back());
  EXPECT_EQ(last["frame"], 3);
  EXPECT_EQ(last["api"], "osmesa");
  EXPECT_DOUBLE_EQ(last["dt"].get<double>(), 0.016);
  EXPECT_GT(last["log_average"].get<double>(), 0.0);  // a frame late, but there
  EXPECT_NEAR(last["adapted_luminance"].get<double>(), last["log_average"].get<double>(), 1e-6);
  EXPECT_TRUE(last["gpu_ms"].contains("display"));
}

// Each failure class forced: the program still renders (pass-through, its own buffer as
// without us) and exits 0, and the shim says why once.
TEST_F(Osmesa, EveryFailureFallsBackToPassThrough) {
  ASSERT_EQ(run_with({}, scene("plain.ppm"), false).exit_code, 0);
  const Rgb8 plain = read_ppm(dir.file("plain.ppm"));
  for (const std::string fault : {"private-context", "framebuffer", "pipeline", "present"}) {
    const auto r = run_with({{"HDRSHIM_FAULT", fault}}, scene(fault + ".ppm"));
    EXPECT_EQ(r.exit_code, 0) << fault << ": " << r.output;
    EXPECT_NE(r.output.find("runs without tone mapping"), std::string::npos) << r.output;
    EXPECT_EQ(max_difference(plain, read_ppm(dir.file(fault + ".ppm"))), 0) << fault;
  }
  const auto missing =
      run_with({{"HDRSHIM_IMPL", "/nonexistent/libhdrshim_impl.so"}}, scene("missing.ppm"));
  EXPECT_EQ(missing.exit_code, 0) << missing.output;
  EXPECT_NE(missing.output.find("cannot load"), std::string::npos) << missing.output;
  EXPECT_EQ(max_difference(plain, read_ppm(dir.file("missing.ppm"))), 0);
}

TEST_F(Osmesa, InvalidSettingsWarnOnceAndUseTheDefaults) {
  ASSERT_EQ(run_with(kExact, scene("default.ppm")).exit_code, 0);
  const auto r = run_with(with(kExact, {{"HDRSHIM_KEY", "abc"},
                                        {"HDRSHIM_ZONES", "12"},
                                        {"HDRSHIM_PRECISION", "fp8"},
                                        {"HDRSHIM_CAPTURE_FRAMES", "3-1"}}),
                          scene("invalid.ppm"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* expected :
       {"HDRSHIM_KEY='abc' is invalid", "using the default 0.18", "HDRSHIM_ZONES='12'",
        "HDRSHIM_PRECISION='fp8'", "HDRSHIM_CAPTURE_FRAMES='3-1'"})
    EXPECT_NE(r.output.find(expected), std::string::npos) << expected << " in " << r.output;
  EXPECT_EQ(max_difference(read_ppm(dir.file("default.ppm")), read_ppm(dir.file("invalid.ppm"))),
            0);
}

// Programs and drawables the user leaves alone: by name, and below a size.
TEST_F(Osmesa, ExcludedProgramsAndSmallDrawablesPassThrough) {
  ASSERT_EQ(run_with({}, scene("plain.ppm"), false).exit_code, 0);
  const Rgb8 plain = read_ppm(dir.file("plain.ppm"));
  const auto excluded = run_with({{"HDRSHIM_EXCLUDE", "launcher,osmesa_scene"}}, scene("x.ppm"));
  ASSERT_EQ(excluded.exit_code, 0) << excluded.output;
  EXPECT_EQ(max_difference(plain, read_ppm(dir.file("x.ppm"))), 0);
  const auto small = run_with({{"HDRSHIM_MIN_SIZE", "100x40"}}, scene("s.ppm"));  // 64x48
  ASSERT_EQ(small.exit_code, 0) << small.output;
  EXPECT_EQ(max_difference(plain, read_ppm(dir.file("s.ppm"))), 0);
  const auto large_enough = run_with(with(kExact, {{"HDRSHIM_MIN_SIZE", "64x48"}}), scene("l.ppm"));
  ASSERT_EQ(large_enough.exit_code, 0) << large_enough.output;
  EXPECT_GT(max_difference(plain, read_ppm(dir.file("l.ppm"))), 100);
}

TEST_F(Osmesa, CaptureFramesSelectsFrames) {
  const auto r = run_with(
      with(kExact, {{"HDRSHIM_CAPTURE_DIR", dir.file("c")}, {"HDRSHIM_CAPTURE_FRAMES", "1,3-"}}),
      scene("c.ppm", 5));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (int f = 0; f < 5; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "c/ctx0-frame%06d-output.png", f);
    EXPECT_EQ(std::ifstream(dir.file(name)).good(), f != 0 && f != 2) << name;
  }
}

// A typo in the frame set must not capture every frame (issue 12: 391 files in 5 s): the
// shim warns once and captures frame 0 alone.
TEST_F(Osmesa, BadCaptureFramesCaptureFrameZeroAlone) {
  for (const std::string frames : {"garbage", "5-2"}) {
    const std::string folder = "bad" + std::to_string(frames.size());
    const auto r = run_with(with(kExact, {{"HDRSHIM_CAPTURE_DIR", dir.file(folder)},
                                          {"HDRSHIM_CAPTURE_FRAMES", frames}}),
                            scene(folder + ".ppm", 4));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("HDRSHIM_CAPTURE_FRAMES='" + frames + "' is invalid"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("using 0 instead"), std::string::npos) << r.output;
    for (int f = 0; f < 4; ++f) {
      char name[64];
      std::snprintf(name, sizeof name, "/ctx0-frame%06d-output.png", f);
      EXPECT_EQ(std::ifstream(dir.file(folder) + name).good(), f == 0) << frames << name;
    }
  }
}

// --- Windows under Xvfb ---------------------------------------------------------------------

class Window : public ::testing::Test {
 protected:
  void SetUp() override {
    if (x_display().empty()) GTEST_SKIP() << "no Xvfb (the xvfb_start fixture did not run)";
  }
  test::TempDir dir;
  Env capture(const Env& more = {}) {
    return with(with(kExact, {{"HDRSHIM_CAPTURE_DIR", dir.file("capture")},
                              {"HDRSHIM_STATS", dir.file("stats.jsonl")}}),
                more);
  }
  void expect_resizes_followed(const std::string& resize);
};

TEST_F(Window, GlxFixedFunctionLegacyContext) {
  const auto r =
      run_with(capture({{"HDRSHIM_EXPECT_HDR", "1"}}), program("glx_scene") + " legacy 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_capture_matches_reference(dir.file("capture"), 3);
  EXPECT_EQ(lines_of(dir.file("stats.jsonl")).size(), 4u);
}

TEST_F(Window, GlxWindowDrawable) {
  const auto r =
      run_with(capture({{"HDRSHIM_EXPECT_HDR", "1"}}), program("glx_scene") + " glxwindow 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(lines_of(dir.file("stats.jsonl")).size(), 4u);
  expect_capture_matches_reference(dir.file("capture"), 3);
}

TEST_F(Window, GlxCore33Context) {
  const auto r = run_with(capture({{"HDRSHIM_EXPECT_HDR", "1"}}), program("glx_scene") + " core 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_capture_matches_reference(dir.file("capture"), 3);
}

// glx_scene resizing its window every 2 frames: each frame is tone-mapped at the window's size,
// equal to the reference, with the frame's clear kept. `resize`: 2 (the program sets its
// viewport before drawing) or -2 (after its clear, so only the clear can tell the size).
void Window::expect_resizes_followed(const std::string& resize) {
  // Instant adaptation: each frame is shown adapted to the frame before it.
  const auto r = run_with(capture({{"HDRSHIM_TAU_UP", "0"}, {"HDRSHIM_TAU_DOWN", "0"}}),
                          program("glx_scene") + " core 9 " + resize);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::set<int> widths;
  for (const auto& line : lines_of(dir.file("stats.jsonl")))
    widths.insert(nlohmann::json::parse(line)["width"].get<int>());
  EXPECT_EQ(widths, (std::set<int>{96, 128}));
  int compared = 0;
  for (int f = 0; f < 9; ++f) {
    const std::string base = capture_base(dir.file("capture"), f);
    const tonemap::Image input = tonemap::read_image(base + "-input.exr");
    const Rgb8 output = read_image8(base + "-output.png");
    if (input.width != output.width || input.height != output.height) continue;
    EXPECT_NEAR(input.at(input.width - 2, 1), 0.001f, 1e-5f) << "frame " << f << ": no clear";
    double key = 0;  // frame 0: adopted at once
    if (f > 0) {
      const tonemap::Image before =
          tonemap::read_image(capture_base(dir.file("capture"), f - 1) + "-input.exr");
      key = tonemap::log_average(tonemap::luminance(before), 1e-5);
    }
    EXPECT_LE(max_difference(reference_of(input, 0, key), output), 1) << "frame " << f;
    ++compared;
  }
  EXPECT_EQ(compared, 9) << "a frame drawn after a resize was not at the window's size";
}

TEST_F(Window, GlxResizeEveryFewFrames) {
  expect_resizes_followed("2");
}

TEST_F(Window, GlxResizeWithTheViewportSetAfterTheClear) {
  expect_resizes_followed("-2");
}

// HDRSHIM_WINDOW_TITLE: a window whose title (WM_NAME, or SDL's _NET_WM_NAME) matches is
// tone-mapped, another is left alone and says so once.
TEST_F(Window, WindowTitleFilter) {
  for (const auto& [command, pattern, frames] :
       std::vector<std::tuple<std::string, std::string, size_t>>{{"glx_scene core 3", "glx_*", 3},
                                                                 {"glx_scene core 3", "Splash*", 0},
                                                                 {"sdl_scene 3", "sdl_sc?ne", 3},
                                                                 {"sdl_scene 3", "glx_scene", 0}}) {
    test::TempDir each;
    const auto r = run_with({{"HDRSHIM_WINDOW_TITLE", pattern},
                             {"HDRSHIM_LOG", "info"},
                             {"HDRSHIM_STATS", each.file("stats.jsonl")}},
                            program(command));
    ASSERT_EQ(r.exit_code, 0) << command << ": " << r.output;
    EXPECT_EQ(lines_of(each.file("stats.jsonl")).size(), frames) << command << ", " << pattern;
    const std::string said =
        frames ? "matches HDRSHIM_WINDOW_TITLE" : "does not match HDRSHIM_WINDOW_TITLE: left alone";
    const size_t at = r.output.find(said);
    EXPECT_NE(at, std::string::npos) << r.output;
    EXPECT_EQ(r.output.find(said, at + 1), std::string::npos) << "said twice: " << r.output;
  }
}

TEST_F(Window, GlxContextsDestroyedAndRecreated) {
  const auto r = run_with(capture(), program("glx_scene") + " core 3 0 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::set<int> contexts;
  for (const auto& line : lines_of(dir.file("stats.jsonl")))
    contexts.insert(nlohmann::json::parse(line)["context"].get<int>());
  EXPECT_EQ(contexts.size(), 4u);
}

TEST_F(Window, GlxFailuresFallBackToPassThrough) {
  for (const std::string fault : {"private-context", "framebuffer", "pipeline", "present"}) {
    const auto r = run_with({{"HDRSHIM_FAULT", fault}}, program("glx_scene") + " legacy 3");
    EXPECT_EQ(r.exit_code, 0) << fault << ": " << r.output;
    EXPECT_NE(r.output.find("runs without tone mapping"), std::string::npos) << r.output;
  }
}

TEST_F(Window, EglGles3OnX11) {
  const auto r = run_with(capture({{"HDRSHIM_INPUT", "linear"}}), program("egl_scene") + " 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_capture_matches_reference(dir.file("capture"), 3);
  const auto last = nlohmann::json::parse(lines_of(dir.file("stats.jsonl")).back());
  EXPECT_EQ(last["api"], "egl");
}

TEST_F(Window, ProgramThatDlopensLibGL) {
  const auto r = run_with(capture(), program("dlopen_scene") + " 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(lines_of(dir.file("stats.jsonl")).size(), 4u);
  expect_capture_matches_reference(dir.file("capture"), 3);
}

TEST_F(Window, Sdl2Program) {
  const auto r = run_with(capture(), program("sdl_scene") + " 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(lines_of(dir.file("stats.jsonl")).size(), 4u);
  expect_capture_matches_reference(dir.file("capture"), 3);
}

// A probe reads back well over 150 pieces of GL state before and after each swap, in a
// compatibility and a core context, with the default framebuffer and its own bound, across
// a resize, with an error of its own pending: everything must be as it left it.
TEST_F(Window, StateIsUntouchedAcrossSwaps) {
  for (const std::string profile : {"compatibility", "core"}) {
    const auto r = run_with({{"HDRSHIM_STATS", dir.file(profile + ".jsonl")}},
                            program("state_probe") + " " + profile + " 6");
    ASSERT_EQ(r.exit_code, 0) << profile << ": " << r.output;
    const size_t at = r.output.find("state_probe: ");
    ASSERT_NE(at, std::string::npos) << r.output;
    EXPECT_GE(std::atoi(r.output.c_str() + at + 13), 150) << r.output;
    EXPECT_EQ(lines_of(dir.file(profile + ".jsonl")).size(), 6u) << "frames not tone-mapped";
  }
}

// The less common ways to reach the window's framebuffer (direct state access, invalidation,
// attachment queries, the attribute stack, deleting the bound framebuffer, front-buffer
// rendering): every check holds without the shim, and the same under it; the front-buffer
// frame ended by glFlush is tone-mapped too.
TEST_F(Window, DefaultFramebufferThroughEveryPath) {
  const auto plain = run_with({}, program("fb0_probe"), false);
  ASSERT_EQ(plain.exit_code, 0) << "the checks do not hold for a real window: " << plain.output;
  const auto shim = run_with({{"HDRSHIM_STATS", dir.file("stats.jsonl")}}, program("fb0_probe"));
  EXPECT_EQ(shim.exit_code, 0) << shim.output;
  EXPECT_EQ(lines_of(dir.file("stats.jsonl")).size(), 2u) << "glFlush and the swap";
}

// Reads of a multisampled window (pixels, depth, copies into textures by every API, copy
// pixels), EXT direct state access of framebuffer 0, default-framebuffer parameters, the
// program's colour clamping in its own float framebuffer, glXSwapBuffersMscOML: every check
// holds without the shim and the same under it; the swap at a media stream counter is a frame.
TEST_F(Window, MultisampledWindowReadsAndClamping) {
  const auto plain = run_with({}, program("window_reads_probe"), false);
  ASSERT_EQ(plain.exit_code, 0) << "the checks do not hold for a real window: " << plain.output;
  const auto shim =
      run_with({{"HDRSHIM_STATS", dir.file("stats.jsonl")}}, program("window_reads_probe"));
  EXPECT_EQ(shim.exit_code, 0) << shim.output;
  EXPECT_EQ(lines_of(dir.file("stats.jsonl")).size(), 2u) << "glXSwapBuffers and the OML swap";
}

// Goodnight et al.'s unclamped fixed-function lighting: GL_LIGHTING with lights of diffuse 50
// and 3 (lit_sphere) reaches the float buffer as the lighting equation gives it, where a real
// window holds it clamped at 1; the program's own float framebuffer keeps its own clamping
// (lit_sphere checks that itself, with and without us).
// `run(env, arguments, shim)` runs lit_sphere with those arguments.
void expect_lighting_unclamped_under_the_shim_only(
    const std::function<test::CommandResult(const Env&, const std::string&, bool)>& run) {
  test::TempDir dir;
  const auto plain = run({}, test::quote(dir.file("plain.pfm")) + " 2", false);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  expect_clamped_lighting(tonemap::read_image(dir.file("plain.pfm")));
  const auto shim = run(with(kExact, {{"HDRSHIM_CAPTURE_DIR", dir.file("capture")}}),
                        test::quote(dir.file("shim.pfm")) + " 2", true);
  ASSERT_EQ(shim.exit_code, 0) << shim.output;
  const std::string base = capture_base(dir.file("capture"), 1);
  ASSERT_FALSE(base.empty());
  expect_unclamped_lighting(tonemap::read_image(base + "-input.exr"), 10, "the captured input");
  expect_unclamped_lighting(tonemap::read_image(dir.file("shim.pfm")), 10,
                            "what it read back of its window");
}

TEST_F(Window, FixedFunctionLightingReachesTheFloatBufferUnclamped) {
  expect_lighting_unclamped_under_the_shim_only(
      [](const Env& env, const std::string& arguments, bool shim) {
        return run_with(env, program("lit_sphere") + " " + arguments, shim);
      });
}

// A program that brightens its picture with the screen's gamma ramp (gamma_ramp_probe, the
// ramp of gamma 2, through XRandR and through XF86VidMode): under the shim it reads back the
// ramp it set, the screen's ramp is the same before, while and after it runs, and its picture
// is tone-mapped as the reference maps its frame read through the ramp (HDRSHIM_GAMMA_RAMP's
// input rule). On an X server of its own: Xvfb's ramps read back wrong once really set, which
// the run without the shim at the end does.
TEST(GammaRamp, KeptOffTheScreenAndAppliedToThePicture) {
  test::TempDir dir;
  const OwnXvfb xvfb;
  ASSERT_FALSE(xvfb.display().empty());
  const auto on_own_server = [&](const Env& env, const std::string& arguments, bool shim) {
    return run_with(env, program("gamma_ramp_probe") + " " + arguments, shim, xvfb.display());
  };
  const auto before = on_own_server({}, "query", false);
  ASSERT_EQ(before.exit_code, 0) << before.output;
  tonemap::GammaRamp ramp;
  for (int i = 0; i < 256; ++i)
    ramp.red.push_back(static_cast<std::uint16_t>(std::lround(65535 * std::sqrt(i / 255.0))));
  ramp.green = ramp.blue = ramp.red;
  for (const std::string api : {"randr", "vidmode"}) {
    const std::string captures = dir.file("capture-" + api), during = dir.file("during-" + api);
    // HDRSHIM_INPUT=srgb: the ramped display values decoded and tone-mapped as radiance, so
    // that the ramp shows (by default the program's dark frame would keep its own look).
    const auto r =
        on_own_server(with(kExact, {{"HDRSHIM_CAPTURE_DIR", captures}, {"HDRSHIM_INPUT", "srgb"}}),
                      api + " " + test::quote(during), true);
    ASSERT_EQ(r.exit_code, 0) << api << ": " << r.output;
    EXPECT_EQ(test::read_text(during), before.output) << api << ": the screen's ramp changed";
    EXPECT_EQ(on_own_server({}, "query", false).output, before.output) << api << ", after";
    // The program's display values through its ramp, decoded, tone-mapped as the reference.
    const std::string base = capture_base(captures, 0);
    ASSERT_FALSE(base.empty());
    tonemap::Image input = tonemap::read_image(base + "-input.exr");
    tonemap::Image through = input;
    tonemap::apply_gamma_ramp(through, ramp, true);
    for (tonemap::Image* image : {&input, &through})
      for (float& v : image->data) v = static_cast<float>(tonemap::srgb_decode(v));
    const Rgb8 output = read_image8(base + "-output.png");
    EXPECT_LE(max_difference(reference_of(through), output), 1) << api;
    EXPECT_GE(max_difference(reference_of(input), output), 10) << api << ": the ramp did nothing";
  }
  // Without the shim the program's ramp reaches the screen: the check above can fail.
  const auto plain = on_own_server({}, "randr " + test::quote(dir.file("plain")), false);
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_NE(test::read_text(dir.file("plain")), before.output);
}

// The toggle and cycle keys, pressed with xdotool while glx_scene runs (paced at 5 ms a frame):
// End cycles the zones 0 -> auto, Home switches to pass-through (frames the shim does not
// see) and back (the first frame after it comes a pause later). On an X server of its own: the
// keyboard's state is every client's. The pass-through lasts a second: on a loaded machine a
// tone-mapped frame takes far longer than its 5 ms, and half a second of pass-through had
// passed only ~25 frames.
TEST_F(Window, ToggleAndCycleKeysWhileTheProgramRuns) {
  if (!test::have_program("xdotool")) GTEST_SKIP() << "xdotool missing";
  const OwnXvfb xvfb;
  ASSERT_FALSE(xvfb.display().empty());
  const std::string stats = dir.file("stats.jsonl"), display = test::quote(xvfb.display());
  const auto pressing = [&](const std::string& key) {
    return "DISPLAY=" + display + " xdotool keydown " + key + "; sleep 0.1; DISPLAY=" + display +
           " xdotool keyup " + key + "; ";
  };
  const std::string script = "env DISPLAY=" + display + " HDRSHIM_STATS=" + test::quote(stats) +
                             " LD_PRELOAD=" + test::quote(SHIM_PATH) + " " + program("glx_scene") +
                             " legacy 600 0 1 5 & pid=$!; " + shell_wait_for_lines(stats) +
                             "lines 5; " + pressing("End") + "lines 20; " + pressing("Home") +
                             "sleep 1; " + pressing("Home") + "wait $pid";
  const auto r = test::run("sh -c " + test::quote(script));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> lines = lines_of(stats);
  EXPECT_LT(lines.size(), 600u - 30) << "the frames of the pass-through are not the shim's";
  bool cycled = false;
  size_t resumed = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto line = nlohmann::json::parse(lines[i]);
    cycled = cycled || line.at("zones") == "auto";
    if (i > 0 && line.at("dt").get<double>() > 0.3) resumed = i;
  }
  EXPECT_TRUE(cycled) << "End did not cycle the zones";
  EXPECT_GE(resumed, 20u) << "no frame came back after the pass-through";
  EXPECT_GT(lines.size(), resumed + 10) << "tone mapping did not go on after the second Home";
}

// Debian's programs: they exit 0, frames are tone-mapped, captures are finite and differ from
// what the program drew. The tests run them with HDRSHIM_INPUT=srgb, tone-mapped as radiance:
// by default an 8-bit program's dark frames keep their own look
// (GlxgearsKeepsItsOwnLookByDefault).
void expect_real_program_frames(const std::string& dir, int frame) {
  const std::string base = capture_base(dir, frame);
  if (base.empty()) return;
  const tonemap::Image input = tonemap::read_image(base + "-input.exr");
  for (float v : input.data) ASSERT_TRUE(std::isfinite(v));
  const Rgb8 output = read_image8(base + "-output.png");
  EXPECT_GT(max_difference(as_window_bytes(input), output), 16);
}

// glxgears (an 8-bit program: display values, no GL_FRAMEBUFFER_SRGB) under the shim with
// `variables`, until it has drawn 30 frames.
test::CommandResult run_glxgears(const std::string& display, const std::string& stats,
                                 const std::string& variables) {
  const std::string line = "env DISPLAY=" + test::quote(display) +
                           " LD_PRELOAD=" + test::quote(SHIM_PATH) +
                           " HDRSHIM_STATS=" + test::quote(stats) + " " + variables + " glxgears";
  // glxgears runs until Escape: send it once it has drawn 30 frames.
  std::thread stopper([&] {
    for (int i = 0; i < 600 && lines_of(stats).size() < 30; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    test::run("env DISPLAY=" + test::quote(display) +
              " xdotool search --sync --name glxgears key Escape");
  });
  const auto r = test::run("timeout 120 " + line);
  stopper.join();
  return r;
}

TEST_F(Window, Glxgears) {
  if (!test::have_program("glxgears") || !test::have_program("xdotool"))
    GTEST_SKIP() << "glxgears or xdotool missing";
  const std::string stats = dir.file("stats.jsonl");
  const auto r =
      run_glxgears(x_display(), stats,
                   "HDRSHIM_INPUT=srgb HDRSHIM_CAPTURE_DIR=" + test::quote(dir.file("capture")) +
                       " HDRSHIM_CAPTURE_FRAMES=10");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GE(lines_of(stats).size(), 30u);
  expect_real_program_frames(dir.file("capture"), 10);
}

// HDRSHIM_INPUT=expand on glxgears: frame 10 is the reference's expansion of what the program
// drew (tonemap::expand), tone-mapped with the adaptation frame 0 set (HDRSHIM_DT=0 holds it;
// every pixel in the statistics) and the default lift cap, within a code; and not what
// decoding alone gives.
TEST_F(Window, GlxgearsExpanded) {
  if (!test::have_program("glxgears") || !test::have_program("xdotool"))
    GTEST_SKIP() << "glxgears or xdotool missing";
  const std::string stats = dir.file("stats.jsonl"), capture = dir.file("capture");
  const auto r = run_glxgears(x_display(), stats,
                              "HDRSHIM_INPUT=expand HDRSHIM_EXPAND_WHITE=1.5 "
                              "HDRSHIM_EXPAND_PEAK=3 HDRSHIM_DT=0 HDRSHIM_DITHER=0 "
                              "HDRSHIM_STATISTICS=all HDRSHIM_CAPTURE_FRAMES=0,10 "
                              "HDRSHIM_CAPTURE_DIR=" +
                                  test::quote(capture));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string first = capture_base(capture, 0), tenth = capture_base(capture, 10);
  ASSERT_FALSE(first.empty() || tenth.empty()) << "no captures";
  EXPECT_EQ(nlohmann::json::parse(test::read_text(tenth + "-stats.json")).at("input"), "expand");
  // A white of 1.5: the curve bends where glxgears' colours are (Ld <= 0.3), so that the
  // picture shows its shape; the peak, twice the white, halves the lift cap.
  const tonemap::Expansion expansion{.white = 1.5, .peak = 3};
  const auto expanded = [&](const std::string& base) {
    return tonemap::expand(tonemap::read_image(base + "-input.exr"), expansion, true);
  };
  const tonemap::ToneMapParams params = expanded_params(expansion);
  const double key = tonemap::log_average(tonemap::luminance(expanded(first)), params.delta);
  ASSERT_GT(params.key / key, params.max_lift) << "glxgears is dark: the cap applies";
  const Rgb8 expected = reference_of(expanded(tenth), params, key);
  const Rgb8 output = read_image8(tenth + "-output.png");
  EXPECT_LE(max_difference(expected, output), 1);
  tonemap::Image decoded = tonemap::read_image(tenth + "-input.exr");
  for (size_t i = 0; i < decoded.pixels(); ++i)
    for (int c = 0; c < 3; ++c)
      decoded.pixel(i)[c] = static_cast<float>(tonemap::srgb_decode(decoded.pixel(i)[c]));
  EXPECT_GE(max_difference(reference_of(decoded, 0, 0), output), 3) << "nothing was expanded";
}

// By default an 8-bit program (glxgears writes display values) keeps its own look where
// nothing in it is bright: expanded, its dark frame lifted no further than the expansion's
// inverse, saturation 1, so the output is what the program's window would show without the
// shim, to a code (the curve and its inverse in float); decoding alone (HDRSHIM_INPUT=srgb,
// the HDR defaults) lifts and pales it.
TEST_F(Window, GlxgearsKeepsItsOwnLookByDefault) {
  if (!test::have_program("glxgears") || !test::have_program("xdotool"))
    GTEST_SKIP() << "glxgears or xdotool missing";
  const auto output_and_window = [&](const std::string& name, const std::string& env) {
    const std::string capture = dir.file(name);
    const auto r = run_glxgears(x_display(), dir.file(name + ".jsonl"),
                                env +
                                    " HDRSHIM_DT=0 HDRSHIM_DITHER=0 HDRSHIM_CAPTURE_FRAMES=10 "
                                    "HDRSHIM_CAPTURE_DIR=" +
                                    test::quote(capture));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string base = capture_base(capture, 10);
    EXPECT_FALSE(base.empty()) << "no capture";
    if (base.empty()) return std::pair<Rgb8, Rgb8>{};
    const auto statistics = nlohmann::json::parse(test::read_text(base + "-stats.json"));
    EXPECT_EQ(statistics.at("input"), env.empty() ? "expand" : "srgb") << name;
    return std::pair{read_image8(base + "-output.png"),
                     as_window_bytes(tonemap::read_image(base + "-input.exr"))};
  };
  const auto [output, window] = output_and_window("defaults", "");
  EXPECT_LE(max_difference(output, window), 1);
  const auto [decoded, decoded_window] = output_and_window("srgb", "HDRSHIM_INPUT=srgb");
  EXPECT_GE(max_difference(decoded, decoded_window), 10) << "decoding alone kept the look too";
}

TEST_F(Window, Glmark2Scenes) {
  if (!test::have_program("glmark2")) GTEST_SKIP() << "glmark2 missing";
  const auto r = run_with({{"HDRSHIM_STATS", dir.file("stats.jsonl")},
                           {"HDRSHIM_INPUT", "srgb"},
                           {"HDRSHIM_CAPTURE_DIR", dir.file("capture")},
                           {"HDRSHIM_CAPTURE_FRAMES", "20"}},
                          "timeout 300 glmark2 -s 320x240 -b build:duration=1 "
                          "-b shading:shading=phong:duration=1 -b texture:duration=1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("glmark2 Score"), std::string::npos) << r.output;
  EXPECT_GE(lines_of(dir.file("stats.jsonl")).size(), 30u);
  expect_real_program_frames(dir.file("capture"), 20);
}

TEST_F(Window, Glmark2Es2OverEgl) {
  if (!test::have_program("glmark2-es2")) GTEST_SKIP() << "glmark2-es2 missing";
  const auto r = run_with({{"HDRSHIM_STATS", dir.file("stats.jsonl")},
                           {"HDRSHIM_INPUT", "srgb"},
                           {"HDRSHIM_CAPTURE_DIR", dir.file("capture")},
                           {"HDRSHIM_CAPTURE_FRAMES", "20"}},
                          "timeout 300 glmark2-es2 -s 320x240 -b build:duration=1 "
                          "-b texture:duration=1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto lines = lines_of(dir.file("stats.jsonl"));
  ASSERT_GE(lines.size(), 30u);
  EXPECT_EQ(nlohmann::json::parse(lines.back())["api"], "egl");
  expect_real_program_frames(dir.file("capture"), 20);
}

// Another interposer (tests/interpose/programs/other_interposer.c) preloaded after the shim
// and before it: each sees every swap, the shim tone-maps every frame, nothing recurses.
// `run` runs glx_scene with the LD_PRELOAD it is given, in each order.
void expect_beside_another_interposer(
    const std::string& shim, const std::string& other,
    const std::function<test::CommandResult(const std::string&, const Env&)>& run) {
  test::TempDir dir;
  for (const std::string& preload : {shim + " " + other, other + " " + shim}) {
    const auto r = run(preload, {{"HDRSHIM_STATS", dir.file("stats.jsonl")}});
    EXPECT_EQ(r.exit_code, 0) << preload << ": " << r.output;
    EXPECT_NE(r.output.find("other_interposer: 4 swaps"), std::string::npos)
        << preload << ": " << r.output;
    EXPECT_EQ(lines_of(dir.file("stats.jsonl")).size(), 4u) << preload;
  }
}

TEST_F(Window, BesideAnotherInterposer) {
  expect_beside_another_interposer(SHIM_PATH, program("other_interposer.so"),
                                   [&](const std::string& preload, const Env& env) {
                                     return run_with(with(env, {{"LD_PRELOAD", preload}}),
                                                     program("glx_scene") + " core 4", false);
                                   });
}

// --- The 32-bit shim ------------------------------------------------------------------------
// The same programs built 32-bit (cmake/Multilib.cmake) under the 32-bit shim. A kernel
// without 32-bit support (some VMs) runs them in qemu-i386's user-mode emulation.

#ifdef SHIM32_PATH
std::string program32(const std::string& name) {
  return std::string(PROGRAMS32_DIR) + "/" + name;
}

enum class Runs32 { natively, emulated, not_at_all };

// Whether this kernel runs 32-bit programs, else whether qemu-i386 can.
Runs32 runs32() {
  static const Runs32 answer = [] {
    // osmesa_scene without arguments prints its usage and exits 2; 126: cannot execute.
    if (test::run(test::quote(program32("osmesa_scene"))).exit_code != 126) return Runs32::natively;
    return test::have_program("qemu-i386") ? Runs32::emulated : Runs32::not_at_all;
  }();
  return answer;
}

// The command line that starts 32-bit `command` here, with `preload` as its LD_PRELOAD (for
// qemu-i386 given to the emulated program alone: qemu itself is 64-bit).
std::string start32(const std::string& command, const std::string& preload) {
  if (runs32() == Runs32::natively)
    return "env LD_PRELOAD=" + test::quote(preload) + " " + program32(command);
  return "qemu-i386 -L / -E " + test::quote("LD_PRELOAD=" + preload) + " " + program32(command);
}
#endif

class Shim32 : public Window {
 protected:
  void SetUp() override {
#ifndef SHIM32_PATH
    GTEST_SKIP() << "no 32-bit build (HDRSHIM_32BIT: gcc -m32 and the i386 libraries)";
#else
    if (runs32() == Runs32::not_at_all)
      GTEST_SKIP() << "this kernel runs no 32-bit programs, and qemu-i386 is missing";
    Window::SetUp();
#endif
  }
#ifdef SHIM32_PATH
  // Runs the 32-bit `command` (a program of PROGRAMS32_DIR and its arguments) with `env`.
  test::CommandResult run32(const Env& env, const std::string& command,
                            const std::string& preload = SHIM32_PATH) {
    return run_with(env, start32(command, preload), false);
  }
#endif
};

#ifdef SHIM32_PATH
TEST_F(Shim32, ExportsAsThe64BitBuildAndDependsOnLibcAlone) {
  expect_exports_only_the_interposed_names(SHIM32_PATH);
  expect_depends_on_libc_alone(SHIM32_PATH);
  expect_implementation_exports_its_entry_alone(SHIM32_PATH);
}

TEST_F(Shim32, OsmesaOutputIsTheReferenceOfWhatWasDrawn) {
  const auto r = run32(with(kExact, {{"HDRSHIM_CAPTURE_DIR", dir.file("capture")}}),
                       "osmesa_scene " + test::quote(dir.file("shim.ppm")) + " 3 threads");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_capture_matches_reference(dir.file("capture"), 2);
  const tonemap::Image input =
      tonemap::read_image(capture_base(dir.file("capture"), 2) + "-input.exr");
  EXPECT_NEAR(input.at(5, 40, 0), 1e-3, 1e-6);  // the darkest band, as drawn
}

// GLX (legacy, core, GLXWindow), EGL, a program that dlopens libGL, the state probe, the
// default-framebuffer and window-read probes: as their 64-bit builds.
TEST_F(Shim32, WindowProgramsAsTheir64BitBuilds) {
  const Env hdr = {{"HDRSHIM_EXPECT_HDR", "1"}}, linear = {{"HDRSHIM_INPUT", "linear"}};
  for (const auto& [command, env] :
       std::vector<std::pair<std::string, Env>>{{"glx_scene legacy 4", hdr},
                                                {"glx_scene core 4", hdr},
                                                {"glx_scene glxwindow 4", hdr},
                                                {"egl_scene 4", linear},
                                                {"dlopen_scene 4", {}}}) {
    test::TempDir each;
    const auto r = run32(with(with(kExact, env), {{"HDRSHIM_CAPTURE_DIR", each.file("capture")},
                                                  {"HDRSHIM_STATS", each.file("stats.jsonl")}}),
                         command);
    ASSERT_EQ(r.exit_code, 0) << command << ": " << r.output;
    EXPECT_EQ(lines_of(each.file("stats.jsonl")).size(), 4u) << command;
    expect_capture_matches_reference(each.file("capture"), 3);
  }
  for (const std::string command :
       {"state_probe compatibility 4", "state_probe core 4", "fb0_probe", "window_reads_probe"}) {
    const auto r = run32({}, command);
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.output;
  }
}

TEST_F(Shim32, FixedFunctionLightingReachesTheFloatBufferUnclamped) {
  expect_lighting_unclamped_under_the_shim_only(
      [this](const Env& env, const std::string& arguments, bool shim) {
        return run32(env, "lit_sphere " + arguments, shim ? SHIM32_PATH : "");
      });
}

TEST_F(Shim32, BesideAnotherInterposer) {
  expect_beside_another_interposer(SHIM32_PATH, program32("other_interposer.so"),
                                   [&](const std::string& preload, const Env& env) {
                                     return run32(env, "glx_scene core 4", preload);
                                   });
}

// One launcher, one LD_PRELOAD ("build/$LIB/libhdrshim.so"), a 32-bit and a 64-bit program
// in the same process tree: each gets its own shim, and the dynamic linker complains of none.
TEST_F(Shim32, OneLauncherServesBoth) {
  // Emulated, qemu-i386 (64-bit) gets the 64-bit shim from $LIB, and passes LD_PRELOAD on to
  // the program it runs, where the 32-bit dynamic linker expands $LIB its own way.
  const std::string emulator = runs32() == Runs32::emulated ? "qemu-i386 -L / " : "";
  const std::string both = "HDRSHIM_STATS=" + test::quote(dir.file("32.jsonl")) + " " + emulator +
                           program32("glx_scene") +
                           " core 3 && HDRSHIM_STATS=" + test::quote(dir.file("64.jsonl")) + " " +
                           program("glx_scene") + " core 3";
  const auto r = test::run("env DISPLAY=" + test::quote(x_display()) + " " + LAUNCHER_PATH +
                           " -- sh -c " + test::quote(both));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("ld.so"), std::string::npos) << r.output;
  EXPECT_EQ(lines_of(dir.file("32.jsonl")).size(), 3u);
  EXPECT_EQ(lines_of(dir.file("64.jsonl")).size(), 3u);
}
#endif

// --- The launcher ---------------------------------------------------------------------------

TEST(Launcher, SetsTheVariablesAndPreloadsOnce) {
  test::TempDir dir;
  const auto r = test::run(std::string(LAUNCHER_PATH) + " --zones 2 --dt 0.02 --stats " +
                           test::quote(dir.file("s.jsonl")) + " -- sh -c " +
                           test::quote("echo $LD_PRELOAD; " + program("osmesa_scene") + " " +
                                       test::quote(dir.file("x.ppm")) + " 2"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto once = [](const std::string& output) {  // one libhdrshim.so in LD_PRELOAD
    const size_t at = output.find("libhdrshim.so");
    return at != std::string::npos && output.find("libhdrshim.so", at + 1) == std::string::npos;
  };
  EXPECT_TRUE(once(r.output)) << r.output;
  const auto lines = lines_of(dir.file("s.jsonl"));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(nlohmann::json::parse(lines[0])["zones"], 2);
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(lines[1])["dt"].get<double>(), 0.02);
  // Already preloaded: not added twice.
  const auto twice = test::run("env LD_PRELOAD=" + test::quote(SHIM_PATH) + " " + LAUNCHER_PATH +
                               " -- sh -c 'echo $LD_PRELOAD'");
  EXPECT_TRUE(once(twice.output)) << twice.output;
}

TEST(Launcher, UsageErrorsExitWithTwo) {
  EXPECT_EQ(test::run(std::string(LAUNCHER_PATH) + " --zones 9 -- true").exit_code, 2);
  EXPECT_EQ(test::run(std::string(LAUNCHER_PATH) + " --zones auto -- true").exit_code, 0);
  EXPECT_EQ(test::run(std::string(LAUNCHER_PATH) + " --zone-tolerance 0 -- true").exit_code, 2);
  EXPECT_EQ(test::run(std::string(LAUNCHER_PATH) + " --precision fp8 -- true").exit_code, 2);
  EXPECT_EQ(test::run(std::string(LAUNCHER_PATH) + " -- /nonexistent/program").exit_code, 127);
  EXPECT_EQ(test::run(std::string(LAUNCHER_PATH) + " --zones 2").exit_code, 2) << "no program";
}

// As Steam's launch options call it (`hdrshim %command%`): no `--`, and the program's own
// options, even ones named like ours, stay the program's.
TEST(Launcher, RunsTheProgramWithoutDashDash) {
  const auto r = test::run(std::string(LAUNCHER_PATH) +
                           " --zones 2 sh -c 'echo \"$HDRSHIM_ZONES $1\"' sh --zones");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "2 --zones\n");
}

}  // namespace
