// hdrtm as a user runs it: exit codes, messages, outputs and JSON reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/io.hpp"
#include "tonemap/operator_frame.hpp"
#include "tonemap/parameters.hpp"
#include "tonemap/pipeline.hpp"

namespace {

// Bounds of HdrtmGpuOperator (below), from its measurement.
constexpr double kGpuOperatorWorstCodes = 0.4;
constexpr double kGpuOperatorMeanCodes = 5e-4;

std::string hdrtm(const std::string& args) {
  return test::quote(test::hdrtm_path()) + " " + args;
}
std::string image(const char* name) {
  return test::quote(test::data_path(std::string("hdr/") + name + ".exr"));
}
nlohmann::json json_file(const std::string& path) {
  return nlohmann::json::parse(test::read_text(path));
}

TEST(HdrtmMap, WritesPngAndJsonWithTheDocumentedKeys) {
  test::TempDir dir;
  const auto r = test::run(hdrtm("map " + image("studio") + " -o " + dir.file("s.png") +
                                 " --zones 2 --json " + dir.file("s.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const tonemap::Image png = tonemap::read_image(dir.file("s.png"));
  EXPECT_EQ(png.width, 1024);
  const nlohmann::json j = json_file(dir.file("s.json"));
  for (const char* key : {"width", "height", "log_average", "zones", "backend", "time_ms"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["backend"], "cpu");
  EXPECT_EQ(j["zones"], 2);
  EXPECT_EQ(j["width"], 1024);
  EXPECT_EQ(j["frames"].size(), 1u);
}

TEST(HdrtmMap, LinearExrOutputIsTheReference) {
  test::TempDir dir;
  const auto r = test::run(hdrtm("map " + image("forest") + " -o " + dir.file("f.exr") +
                                 " --zones 3 --saturation 0.8 --key 0.3 --backend reference" +
                                 " --json " + dir.file("f.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  tonemap::ToneMapParams params;
  params.zones = 3;
  params.saturation = 0.8;
  params.key = 0.3;
  const tonemap::FrameResult expected =
      tonemap::tone_map(tonemap::read_image(test::data_path("hdr/forest.exr")), params);
  const tonemap::Image got = tonemap::read_image(dir.file("f.exr"));
  ASSERT_EQ(got.data.size(), expected.image.data.size());
  for (size_t i = 0; i < got.data.size(); ++i)
    ASSERT_EQ(got.data[i], static_cast<float>(expected.image.data[i]));
  EXPECT_EQ(json_file(dir.file("f.json"))["backend"], "reference");
}

// The default back end is the fast CPU path (tests/cpu/ bound it by stage): on a real image
// every linear sample within its bound for pixels whose zone both choose, 2^-20 + 64 u
// relative (pipeline_test.cpp), which only pixels whose activity lies within rounding of
// epsilon may miss (1e-3 at most); .png is its own 8-bit encoding of those floats.
TEST(HdrtmMap, DefaultIsTheFastPathWithinItsBoundOfTheReference) {
  test::TempDir dir;
  tonemap::ToneMapParams params;
  params.zones = 8;
  const tonemap::Image input = tonemap::read_image(test::data_path("hdr/studio.exr"));
  const tonemap::FrameResult expected = tonemap::tone_map(input, params);
  ASSERT_EQ(test::run(hdrtm("map " + image("studio") + " -o " + dir.file("s.exr") +
                            " --zones 8 --json " + dir.file("s.json")))
                .exit_code,
            0);
  ASSERT_EQ(test::run(hdrtm("map " + image("studio") + " -o " + dir.file("s.png") + " --zones 8"))
                .exit_code,
            0);
  EXPECT_EQ(json_file(dir.file("s.json"))["backend"], "cpu");
  const tonemap::Image got = tonemap::read_image(dir.file("s.exr"));
  ASSERT_EQ(got.data.size(), expected.image.data.size());
  size_t outside = 0;
  for (size_t i = 0; i < got.data.size(); ++i) {
    const double want = expected.image.data[i];
    outside += std::abs(got.data[i] - want) > (0x1p-20 + 64 * 0x1p-24) * want + 1e-30;
  }
  EXPECT_LE(outside, got.data.size() / 1000);
  const tonemap::Image8 png = tonemap::encode_srgb8(
      tonemap::convert_raster<double>(tonemap::read_image(dir.file("s.png"))));
  EXPECT_EQ(png.data, tonemap::encode_srgb8(tonemap::convert_raster<double>(got)).data);
}

// The global operator, which hdrtm map streams without planes of doubles, writes the
// reference's result to every format: floats bit for bit, .png its 8-bit encoding, .hdr what
// the writer makes of those floats.
TEST(HdrtmMap, StreamedGlobalOperatorWritesTheReference) {
  test::TempDir dir;
  tonemap::ToneMapParams params;
  params.white = tonemap::White::parse("max");
  params.saturation = 0.8;
  const tonemap::Image input = tonemap::read_image(test::data_path("hdr/interior.exr"));
  const tonemap::FrameResult expected = tonemap::tone_map(input, params);
  const tonemap::Image floats = tonemap::convert_raster<float>(expected.image);
  tonemap::write_radiance_hdr(dir.file("expected.hdr"), floats);
  for (const char* format : {"exr", "pfm", "hdr", "png"}) {
    const std::string out = dir.file(std::string("i.") + format);
    const auto r = test::run(hdrtm("map " + image("interior") + " -o " + out +
                                   " --white max --saturation 0.8 --dither --backend reference"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    if (std::string(format) == "png") {
      tonemap::write_png(dir.file("expected.png"), tonemap::encode_srgb8(expected.image, true, 0));
      EXPECT_EQ(test::read_text(out), test::read_text(dir.file("expected.png")));
    } else if (std::string(format) == "hdr") {
      EXPECT_EQ(test::read_text(out), test::read_text(dir.file("expected.hdr")));
    } else {
      EXPECT_EQ(tonemap::read_image(out).data, floats.data) << format;
    }
  }
}

// A white point far below every L (1e-20, the issue's) burns out every lit pixel, and every
// output format holds it: no +Inf in the float formats, no black pixels in .hdr (whose
// exponent byte overflowed), on the CPU and the GPU.
TEST(HdrtmMap, TinyWhiteStaysFiniteInEveryFormat) {
  test::TempDir dir;
  const tonemap::Image input = tonemap::read_image(test::data_path("hdr/studio.exr"));
  for (const char* backend : {"cpu", "reference", "gpu"}) {
    for (const char* format : {"exr", "pfm", "hdr", "png"}) {
      const std::string out = dir.file(std::string("w.") + format);
      const auto r = test::run(
          hdrtm("map " + image("studio") + " -o " + out + " --white 1e-20 --backend " + backend));
      ASSERT_EQ(r.exit_code, 0) << r.output;
      const tonemap::Image got = tonemap::read_image(out);
      size_t bad = 0, unlit = 0;
      for (size_t i = 0; i < got.pixels(); ++i) {
        const float* p = got.pixel(i);
        for (int c = 0; c < 3; ++c) bad += !std::isfinite(p[c]);
        // A lit input pixel's largest channel is at least its burnt-out Ld, far above 1.
        unlit += tonemap::pixel_luminance(input.pixel(i)) > 0 && std::max({p[0], p[1], p[2]}) < 1;
      }
      EXPECT_EQ(bad, 0u) << backend << " " << format;
      EXPECT_EQ(unlit, 0u) << backend << " " << format;
    }
  }
}

TEST(HdrtmMap, GpuBackendMatchesTheReference) {
  test::TempDir dir;
  const std::string in = image("city");
  for (const char* api : {"", " --gles"}) {
    const auto r =
        test::run(hdrtm("map " + in + " -o " + dir.file("g.exr") + " --backend gpu --white max" +
                        api + " --json " + dir.file("g.json")));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(json_file(dir.file("g.json"))["backend"], "gpu");
    ASSERT_EQ(test::run(hdrtm("map " + in + " -o " + dir.file("c.exr") +
                              " --white max --backend reference"))
                  .exit_code,
              0);
    const auto c = test::run(hdrtm("compare " + dir.file("c.exr") + " " + dir.file("g.exr") +
                                   " --json " + dir.file("e.json")));
    ASSERT_EQ(c.exit_code, 0) << c.output;
    EXPECT_LE(json_file(dir.file("e.json"))["rms_percent"].get<double>(), 0.0105) << api;
  }
  // The local operator in fp16 (the default) stays within Goodnight et al.'s final-image error.
  ASSERT_EQ(test::run(hdrtm("map " + in + " -o " + dir.file("gl.exr") + " --backend gpu --zones 8"))
                .exit_code,
            0);
  ASSERT_EQ(
      test::run(hdrtm("map " + in + " -o " + dir.file("cl.exr") + " --zones 8 --backend reference"))
          .exit_code,
      0);
  ASSERT_EQ(test::run(hdrtm("compare " + dir.file("cl.exr") + " " + dir.file("gl.exr") +
                            " --json " + dir.file("l.json")))
                .exit_code,
            0);
  EXPECT_LE(json_file(dir.file("l.json"))["rms_percent"].get<double>(), 1.051);
  // --blur pyramid reaches the pipeline: a different result, still within 1 % of the reference.
  ASSERT_EQ(
      test::run(hdrtm("map " + in + " -o " + dir.file("gp.exr") +
                      " --backend gpu --zones 8 --blur pyramid --json " + dir.file("gp.json")))
          .exit_code,
      0);
  EXPECT_EQ(json_file(dir.file("gp.json"))["blur"], "pyramid");
  ASSERT_EQ(test::run(hdrtm("compare " + dir.file("cl.exr") + " " + dir.file("gp.exr") +
                            " --json " + dir.file("p.json")))
                .exit_code,
            0);
  const double pyramid_rms = json_file(dir.file("p.json"))["rms_percent"].get<double>();
  EXPECT_LE(pyramid_rms, 1.0);
  EXPECT_GT(pyramid_rms, json_file(dir.file("l.json"))["rms_percent"].get<double>());
}

// The GPU back end counts sanitised samples itself, as both CPU ones do, and reports gpu_ms.
TEST(HdrtmMap, GpuBackendCountsSanitisedSamplesAndTimesItsStages) {
  test::TempDir dir;
  tonemap::Image image = test::grey_image(40, 30, [](int x, int y) { return 0.1f * (1 + x + y); });
  image.at(1, 1, 0) = NAN;
  image.at(2, 1, 1) = INFINITY;
  image.at(3, 1, 2) = -INFINITY;
  image.at(4, 1, 0) = -1.0f;
  image.at(5, 1, 1) = NAN;
  const std::string in = dir.file("bad.exr");
  tonemap::write_exr(in, image);
  for (const std::string backend : {"cpu", "reference", "gpu"}) {
    ASSERT_EQ(test::run(hdrtm("map " + in + " -o " + dir.file(backend + ".exr") + " --backend " +
                              backend + " --json " + dir.file(backend + ".json")))
                  .exit_code,
              0);
  }
  const auto cpu = json_file(dir.file("cpu.json"))["frames"][0];
  const auto gpu = json_file(dir.file("gpu.json"))["frames"][0];
  EXPECT_EQ(cpu["sanitized"], json_file(dir.file("reference.json"))["frames"][0]["sanitized"]);
  EXPECT_EQ(gpu["sanitized"], cpu["sanitized"]);
  EXPECT_EQ(gpu["sanitized"]["nan"], 2);
  EXPECT_TRUE(gpu["gpu_ms"].contains("log_average"));
  EXPECT_TRUE(gpu["gpu_ms"].contains("display"));
  // OpenGL ES times its stages too (EXT_disjoint_timer_query).
  ASSERT_EQ(test::run(hdrtm("map " + in + " -o " + dir.file("es.exr") +
                            " --backend gpu --gles --json " + dir.file("es.json")))
                .exit_code,
            0);
  const auto es = json_file(dir.file("es.json"))["frames"][0];
  EXPECT_TRUE(es["gpu_ms"].contains("log_average"));
  EXPECT_EQ(es["sanitized"], cpu["sanitized"]);
}

// The error-against-run-time report on a small size (what keeps it from rotting): a row per
// configuration, the 8-zone fp32 configuration equal to the reference, a Pareto front, plots.
TEST(HdrtmReport, WritesTablesAndPlotsWithAParetoFront) {
  test::TempDir dir;
  const auto r = test::run(hdrtm("report " + test::data_path("hdr/interior.exr") + " " +
                                 test::data_path("hdr/sunrise.exr") + " --out " + dir.file("r") +
                                 " --size 64x32 --zones 0 --zones 4 --zones 8 --frames 1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json rows = json_file(dir.file("r/report.json"));
  // GPU, for each of statistics all and 1: the global operator once, 4 and 8 zones for three
  // blurs and two precisions; the fast CPU path: its default and libm math at every count,
  // recursive blurs at 8 zones.
  ASSERT_EQ(rows.size(), 2u * (2 * (1 + 6 + 6) + 2 + 2 + 3));
  int front = 0, cpu = 0, multiscale = 0, sampled = 0;
  for (const auto& row : rows) {
    front += row["pareto"].get<bool>();
    multiscale += row["blur"] == "multiscale";
    sampled += row["backend"] == "gpu" && row["statistics"] == "1";
    EXPECT_GT(row["ms"].get<double>(), 0.0);
    if (row["backend"] == "gpu") {
      EXPECT_GT(row["copies"].get<double>(), 0.0);
    }
    if (row["zones"] == 8 && row["precision"] == "fp32" && row["blur"] == "exact" &&
        row["statistics"] == "all") {
      EXPECT_LE(row["rms_percent"].get<double>(), 0.01);  // the reference to float rounding
    }
    if (row["backend"] == "cpu" && row["blur"] != "recursive") {
      // Within the fast path's bound of the reference with its zones (2 (2^-20 + 64 u) %,
      // tests/cpu/pipeline_test.cpp) where every pixel takes the reference's zone, as here.
      ++cpu;
      EXPECT_LE(row["own_rms_percent"].get<double>(), 2 * 100 * (0x1p-20 + 64 * 0x1p-24));
      if (row["zones"] == 8) {
        EXPECT_EQ(row["display_match_percent"].get<double>(), 100.0);
      }
    }
    if (row["zones"] == 0) {
      EXPECT_GT(row["rms_percent"].get<double>(), 1.0);
    }
  }
  EXPECT_EQ(cpu, 2 * 6);
  EXPECT_GE(front, 4);
  EXPECT_EQ(multiscale, 2 * 2 * 2 * 2);
  EXPECT_EQ(sampled, 2 * (1 + 6 + 6));
  for (const char* file : {"r/report.csv", "r/report.md", "r/error_vs_time_64x32.png"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(file))) << file;
  EXPECT_EQ(test::run(hdrtm("report " + test::data_path("hdr/interior.exr") + " --out " +
                            dir.file("x") + " --size 12y4"))
                .exit_code,
            2);
}

// The sampled operators' report: every operator, strategy, sample and segment count, their
// errors against the exact operator, a front for each operator, a plot for each operator.
TEST(HdrtmReport, OperatorsReportSweepsEveryOperatorAndStrategy) {
  test::TempDir dir;
  const auto r = test::run(hdrtm("report " + test::data_path("hdr/interior.exr") + " --out " +
                                 dir.file("r") + " --size 128x64 --frames 1 --operators"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json rows = json_file(dir.file("r/operators.json"));
  // 6 operators x 3 strategies x (4 sample counts at 32 segments + 4 segment counts).
  ASSERT_EQ(rows.size(), 6u * 3 * 8);
  std::map<std::string, double> four, sixty_four;  // RMS % by operator and strategy
  std::map<std::string, int> fronts;
  for (const auto& row : rows) {
    EXPECT_GT(row["ms"].get<double>(), 0.0);
    EXPECT_GE(row["rms_percent"].get<double>(), row["mean_percent"].get<double>());
    const std::string key =
        row["operator"].get<std::string>() + " " + row["sampling"].get<std::string>();
    if (row["samples"] == 16384 && row["segments"] == 4) four[key] = row["rms_percent"];
    if (row["samples"] == 16384 && row["segments"] == 64) sixty_four[key] = row["rms_percent"];
    fronts[row["operator"].get<std::string>()] += row["pareto"].get<bool>();
  }
  // More segments follow the operator more closely: 64 against 4, for every operator whose
  // curve 4 segments do not already fit to float (tumblin99's power law is one segment).
  for (const auto& [key, rms] : four) {
    if (key.rfind("tumblin99", 0) == 0) continue;
    EXPECT_LT(sixty_four[key], rms) << key;
  }
  EXPECT_EQ(fronts.size(), 6u);
  for (const auto& [op, n] : fronts) EXPECT_GE(n, 1) << op;
  for (const char* file : {"r/operators.csv", "r/operators.md", "r/operators_ward97_128x64.png"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(file))) << file;
}

// hdrtm operators' GPU table: for every operator Reinhard's global operator, then the operator
// by every strategy, each with its frame's cost and the exact CPU operator's time beside it.
TEST(HdrtmOperators, TimesEveryOperatorOnTheGpu) {
  test::TempDir dir;
  const auto r = test::run(hdrtm("operators " + test::data_path("hdr/interior.exr") +
                                 " --size 64x32 --repeats 1 --flicker-frames 2 --gpu-frames 1 "
                                 "--json " +
                                 dir.file("o.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json gpu = json_file(dir.file("o.json"))["gpu"];
  ASSERT_EQ(gpu.size(), 6u * (1 + 3));
  for (size_t i = 0; i < gpu.size(); ++i) {
    EXPECT_GT(gpu[i]["frame_ms"].get<double>(), 0.0);
    if (i % 4 == 0) {
      EXPECT_EQ(gpu[i]["operator"], "reinhard");
      continue;
    }
    EXPECT_GT(gpu[i]["exact_cpu_ms"].get<double>(), 0.0);
    EXPECT_TRUE(gpu[i]["stage_ms"].contains("sampled_operator")) << gpu[i].dump();
  }
}

TEST(HdrtmBench, WritesOneObjectPerConfigurationWithTheDocumentedKeys) {
  test::TempDir dir;
  const auto r = test::run(
      hdrtm("bench --size 64x32 --zones 0 --zones 2 --frames 1 --json " + dir.file("b.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json rows = json_file(dir.file("b.json"));
  ASSERT_EQ(rows.size(), 1u + 3 * 2);  // zones 0 once; zones 2 for each blur and precision
  for (const auto& row : rows) {
    for (const char* key : {"width", "height", "zones", "blur", "precision", "stage_ms", "frame_ms",
                            "copy_ms", "copies", "scene", "input", "statistics"}) {
      EXPECT_TRUE(row.contains(key)) << key;
    }
    EXPECT_EQ(row["statistics"], "1/64");  // the shim's default
    EXPECT_GT(row["frame_ms"].get<double>(), 0.0);
    EXPECT_NEAR(row["copies"].get<double>(),
                row["frame_ms"].get<double>() / row["copy_ms"].get<double>(), 1e-9);
    EXPECT_TRUE(row["stage_ms"].contains("display"));
  }
  EXPECT_TRUE(rows[1]["stage_ms"].contains("gaussian"));
  EXPECT_FALSE(rows[0]["stage_ms"].contains("gaussian"));  // the global operator runs no blur
}

// Real images at their own size, beside the synthetic scene where sizes are given too.
TEST(HdrtmBench, RealImagesAtTheirOwnSize) {
  test::TempDir dir;
  const std::string studio = test::data_path("hdr/studio.exr");
  const auto r =
      test::run(hdrtm("bench --image " + test::quote(studio) +
                      " --zones 0 --frames 1 --input srgb --json " + dir.file("b.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json rows = json_file(dir.file("b.json"));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["scene"], "studio.exr");
  EXPECT_EQ(rows[0]["width"], 1024);
  EXPECT_EQ(rows[0]["input"], "srgb");
  const auto both =
      test::run(hdrtm("bench --image " + test::quote(studio) +
                      " --size 32x16 --zones 0 --frames 1 --json " + dir.file("c.json")));
  ASSERT_EQ(both.exit_code, 0) << both.output;
  rows = json_file(dir.file("c.json"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["scene"], "hdr");
  EXPECT_EQ(rows[0]["width"], 32);
  EXPECT_EQ(test::run(hdrtm("bench --image /nonexistent.exr --frames 1")).exit_code, 2);
}

TEST(HdrtmMap, SequenceAdaptsTheKeyLuminanceOverTime) {
  test::TempDir dir;
  // A dark frame, then four bright ones: the adapted luminance climbs towards the bright one
  // from the second bright frame on (each frame's target is held while it is shown).
  tonemap::write_exr(dir.file("dark.exr"), tonemap::Image(16, 8, 3, 0.01f));
  tonemap::write_exr(dir.file("bright.exr"), tonemap::Image(16, 8, 3, 10.0f));
  std::string inputs = dir.file("dark.exr");
  for (int i = 0; i < 4; ++i) inputs += " " + dir.file("bright.exr");
  // The reference's log-average is exact to a few ulps; the fast path's within 3e-7 relative
  // (tests/cpu/luminance_test.cpp), which the state carries in its log.
  for (const auto& [backend, tolerance] : {std::pair{"reference", 1e-12}, std::pair{"cpu", 3e-7}}) {
    SCOPED_TRACE(backend);
    const auto r = test::run(hdrtm("map " + inputs + " -o " + dir.file("out_%03d.exr") +
                                   " --dt 0.05 --tau-up 0.1 --dt-max 1 --backend " + backend +
                                   " --json " + dir.file("seq.json")));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json j = json_file(dir.file("seq.json"));
    ASSERT_EQ(j["frames"].size(), 5u);
    const double dark = std::log(static_cast<double>(0.01f) + 1e-5), bright = std::log(10.0 + 1e-5);
    for (int k = 0; k < 5; ++k) {
      const double expected =
          k == 0 ? dark : bright + (dark - bright) * std::exp(-0.05 * (k - 1) / 0.1);
      EXPECT_NEAR(std::log(j["frames"][k]["key_luminance"].get<double>()), expected, tolerance)
          << k;
      EXPECT_TRUE(std::filesystem::exists(dir.file("out_00" + std::to_string(k) + ".exr")));
    }
    EXPECT_EQ(j["adaptation"]["tau_up"], 0.1);
  }
}

TEST(HdrtmMap, BadArgumentsAreUsageErrors) {
  test::TempDir dir;
  const std::string in = image("studio");
  struct Case {
    std::string args, message;
  } cases[] = {
      {"map " + in + " -o " + dir.file("o.png") + " --zones 9",
       "--zones: '9' is invalid (out of range; expected 0..8 or auto)"},
      {"map " + in + " -o " + dir.file("o.png") + " --key -1", "--key: '-1' is invalid"},
      {"map " + in + " " + in + " -o " + dir.file("o.png"),
       "several inputs need an output pattern with a frame number"},
      {"map " + in + " -o " + dir.file("o_%d_%d.png"), "use exactly one %d"},
      {"map " + in + " -o " + dir.file("o.jpg"), "unknown output format '.jpg'"},
      {"map " + in + " -o " + dir.file("o.png") + " --white bright",
       "--white: 'bright' is invalid (not a number; expected inf, max or a number > 0)"},
      {"frobnicate", "A subcommand is required"},
      {"map " + in + " -o " + dir.file("o.png") + " --key nan",
       "--key: 'nan' is invalid (not a number; expected a number > 0)"},
      {"map " + in + " " + in + " -o " + dir.file("o_%d.png") +
           " --first-frame 9223372036854775807",
       "--first-frame: 2 frames from there pass the largest frame number; at most "
       "9223372036854775805"},
      {"map " + in + " -o ''", "--output: '' is invalid (is empty; expected a path)"},
  };
  for (const Case& c : cases) {
    const auto r = test::run(hdrtm(c.args));
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.output.rfind("hdrtm: usage error: ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find("(see hdrtm --help)"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("o.png")));
  }
}

TEST(HdrtmCli, VersionPrintsTheVersionAndSucceeds) {
  const auto r = test::run(hdrtm("--version"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, std::string(HDRSHIM_VERSION) + "\n");
}

// The defects of issue 12: each was exit 1 (or accepted), each is a usage error now.
TEST(HdrtmCli, OutOfRangeValuesAreUsageErrors) {
  const std::string map = "map /nonexistent/in.exr -o /nonexistent/out.png ";
  const std::pair<std::string, std::string> cases[] = {
      {"--key inf", "--key: 'inf' is invalid (must be finite; expected a number > 0)"},
      {"--epsilon inf", "--epsilon: 'inf' is invalid (must be finite; expected a number > 0)"},
      {"--dt-max 0", "--dt-max: '0' is invalid (out of range; expected seconds > 0, or inf)"},
      {"--dt-max nan", "--dt-max: 'nan' is invalid (not a number"},
      {"--first-frame -5",
       "--first-frame: '-5' is invalid (out of range; expected an integer from 0 to "
       "9223372036854775807)"},
      {"--first-frame 99999999999999999999", "--first-frame: '99999999999999999999' is invalid"},
      {"--first-frame 1.5", "--first-frame: '1.5' is invalid (not an integer"},
      {"--dt inf", "--dt: 'inf' is invalid (must be finite; expected seconds >= 0)"},
      {"--key ' 1'", "--key: ' 1' is invalid (contains white space"},
      {"--key 0x1p3", "--key: '0x1p3' is invalid (not a number"},
      {"--key 1e999", "--key: '1e999' is invalid (out of the range of a double"},
      {"--white 1e999", "--white: '1e999' is invalid (out of the range of a double"},
      {"--json ''", "--json: '' is invalid (is empty"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = test::run(hdrtm(map + args));
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find("hdrtm: usage error: " + message), std::string::npos)
        << args << ": " << r.output;
  }
  // A sequence's frame numbers and pattern are the command line's too.
  const auto sequence = test::run(hdrtm("map /nonexistent/a.exr /nonexistent/b.exr -o out.png"));
  EXPECT_EQ(sequence.exit_code, 2) << sequence.output;
}

// Every command's own options, in the same grammar; checked before any work (no GPU, no file).
TEST(HdrtmCli, EveryCommandsOptionsRefuseBadValues) {
  const std::pair<std::string, std::string> cases[] = {
      {"bench --frames 3.0",
       "--frames: '3.0' is invalid (not an integer; expected an integer "
       "from 1 to 1000)"},
      {"bench --frames ' 3'", "--frames: ' 3' is invalid (contains white space"},
      {"bench --repeat 0",
       "--repeat: '0' is invalid (out of range; expected an integer from 1 "
       "to 100)"},
      {"bench --size ' 5x5'", "--size: ' 5x5' is invalid (contains white space"},
      {"bench --size 5x+5", "--size: '5x+5' is invalid (not WxH"},
      {"bench --zones 9", "--zones: '9' is invalid (out of range; expected 0..8 or auto)"},
      {"bench --precision fp8", "--precision: 'fp8' is invalid (not one of the choices"},
      {"bench --json ''", "--json: '' is invalid (is empty"},
      {"bench --statistics 2", "--statistics: '2' is invalid (not one of the choices"},
      {"report " + image("city") + " --out r --blur box",
       "--blur: 'box' is invalid (not one of the choices"},
      {"report " + image("city") + " --out ''", "--out: '' is invalid (is empty"},
      {"accuracy /n --zones auto",
       "--zones: 'auto' is invalid (accuracy compares fixed counts, 0..8; 0 means 8)"},
      {"accuracy /n --zones ' 3'", "--zones: ' 3' is invalid (contains white space"},
      {"accuracy /n --blur box", "--blur: 'box' is invalid"},
      {"stats /n --delta inf", "--delta: 'inf' is invalid (must be finite; expected a number > 0)"},
      {"compare /n /m --border 1e10", "--border: '1e10' is invalid (not an integer"},
      {"compare /n /m --border -1", "--border: '-1' is invalid (out of range"},
      {"compare /n /m --floor inf", "--floor: 'inf' is invalid (must be finite"},
      {"compare /n /m --floor 0x10", "--floor: '0x10' is invalid (not a number"},
      {"compare /n /m --json ''", "--json: '' is invalid (is empty"},
      {"convert /n -o ''", "--output: '' is invalid (is empty"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = test::run(hdrtm(args));
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find("hdrtm: usage error: " + message), std::string::npos)
        << args << ": " << r.output;
  }
}

TEST(HdrtmParameters, PrintsEveryRowOfTheTable) {
  const auto r = test::run(hdrtm("parameters"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const tonemap::Parameter& p : tonemap::parameters())
    EXPECT_NE(r.output.find("| " + std::string(p.name) + " |"), std::string::npos) << p.name;
}

TEST(HdrtmMap, EveryBadInputClassNamesTheFileAndExitsWithOne) {
  test::TempDir dir;
  const std::string studio = test::read_text(test::data_path("hdr/studio.exr"));
  test::write_text(dir.file("trunc.exr"), studio.substr(0, 5000));
  test::write_text(dir.file("corrupt.exr"),
                   studio.substr(0, 400) + std::string(studio.size() - 400, 'x'));
  test::write_text(dir.file("empty.exr"), "");
  test::write_text(dir.file("text.hdr"), "hello");
  test::write_text(dir.file("zero.pfm"), "PF\n0 4\n-1.0\n");
  test::write_text(dir.file("huge.pfm"), "PF\n40000 4\n-1.0\n");
  test::write_exr_channels(dir.file("channels.exr"), 4, 4, {"R", "G", "Z"});
  ASSERT_EQ(
      test::run(hdrtm("convert " + image("studio") + " -o " + dir.file("full.hdr"))).exit_code, 0);
  const std::string hdr = test::read_text(dir.file("full.hdr"));
  test::write_text(dir.file("cut.hdr"), hdr.substr(0, hdr.size() / 2));
  test::write_text(dir.file("out.png"), "keep me");
  const std::pair<std::string, std::string> cases[] = {
      {"missing.exr", "cannot open the file: No such file or directory"},
      {"trunc.exr", "cannot read OpenEXR file"},
      {"corrupt.exr", "cannot read OpenEXR file"},
      {"empty.exr", "the file is empty"},
      {"text.hdr", "unrecognised image format"},
      {"zero.pfm", "invalid image size 0x4"},
      {"huge.pfm", "image size 40000x4 exceeds the limit of 32768 pixels a side"},
      {"channels.exr", "unsupported channel layout (channels: G, R, Z)"},
      {"cut.hdr", "truncated Radiance .hdr file"},
  };
  for (const auto& [name, problem] : cases) {
    const std::string in = dir.file(name);
    const auto r = test::run(hdrtm("map " + test::quote(in) + " -o " + dir.file("out.png")));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_EQ(r.output.rfind("hdrtm: error: " + in + ": " + problem, 0), 0u) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_EQ(test::read_text(dir.file("out.png")), "keep me");
  }
}

TEST(HdrtmCompare, ReportsTheMetricsAsJson) {
  test::TempDir dir;
  ASSERT_EQ(test::run(hdrtm("map " + image("city") + " -o " + dir.file("a.exr"))).exit_code, 0);
  ASSERT_EQ(test::run(hdrtm("map " + image("city") + " -o " + dir.file("b.exr") + " --key 0.185"))
                .exit_code,
            0);
  const auto same = test::run(hdrtm("compare " + dir.file("a.exr") + " " + dir.file("a.exr") +
                                    " --json " + dir.file("same.json")));
  ASSERT_EQ(same.exit_code, 0) << same.output;
  const nlohmann::json s = json_file(dir.file("same.json"));
  EXPECT_EQ(s["rms_percent"], 0.0);
  EXPECT_TRUE(s["psnr_db"].is_null());  // identical: +inf
  const auto diff = test::run(hdrtm("compare " + dir.file("a.exr") + " " + dir.file("b.exr") +
                                    " --json " + dir.file("d.json")));
  ASSERT_EQ(diff.exit_code, 0) << diff.output;
  const nlohmann::json d = json_file(dir.file("d.json"));
  for (const char* key : {"rms_percent", "mean_percent", "max_abs", "psnr_db"})
    EXPECT_TRUE(d[key].is_number()) << key;
  EXPECT_GT(d["rms_percent"].get<double>(), 0.1);
  EXPECT_LT(d["rms_percent"].get<double>(),
            3.0);  // a 2.8 % brighter key moves mid-tones by < 2.8 %
  const auto mismatch =
      test::run(hdrtm("compare " + dir.file("a.exr") + " " + image("studio") + " --border 600"));
  EXPECT_EQ(mismatch.exit_code, 1);
}

TEST(HdrtmStats, CountsAndRanges) {
  test::TempDir dir;
  tonemap::Image img(4, 1, 3, 1.0f);
  img.at(0, 0, 0) = NAN;
  img.at(1, 0, 1) = -2.0f;
  img.at(2, 0, 2) = INFINITY;
  tonemap::write_exr(dir.file("bad.exr"), img);
  const auto r = test::run(hdrtm("stats " + dir.file("bad.exr") + " --json " + dir.file("s.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = json_file(dir.file("s.json"));
  EXPECT_EQ(j["nan_pixels"], 1);
  EXPECT_EQ(j["negative_pixels"], 1);
  EXPECT_EQ(j["infinite_pixels"], 1);
  EXPECT_EQ(j["width"], 4);
}

TEST(HdrtmConvert, ClampsNegativesForPeers) {
  test::TempDir dir;
  const auto r = test::run(
      hdrtm("convert " + image("interior") + " -o " + dir.file("i.pfm") + " --clamp-negative"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const tonemap::Image out = tonemap::read_image(dir.file("i.pfm"));
  const tonemap::Image in = tonemap::read_image(test::data_path("hdr/interior.exr"));
  size_t clamped = 0;
  for (size_t i = 0; i < in.data.size(); ++i) {
    EXPECT_EQ(out.data[i], std::max(in.data[i], 0.0f));
    clamped += in.data[i] < 0;
  }
  EXPECT_GT(clamped, 0u);
  EXPECT_NE(r.output.find(std::to_string(clamped) + " negative samples set to 0"),
            std::string::npos)
      << r.output;
}

// --operator: the written .pfm is the library's OperatorFrames result for the same options,
// and each refusal is a usage error (exit 2) naming the option.
TEST(HdrtmMapOperator, WritesTheOperatorFramesResult) {
  test::TempDir dir;
  const auto r = test::run(hdrtm("map " + image("studio") + " -o " + dir.file("d.pfm") +
                                 " --operator drago03 --drago03-bias 0.7 --samples 4096 "
                                 "--segments 16 --json " +
                                 dir.file("d.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  tonemap::OperatorFrameOptions options;
  options.sampling.samples = 4096;
  options.segments = 16;
  tonemap::OperatorFrames frames(
      tonemap::operators::make_operator("drago03", {{"drago03-bias", 0.7}}), options);
  const tonemap::ImageD expected =
      frames.process(tonemap::read_image(test::data_path("hdr/studio.exr")), 0.0, true).image;
  const tonemap::Image written = tonemap::read_image(dir.file("d.pfm"));
  ASSERT_EQ(written.data.size(), expected.data.size());
  for (size_t i = 0; i < expected.data.size(); ++i) {
    ASSERT_EQ(written.data[i], static_cast<float>(expected.data[i])) << i;
  }
  const nlohmann::json j = json_file(dir.file("d.json"));
  EXPECT_EQ(j["operator"]["name"], "drago03");
  EXPECT_EQ(j["operator"]["samples"], 4096);
  EXPECT_EQ(j["frames"][0]["curve"]["display"].size(), 17u);
}

// --operator reinhard, the shim's word for Reinhard's operator, is map without --operator.
TEST(HdrtmMapOperator, ReinhardIsReinhardsOperatorAsWithout) {
  test::TempDir dir;
  for (const std::string& args : {std::string(), std::string(" --operator reinhard")}) {
    const auto r = test::run(hdrtm("map " + image("studio") + " -o " +
                                   dir.file(args.empty() ? "a.pfm" : "b.pfm") + args));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(test::read_text(dir.file("a.pfm")), test::read_text(dir.file("b.pfm")));
}

TEST(HdrtmMapOperator, RefusalsAreUsageErrors) {
  test::TempDir dir;
  const std::string out = " -o " + dir.file("x.png");
  const std::pair<std::string, std::string> cases[] = {
      {" --operator drago03 --drago03-bias 2",
       "--drago03-bias: '2' is invalid (out of range; expected a number in [0.5, 1])"},
      {" --operator drago03 --ward97-bins 20", "--ward97-bins is not a parameter of drago03"},
      {" --sampling exact", "--sampling needs --operator"},
      {" --operator mantiuk06", "--operator"},
      {" --operator reinhard --drago03-bias 0.7",
       "--drago03-bias needs --operator (one of the global operators, not reinhard)"},
      {" --operator ward97 --samples 100", "--samples"},
      {" --operator ward97 --backend gpu --sampling exact",
       "--sampling exact runs the operator on every pixel, which only the CPU does; with "
       "--backend gpu take halton, downsample or random"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = test::run(hdrtm("map " + image("studio") + out + args));
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
  }
}

// --operator with --backend gpu: the pipeline's sampled stage against the CPU twin (map's
// default path, OperatorFrames) on a real image. Both fit the operator's curve to samples at
// the same boxes (Sampler::plan); the GPU gathers them in float, reads its log-average, mean
// and range over every pixel where the twin reads the samples, and evaluates the curve in
// float through a 4096-point table read linearly in Ld (its own error below 1e-5 relative,
// tests/gpu/sampled_operator_test.cpp). The differences are in 8-bit sRGB codes (not rounded)
// of the display values clamped to [0, 1]. Measured on llvmpipe (the test prints them):
// largest 0.127 codes (pattanaik00; 0.026 ward97, 0.012 reinhard02, <= 0.008 the others),
// mean at most 1.8e-4 codes (ward97); the bounds are about 3 times the largest of each.
class HdrtmGpuOperator : public testing::TestWithParam<std::string> {};

TEST_P(HdrtmGpuOperator, GpuOperatorIsTheCpuTwin) {
  test::TempDir dir;
  const std::string args = " --operator " + GetParam() + " --samples 4096";
  const auto cpu = test::run(hdrtm("map " + image("sunrise") + " -o " + dir.file("c.pfm") + args));
  ASSERT_EQ(cpu.exit_code, 0) << cpu.output;
  const auto gpu = test::run(hdrtm("map " + image("sunrise") + " -o " + dir.file("g.pfm") + args +
                                   " --backend gpu --json " + dir.file("g.json")));
  ASSERT_EQ(gpu.exit_code, 0) << gpu.output;
  EXPECT_NE(gpu.output.find(GetParam() + " halton on the GPU (4096 samples"), std::string::npos)
      << gpu.output;
  const tonemap::Image c = tonemap::read_image(dir.file("c.pfm"));
  const tonemap::Image g = tonemap::read_image(dir.file("g.pfm"));
  ASSERT_EQ(c.data.size(), g.data.size());
  double worst = 0, sum = 0;
  for (size_t i = 0; i < c.data.size(); ++i) {
    if (c.channels == 4 && i % 4 == 3) continue;
    const auto code = [](float v) {
      return 255.0 * tonemap::srgb_encode(std::clamp(static_cast<double>(v), 0.0, 1.0));
    };
    const double d = std::abs(code(c.data[i]) - code(g.data[i]));
    worst = std::max(worst, d);
    sum += d;
  }
  const double mean = sum / static_cast<double>(c.data.size());
  std::cout << GetParam() << ": GPU - CPU twin, largest " << worst << " codes, mean " << mean
            << " codes\n";
  EXPECT_LE(worst, kGpuOperatorWorstCodes) << GetParam();
  EXPECT_LE(mean, kGpuOperatorMeanCodes) << GetParam();
  const nlohmann::json j = json_file(dir.file("g.json"));
  EXPECT_EQ(j["operator"]["name"], GetParam());
  EXPECT_FALSE(j["frames"][0]["curve"]["display"].empty());
}

std::vector<std::string> operator_names() {
  std::vector<std::string> names;
  for (const auto& info : tonemap::operators::operator_list()) names.emplace_back(info.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(EveryOperator, HdrtmGpuOperator, testing::ValuesIn(operator_names()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
