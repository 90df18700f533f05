// The global operators (tonemap/reference/operators/): points of each curve in closed form,
// derived by hand from the papers' equations, the contract every operator keeps (monotone,
// finite, 0 at 0) and the parameters' checks.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "tonemap/operators.hpp"

namespace {

namespace ops = tonemap::operators;

// A frame of these luminances, with the statistics of delta = 0 (exact logs) unless given.
struct Frame {
  std::vector<double> l;
  ops::FrameStatistics stats;
  explicit Frame(std::vector<double> values, double delta = 0.0) : l(std::move(values)) {
    stats = ops::frame_statistics(l, delta);
  }
};

double curve_at(const std::string& name, const Frame& f, double lw,
                const ops::OperatorValues& v = {}, const tonemap::ToneMapParams& r = {}) {
  auto op = ops::make_operator(name, v, r);
  op->prepare(f.stats, 0.0, true);
  return op->display(lw);
}

TEST(FrameStatistics, OfKnownLuminances) {
  const Frame f({0.0, 1.0, 100.0, 10.0});
  EXPECT_EQ(f.stats.min, 0.0);
  EXPECT_EQ(f.stats.min_positive, 1.0);
  EXPECT_EQ(f.stats.max, 100.0);
  EXPECT_DOUBLE_EQ(f.stats.mean, 27.75);
  const Frame g({1.0, 100.0}, 0.0);
  EXPECT_DOUBLE_EQ(g.stats.log_average, 10.0);
}

TEST(Reinhard02, IsTheExistingGlobalOperator) {
  // At the log-average L = key: Ld = a / (1 + a); with white = max the largest maps to 1.
  const Frame f({1.0, 100.0});
  EXPECT_DOUBLE_EQ(curve_at("reinhard02", f, 10.0), 0.18 / 1.18);
  tonemap::ToneMapParams p;
  p.white = tonemap::White::parse("max");
  EXPECT_DOUBLE_EQ(curve_at("reinhard02", f, 100.0, {}, p), 1.0);
}

TEST(Drago03, ClosedFormPoints) {
  const Frame f({1.0, 9.0});  // log-average 3, L_max / L_wa = 3
  // At L_max every bias gives ln(M + 1) / ln(10) / log10(M + 1) = 1 (Eq. 4).
  EXPECT_NEAR(curve_at("drago03", f, 9.0), 1.0, 1e-15);
  EXPECT_NEAR(curve_at("drago03", f, 9.0, {{"drago03-bias", 0.6}}), 1.0, 1e-15);
  // b = 0.5: exponent 1; at Lw = 3 (l = 1): ln 2 / ln(2 + 8 / 3) / log10(4).
  EXPECT_NEAR(curve_at("drago03", f, 3.0, {{"drago03-bias", 0.5}}),
              0.6931471805599453 / 1.5404450409471488 / 0.6020599913279624, 1e-14);
  // A range of 1e12: Eq. 4 gives 1.11 at 1e11, more than the display's white; it shows 1.
  const Frame wide({1.0, 1e12}, 0.0);  // log-average 1e6, M = 1e6
  EXPECT_LT(curve_at("drago03", wide, 1e11), 1.0 + 1e-15);
  // Ld_max scales the whole curve by Ld_max / 100.
  EXPECT_NEAR(curve_at("drago03", f, 9.0, {{"drago03-ld-max", 80.0}}), 0.8, 1e-15);
}

TEST(Reinhard05, ClosedFormPoints) {
  // L in {1, 100}: log-average 10, k = (ln 100 - ln 10) / ln 100 = 1/2, m = 0.3 + 0.7 / 2^1.4.
  const Frame f({1.0, 100.0});
  const double m = 0.3 + 0.7 * std::pow(0.5, 1.4);
  // l = 1, f = 1: V(L) = 1 / (1 + L^(m - 1)), stretched so V(1) -> 0 and V(100) -> 1.
  const auto v = [m](double l) { return 1.0 / (1.0 + std::pow(l, m - 1.0)); };
  const double expected = (v(10.0) - v(1.0)) / (v(100.0) - v(1.0));
  EXPECT_NEAR(curve_at("reinhard05", f, 10.0, {{"reinhard05-light", 1.0}}), expected, 1e-14);
  EXPECT_NEAR(curve_at("reinhard05", f, 100.0), 1.0, 1e-15);
  EXPECT_NEAR(curve_at("reinhard05", f, 1.0), 0.0, 1e-15);
}

TEST(Ward97, LinearWhereTheFrameFitsTheDisplay) {
  // 1 .. 50 fits the display's 1 .. 100 cd/m2: L_d = L_dmax Lw / L_max.
  const Frame f({1.0, 5.0, 50.0});
  EXPECT_DOUBLE_EQ(curve_at("ward97", f, 5.0), 0.1);
  EXPECT_DOUBLE_EQ(curve_at("ward97", f, 50.0), 1.0);
}

TEST(Ward97, UniformLogHistogramIsNotTrimmed) {
  // 6 decades, uniform in log: each bin holds 1/100 of the samples, under the ceiling
  // (ln 1e6 / 100) / ln 100 = 3/100, so P is linear in log Lw and the middle (Lw = 1, P = 1/2)
  // maps to L_dmin^(1/2) L_dmax^(1/2) / L_dmax = 0.1.
  std::vector<double> l;
  for (int i = 0; i < 100000; ++i) l.push_back(std::pow(10.0, -3.0 + 6.0 * (i + 0.5) / 100000));
  l.push_back(1e-3);
  l.push_back(1e3);
  const Frame f(l);
  EXPECT_NEAR(curve_at("ward97", f, 1.0), 0.1, 1e-4);
  EXPECT_NEAR(curve_at("ward97", f, 1e3), 1.0, 1e-12);
  EXPECT_NEAR(curve_at("ward97", f, 1e-3), 0.01, 1e-12);
}

TEST(Ward97, CeilingTrimsAPeak) {
  // Half the samples in one bin: the naive histogram would give that bin half the display
  // range; the ceiling limits its slope to the linear map's (contrast at most 1:1).
  std::vector<double> l(1000, 1.0);
  for (int i = 0; i < 1000; ++i) l.push_back(std::pow(10.0, -3.0 + 6.0 * i / 999.0));
  const Frame f(l);
  auto op = ops::make_operator("ward97", {});
  op->prepare(f.stats, 0.0, true);
  const double bin = std::log(1e6) / 100.0;
  const double lo = std::log(op->display(std::exp(-bin * 0.5)));
  const double hi = std::log(op->display(std::exp(bin * 0.5)));
  // d log Ld / d log Lw <= 1, but for what the last pass leaves (the total shrinks after the
  // ceiling was taken from it, by at most the 2.5 % tolerance of the samples: 5 % of these).
  EXPECT_LE((hi - lo) / bin, 1.06);
  EXPECT_GT((hi - lo) / bin, 0.5);
}

TEST(Tumblin99, ClosedFormPoints) {
  // Every L = 1000 cd/m2: L_wa = 1000, gamma_w = 2.655 (above 100 cd/m2).
  const Frame f({1000.0, 1000.0});
  const double gamma_d = 1.855 + 0.4 * std::log10(20.0 + 2.3e-5);
  const double gamma_wd = 2.655 / (1.855 + 0.4 * std::log10(20.0));
  const double m = std::pow(100.0, (gamma_wd - 1.0) / 2.0);
  EXPECT_NEAR(curve_at("tumblin99", f, 1000.0), m * 20.0 / 100.0, 1e-14);
  // Ten times the luminance: 10^(gamma_w / gamma_d) times the display luminance.
  EXPECT_NEAR(curve_at("tumblin99", f, 10000.0) / curve_at("tumblin99", f, 1000.0),
              std::pow(10.0, 2.655 / gamma_d), 1e-12);
  // The calibration scale moves the adaptation with the pixels: the same curve for scale 10
  // on a frame ten times darker.
  const Frame dim({100.0, 100.0});
  EXPECT_NEAR(curve_at("tumblin99", dim, 100.0, {{"tumblin99-scale", 10.0}}),
              curve_at("tumblin99", f, 1000.0), 1e-14);
}

TEST(Pattanaik00, AVeryLongStepReachesTheSteadyState) {
  // The steady state of both ODEs is the fresh state: a frame 1e6 s after another gives the
  // curve of a fresh start on it (pfstmo's Euler bleaching diverges there).
  const Frame a({10.0, 1000.0});
  const Frame b({0.01, 1.0});
  auto op = ops::make_operator("pattanaik00", {});
  auto fresh = ops::make_operator("pattanaik00", {});
  op->prepare(a.stats, 0.0, true);
  op->prepare(b.stats, 1e6, false);  // 1e6 s: far beyond every time constant
  fresh->prepare(b.stats, 0.0, true);
  for (double lw : {0.01, 0.1, 1.0}) EXPECT_NEAR(op->display(lw), fresh->display(lw), 1e-12);
}

TEST(Pattanaik00, AdaptsMonotonicallyAndExactlyForEveryStep) {
  // From adapted to a bright frame, a dark frame for total time T in steps of dt: for each
  // dt/t0 from 1e-6 to 1e6 the display value of a fixed Lw moves monotonically towards the
  // dark-adapted one, stays in [0, 1], and the state after n steps of dt equals one step of
  // n dt (the update is the exact solution for a held frame).
  const Frame bright({100.0, 1000.0});
  const Frame dark({0.01, 0.1});
  auto adapted_dark = ops::make_operator("pattanaik00", {});
  adapted_dark->prepare(dark.stats, 0.0, true);
  for (double ratio = 1e-6; ratio <= 1e6; ratio *= 10.0) {
    const double dt = 0.080 * ratio;
    auto stepped = ops::make_operator("pattanaik00", {});
    auto once = ops::make_operator("pattanaik00", {});
    stepped->prepare(bright.stats, 0.0, true);
    once->prepare(bright.stats, 0.0, true);
    double previous = stepped->display(0.05);
    for (int i = 0; i < 10; ++i) {
      stepped->prepare(dark.stats, dt, false);
      const double now = stepped->display(0.05);
      ASSERT_TRUE(std::isfinite(now)) << "dt " << dt;
      ASSERT_GE(now, 0.0);
      ASSERT_LE(now, 1.0);
      ASSERT_GE(now, previous - 1e-12) << "dt " << dt << " step " << i;  // brightening
      previous = now;
    }
    once->prepare(dark.stats, 10 * dt, false);
    EXPECT_NEAR(stepped->display(0.05), once->display(0.05), 1e-9) << "dt " << dt;
    if (ratio >= 1e6) {
      EXPECT_NEAR(previous, adapted_dark->display(0.05), 1e-12);
    }
  }
}

TEST(Pattanaik00, ZeroOrNaNTimeStepLeavesTheState) {
  const Frame bright({100.0, 1000.0});
  const Frame dark({0.01, 0.1});
  auto op = ops::make_operator("pattanaik00", {});
  op->prepare(bright.stats, 0.0, true);
  const double before = op->display(50.0);
  op->prepare(dark.stats, 0.0, false);
  EXPECT_EQ(op->display(50.0), before);
  op->prepare(dark.stats, std::numeric_limits<double>::quiet_NaN(), false);
  EXPECT_EQ(op->display(50.0), before);
  op->prepare(dark.stats, -1.0, false);
  EXPECT_EQ(op->display(50.0), before);
}

TEST(Operators, EveryCurveIsMonotoneFiniteAndBlackAtZero) {
  std::vector<double> l;
  for (int i = 0; i <= 1000; ++i) l.push_back(std::pow(10.0, -4.0 + 8.0 * i / 1000.0));
  l.push_back(0.0);
  const Frame f(l, 1e-5);
  std::vector<std::pair<std::string, ops::OperatorValues>> cases;
  for (const ops::OperatorInfo& info : ops::operator_list())
    cases.push_back({std::string(info.name), {}});
  cases.push_back({"drago03", {{"drago03-bias", 0.5}}});
  cases.push_back({"drago03", {{"drago03-bias", 1.0}}});
  for (const auto& [name, values] : cases) {
    auto op = ops::make_operator(name, values);
    op->prepare(f.stats, 0.0, true);
    EXPECT_EQ(op->display(0.0), 0.0) << name;
    double previous = 0.0;
    // Beyond the frame's range too: a sampled frame's pixels may lie outside its samples'.
    for (double x = -8.0; x <= 40.0; x += 0.01) {
      const double d = op->display(std::pow(10.0, x));
      ASSERT_TRUE(std::isfinite(d) && d >= 0) << name << " at 1e" << x;
      ASSERT_GE(d, previous * (1 - 1e-12)) << name << " at 1e" << x;
      previous = d;
    }
    EXPECT_TRUE(std::isfinite(op->display(std::numeric_limits<double>::infinity()))) << name;
  }
}

TEST(Operators, BadValuesAreRefusedPrecisely) {
  const auto message = [](const std::string& name, const ops::OperatorValues& v) {
    try {
      ops::make_operator(name, v);
    } catch (const tonemap::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("drago03", {{"drago03-bias", 1.5}}),
            "--drago03-bias: 1.5 is invalid (out of range; expected a number in [0.5, 1])");
  EXPECT_EQ(message("reinhard05", {{"reinhard05-light", std::nan("")}}),
            "--reinhard05-light: nan is invalid (not a number; expected a number in [0, 1])");
  EXPECT_EQ(message("ward97", {{"ward97-bins", 10.5}}),
            "--ward97-bins: 10.5 is invalid (not an integer; expected an integer in [2, 100000])");
  EXPECT_EQ(message("ward97", {{"ward97-ld-min", 200.0}}),
            "--ward97-ld-min: 200 is invalid (must be below --ward97-ld-max, 100)");
  EXPECT_EQ(message("tumblin99", {{"tumblin99-c-max", 0.5}}),
            "--tumblin99-c-max: 0.5 is invalid (out of range; expected a number in [1, 1e+06])");
  EXPECT_EQ(message("drago03", {{"ward97-bins", 10.0}}),
            "--ward97-bins is not a parameter of drago03 (its own begin --drago03-)");
  EXPECT_EQ(message("mantiuk06", {}),
            "'mantiuk06' is not an operator; expected one of reinhard02, drago03, reinhard05, "
            "ward97, tumblin99, pattanaik00");
}

// docs/hdrtm.md's table of the operators' options has every parameter with its default and
// range as the registry has them, and docs/operators.md names every flag.
TEST(OperatorsDocs, EveryParameterIsDocumentedWithItsDefaultAndRange) {
  const std::string docs = std::string(TEST_DATA_DIR) + "/../../docs/";
  const auto read = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  const std::string hdrtm = read(docs + "hdrtm.md"), operators = read(docs + "operators.md");
  ASSERT_FALSE(hdrtm.empty());
  for (const ops::OperatorInfo& info : ops::operator_list()) {
    for (const ops::OperatorParameter& p : info.parameters) {
      const std::string flag = "--" + std::string(p.key);
      const size_t row = hdrtm.find("| `" + flag + " ");
      ASSERT_NE(row, std::string::npos) << flag << " is not in docs/hdrtm.md";
      const std::string line = hdrtm.substr(row, hdrtm.find('\n', row) - row);
      std::string range = p.bounds.text();
      if (range.rfind("in ", 0) == 0) range = range.substr(3);
      EXPECT_NE(line.find("| " + tonemap::shortest(p.fallback) + " | " + range + " |"),
                std::string::npos)
          << line;
      EXPECT_NE(operators.find("`" + flag + "`"), std::string::npos) << flag;
    }
  }
}

}  // namespace
