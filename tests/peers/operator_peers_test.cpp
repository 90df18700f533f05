// Our exact operators against Debian's pfstmo (pfstools 2.2) on the five real images: drago03
// and pattanaik00 (docs/operators.md, "Beside pfstmo" explains each difference, and why
// reinhard05 is not among them).
// The inputs are the images' luminance as grey RGB (R = G = B = Lw), black pixels lifted to the
// image's darkest non-black luminance: pfstmo maps colour per channel (pattanaik00)
// or divides by Y (drago03: NaN where Y = 0), ours maps luminance and recovers colour, and on
// grey frames without black pixels the two mean the same curve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "test_support.hpp"
#include "tonemap/io.hpp"
#include "tonemap/operators.hpp"
#include "tonemap/reference.hpp"

namespace {

namespace ops = tonemap::operators;

struct Agreement {
  double max_relative = 0.0;  // |ours - pfstmo| / max(pfstmo, 1e-3)
  double rms_relative = 0.0;
};

class OperatorPeers : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (!test::have_program("pfstmo_drago03")) GTEST_SKIP() << "pfstmo missing: run scripts/setup";
    dir_ =
        std::filesystem::temp_directory_path() / ("operator_peers_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    const tonemap::Image image =
        tonemap::read_image(test::data_path(std::string("hdr/") + GetParam()));
    luminance_ = tonemap::luminance(image);
    double darkest = std::numeric_limits<double>::infinity();
    for (double l : luminance_.data) {
      if (l > 0) darkest = std::min(darkest, l);
    }
    tonemap::Image grey(image.width, image.height, 3);
    for (size_t i = 0; i < luminance_.data.size(); ++i) {
      // Through float, as pfstmo reads it.
      const float l = static_cast<float>(std::max(luminance_.data[i], darkest));
      luminance_.data[i] = l;
      for (int c = 0; c < 3; ++c) grey.pixel(i)[c] = l;
    }
    input_ = (dir_ / "grey.pfm").string();
    tonemap::write_pfm(input_, grey);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // pfstmo's output luminance (R; the frame is grey) against ours for the same frame.
  // `log_average` > 0 replaces the frame's own (pfstmo's float sum, below).
  Agreement compare(const std::string& tmo, ops::GlobalOperator& op, double delta,
                    double log_average = 0.0) {
    const std::string output = (dir_ / "out.pfm").string();
    const test::CommandResult r = test::run("pfsin " + test::quote(input_) + " | " + tmo +
                                            " | pfsout " + test::quote(output));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const tonemap::Image theirs = tonemap::read_pfm(output);
    ops::FrameStatistics stats = ops::frame_statistics(luminance_.data, delta);
    if (log_average > 0) stats.log_average = log_average;
    op.prepare(stats, 0.0, true);
    Agreement a;
    double squares = 0.0;
    for (size_t i = 0; i < luminance_.data.size(); ++i) {
      // As a display shows it: on sunrise (about 1e6:1) Eq. 4 passes 1 by up to 1.8e-4 just
      // below L_max in pfstmo's output; ours stops at the display's white.
      const double t = std::min<double>(theirs.pixel(i)[1], 1.0);
      const double ours = op.display(luminance_.data[i]);
      const double relative = std::abs(ours - t) / std::max(t, 1e-3);
      a.max_relative = std::max(a.max_relative, relative);
      squares += relative * relative;
    }
    a.rms_relative = std::sqrt(squares / static_cast<double>(luminance_.data.size()));
    std::printf("%s %s: max %.3g, rms %.3g\n", GetParam(), tmo.c_str(), a.max_relative,
                a.rms_relative);
    return a;
  }

  std::filesystem::path dir_;
  std::string input_;
  tonemap::Plane luminance_;
};

// pfstmo_drago03 sums the 524288 logs of its log-average in a float, one after the other: on
// studio that average comes out 0.29 % below the exact one (ours: compensated, in double), which
// moves every display value by up to 0.26 %. Given pfstmo's own average, the curves agree to
// float rounding; given ours, within the error of that sum.
float pfstmo_float_log_average(const tonemap::Plane& luminance) {
  float sum = 0.0f;
  for (double l : luminance.data) sum += std::log(static_cast<float>(l) + 1e-4f);
  return std::exp(sum / static_cast<float>(luminance.data.size()));
}

TEST_P(OperatorPeers, Drago03MatchesPfstmoToFloatRounding) {
  // pfstmo's log-average guard is 1e-4 (ours 1e-5 by default: --delta).
  auto op = ops::make_operator("drago03", {});
  const Agreement a = compare("pfstmo_drago03", *op, 1e-4, pfstmo_float_log_average(luminance_));
  EXPECT_LT(a.max_relative, 1e-4);
  const Agreement exact = compare("pfstmo_drago03", *op, 1e-4);
  EXPECT_LT(exact.max_relative, 4e-3);
}

TEST_P(OperatorPeers, Pattanaik00MatchesPfstmoToFloatRounding) {
  // pfstmo starts adapted to 5 times its log-average (exp(mean log(Y + 1e-4)) - 1e-4), ours
  // to the log-average: both are given the same adaptation luminance, ours.
  auto op = ops::make_operator("pattanaik00", {});
  const double g = ops::frame_statistics(luminance_.data, 1e-5).log_average;
  char adaptation[64];
  std::snprintf(adaptation, sizeof adaptation, "%.9g", g);
  const Agreement a = compare(
      std::string("pfstmo_pattanaik00 --cone ") + adaptation + " --rod " + adaptation, *op, 1e-5);
  EXPECT_LT(a.max_relative, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(RealImages, OperatorPeers,
                         ::testing::Values("city.exr", "forest.exr", "interior.exr", "studio.exr",
                                           "sunrise.exr"),
                         [](const auto& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });

// Debian's pfstmo_reinhard05 on a three-level grey frame (1, 10, 100 in equal thirds), light
// adaptation 1, no chromatic adaptation: the paper's equations (k = 1/2, m = 0.3 + 0.7 / 2^1.4)
// give V(L) = 1 / (1 + L^(m - 1)), normalised to [0, 1] over the frame, 0.607 for L = 10;
// ours gives that, pfstmo 0.327 (docs/operators.md, "Beside pfstmo": why it is not compared).
TEST(OperatorPeers3, Reinhard05DiffersFromItsEquations) {
  if (!test::have_program("pfstmo_reinhard05")) GTEST_SKIP() << "pfstmo missing";
  test::TempDir dir;
  tonemap::Image grey(30, 3, 3);
  std::vector<double> l;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 30; ++x) {
      const float v = y == 0 ? 1.0f : y == 1 ? 10.0f : 100.0f;
      for (int c = 0; c < 3; ++c) grey.at(x, y, c) = v;
      l.push_back(v);
    }
  }
  tonemap::write_pfm(dir.file("in.pfm"), grey);
  const test::CommandResult r =
      test::run("pfsin " + test::quote(dir.file("in.pfm")) +
                " | pfstmo_reinhard05 -c 0 -l 1 | pfsout " + test::quote(dir.file("out.pfm")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double theirs = tonemap::read_pfm(dir.file("out.pfm")).at(0, 1, 1);
  const double m = 0.3 + 0.7 * std::pow(0.5, 1.4);
  const auto v = [m](double x) { return 1.0 / (1.0 + std::pow(x, m - 1.0)); };
  const double paper = (v(10.0) - v(1.0)) / (v(100.0) - v(1.0));
  auto op = ops::make_operator("reinhard05", {{"reinhard05-light", 1.0}});
  op->prepare(ops::frame_statistics(l, 2.3e-5), 0.0, true);
  EXPECT_NEAR(op->display(10.0), paper, 1e-5);  // delta 2.3e-5 moves k by 1e-6
  std::printf("reinhard05 at 10: paper %.4f, ours %.4f, pfstmo %.4f\n", paper, op->display(10.0),
              theirs);
  EXPECT_GT(std::abs(theirs - paper), 0.1) << "pfstmo now agrees: compare it on the real images";
}

}  // namespace
