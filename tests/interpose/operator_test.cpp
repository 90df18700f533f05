// HDRSHIM_OPERATOR end to end: osmesa_scene's static HDR frame under each global operator of
// tonemap/operators.hpp. The captured output must be the CPU twin (tonemap::OperatorFrames,
// the same operator, sampling, samples and segments) applied to the captured input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "shim_test_support.hpp"
#include "test_support.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/io.hpp"
#include "tonemap/operator_frame.hpp"
#include "tonemap/operators.hpp"

namespace {

using namespace shim_test;

// The largest difference between the capture and the twin, in 8-bit codes. The frame is
// static, so the samples of the frame before that the shim's curve comes from are those of
// the captured frame, and with HDRSHIM_DT=0 the adapted log-average the GPU's operators read
// is the frame's own (the twin reads the samples' instead: the one difference in the
// operator's input besides float against double). The GPU then evaluates the curve in float
// through a 4096-point table and encodes in float. Measured: 0 codes for every operator (the
// test prints each); the bound is the one code the other capture tests allow for float
// against double at a rounding boundary.
constexpr int kMaxCodes = 1;
constexpr int kSamples = 1024;  // of the 64x48 frame: fewer than its pixels

Rgb8 twin_of(const tonemap::Image& input, const std::string& name,
             const tonemap::operators::OperatorValues& values = {},
             tonemap::OperatorFrameOptions options = {}) {
  options.sampling.samples = kSamples;
  tonemap::OperatorFrames frames(tonemap::operators::make_operator(name, values), options);
  const tonemap::Image8 encoded = tonemap::encode_srgb8(frames.process(input, 0.0, true).image);
  Rgb8 out{encoded.width, encoded.height, {}};
  for (size_t i = 0; i < encoded.pixels(); ++i) {
    for (int c = 0; c < 3; ++c) out.data.push_back(encoded.pixel(i)[c]);
  }
  return out;
}

// osmesa_scene's third frame under the shim with `env` added to the settings that make it
// comparable: its captured input and output.
struct Capture {
  tonemap::Image input;
  Rgb8 output;
  std::string log;
};

Capture run_scene(const test::TempDir& dir, const Env& env) {
  const auto r = run_with(with({{"HDRSHIM_DITHER", "0"},
                                {"HDRSHIM_DT", "0"},
                                {"HDRSHIM_STATISTICS", "all"},
                                {"HDRSHIM_SAMPLES", std::to_string(kSamples)},
                                {"HDRSHIM_LOG", "info"},
                                {"HDRSHIM_CAPTURE_FRAMES", "2"},
                                {"HDRSHIM_CAPTURE_DIR", dir.file("capture")}},
                               env),
                          program("osmesa_scene") + " " + test::quote(dir.file("out.ppm")) + " 3");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string base = dir.file("capture/ctx0-frame000002");
  return {tonemap::read_image(base + "-input.exr"), read_image8(base + "-output.png"), r.output};
}

class ShimOperator : public testing::TestWithParam<std::string> {};

TEST_P(ShimOperator, CaptureIsTheCpuTwinsCurve) {
  test::TempDir dir;
  const std::string name = GetParam();
  const Capture capture = run_scene(dir, {{"HDRSHIM_OPERATOR", name}});
  EXPECT_NE(capture.log.find(name + ", 1024 halton samples"), std::string::npos) << capture.log;
  EXPECT_EQ(capture.log.find("warning"), std::string::npos) << capture.log;
  const tonemap::Image& input = capture.input;
  const Rgb8& output = capture.output;
  const int codes = max_difference(twin_of(input, name), output);
  std::cout << name << ": capture - CPU twin, largest " << codes << " codes\n";
  EXPECT_LE(codes, kMaxCodes) << name;
  // The operator took effect: reinhard02 is Reinhard's global operator (the default key and
  // white), the others map the frame otherwise.
  const int from_reinhard = max_difference(reference_of(input), output);
  std::cout << name << ": capture - Reinhard's global operator, largest " << from_reinhard
            << " codes\n";
  if (name == "reinhard02") {
    EXPECT_LE(from_reinhard, kMaxCodes);
  } else {
    EXPECT_GE(from_reinhard, 10) << name << " looks like Reinhard's operator";
  }
}

// The operator's own parameter, the sampling and the segments reach the pipeline: the capture
// is the twin's with the same values, and not the twin's with the defaults.
TEST(ShimOperatorSettings, ParametersSamplingAndSegmentsReachThePipeline) {
  test::TempDir dir;
  const Capture capture = run_scene(dir, {{"HDRSHIM_OPERATOR", "drago03"},
                                          {"HDRSHIM_DRAGO03_BIAS", "0.5"},
                                          {"HDRSHIM_SAMPLING", "random"},
                                          {"HDRSHIM_SEGMENTS", "4"}});
  EXPECT_NE(capture.log.find("drago03, 1024 random samples"), std::string::npos) << capture.log;
  tonemap::OperatorFrameOptions options;
  options.sampling.strategy = tonemap::sampling::Strategy::Random;
  options.segments = 4;
  const int codes = max_difference(
      twin_of(capture.input, "drago03", {{"drago03-bias", 0.5}}, options), capture.output);
  std::cout << "drago03, bias 0.5, random, 4 segments: capture - CPU twin, largest " << codes
            << " codes\n";
  EXPECT_LE(codes, kMaxCodes);
  EXPECT_GE(max_difference(twin_of(capture.input, "drago03"), capture.output), 10)
      << "the values did not reach the pipeline";
}

// An operator the pipeline refuses (forced: no value the settings accept is refused) leaves
// Reinhard's operator, with one warning; the program runs on.
TEST(ShimOperatorSettings, ARefusedOperatorFallsBackToReinhardWithOneWarning) {
  test::TempDir dir;
  const Capture capture = run_scene(dir, {{"HDRSHIM_OPERATOR", "drago03"},
                                          {"HDRSHIM_FAULT", "operator"},
                                          {"HDRSHIM_STATS", dir.file("stats.jsonl")}});
  const std::string warning =
      "hdrshim: warning: HDRSHIM_OPERATOR=drago03 is refused (forced failure "
      "(HDRSHIM_FAULT=operator)); using reinhard";
  const size_t at = capture.log.find(warning);
  EXPECT_NE(at, std::string::npos) << capture.log;
  EXPECT_EQ(capture.log.find(warning, at + 1), std::string::npos) << "warned twice";
  EXPECT_LE(max_difference(reference_of(capture.input), capture.output), kMaxCodes);
  for (const std::string& line : lines_of(dir.file("stats.jsonl")))
    EXPECT_EQ(nlohmann::json::parse(line).at("operator"), "reinhard");
}

// Live reload: the config file names an operator while the program runs; the frames before are
// Reinhard's, the last one the operator's twin with the file's parameter.
// Downsampled: its samples are the same boxes at every frame, so the static frame's 3000th
// sample set is the twin's (a reset's). With Halton points, 1/8 of them move each frame, and
// ward97's 20-bin histogram of the last set was once 2 codes from that of the first.
TEST(ShimOperatorSettings, EditingTheConfigFileChangesTheOperator) {
  test::TempDir dir;
  const std::string conf = dir.file("live.conf"), stats = dir.file("stats.jsonl");
  std::ofstream(conf) << "operator=reinhard\n";
  const std::string script =
      "env HDRSHIM_CONFIG_FILE=" + test::quote(conf) + " HDRSHIM_STATS=" + test::quote(stats) +
      " HDRSHIM_DITHER=0 HDRSHIM_DT=0 HDRSHIM_STATISTICS=all HDRSHIM_SAMPLING=downsample"
      " HDRSHIM_SAMPLES=" +
      std::to_string(kSamples) +
      " HDRSHIM_CAPTURE_FRAMES=0,2999 HDRSHIM_CAPTURE_DIR=" + test::quote(dir.file("capture")) +
      " LD_PRELOAD=" + test::quote(SHIM_PATH) + " " + program("osmesa_scene") + " " +
      test::quote(dir.file("out.ppm")) + " 3000 & pid=$!; " + shell_wait_for_lines(stats) +
      "lines 5; printf 'operator=ward97\\nward97_bins=20\\n' > " + test::quote(conf + ".new") +
      " && mv " + test::quote(conf + ".new") + " " + test::quote(conf) + "; wait $pid";
  const auto r = test::run("sh -c " + test::quote(script));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The statistics say which operator each frame had: reinhard, then ward97 once and for good.
  const std::vector<std::string> lines = lines_of(stats);
  // 3000 frames (a few seconds): the edit, made after frame 5, lands long before the end even
  // on a loaded machine (with 600 a loaded run of the suite once saw none).
  ASSERT_EQ(lines.size(), 3000u);
  int changes = 0;
  std::string previous = "reinhard";
  for (const std::string& line : lines) {
    const std::string op = nlohmann::json::parse(line).at("operator").get<std::string>();
    changes += op != previous;
    previous = op;
  }
  EXPECT_EQ(changes, 1);
  EXPECT_EQ(previous, "ward97");
  const std::string first = dir.file("capture/ctx0-frame000000"),
                    last = dir.file("capture/ctx0-frame002999");
  const tonemap::Image input = tonemap::read_image(first + "-input.exr");
  EXPECT_LE(max_difference(reference_of(input), read_image8(first + "-output.png")), 1);
  const tonemap::Image last_input = tonemap::read_image(last + "-input.exr");
  tonemap::OperatorFrameOptions downsampled;
  downsampled.sampling.strategy = tonemap::sampling::Strategy::Downsample;
  EXPECT_LE(max_difference(twin_of(last_input, "ward97", {{"ward97-bins", 20}}, downsampled),
                           read_image8(last + "-output.png")),
            kMaxCodes);
}

std::vector<std::string> operator_names() {
  std::vector<std::string> names;
  for (const auto& info : tonemap::operators::operator_list()) names.emplace_back(info.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(ShimOperators, ShimOperator, testing::ValuesIn(operator_names()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
