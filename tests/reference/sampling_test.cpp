// The sampling and fitting stages (tonemap/sampling.hpp, tonemap/curve.hpp) and a frame
// through them (tonemap/operator_frame.hpp): closed-form samples and curves, temporal reuse,
// and the sampled path against the exact operator on the real images at the defaults.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "test_support.hpp"
#include "tonemap/curve.hpp"
#include "tonemap/io.hpp"
#include "tonemap/operator_frame.hpp"
#include "tonemap/sampling.hpp"

namespace {

namespace sp = tonemap::sampling;

TEST(Halton, RadicalInverse) {
  EXPECT_EQ(sp::halton(1, 2), 0.5);
  EXPECT_EQ(sp::halton(2, 2), 0.25);
  EXPECT_EQ(sp::halton(3, 2), 0.75);
  EXPECT_DOUBLE_EQ(sp::halton(1, 3), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(sp::halton(5, 3), 2.0 / 3.0 + 1.0 / 9.0);  // 5 = 12 in base 3
}

TEST(Sampling, GridFollowsTheAspect) {
  const sp::Grid g = sp::sample_grid(1920, 1080, 4096);
  EXPECT_EQ(g.columns, 85);  // round(sqrt(4096 * 16 / 9))
  EXPECT_EQ(g.rows, 48);     // round(4096 / 85)
  const sp::Grid tiny = sp::sample_grid(3, 1, 4096);
  EXPECT_EQ(tiny.columns, 3);
  EXPECT_EQ(tiny.rows, 1);
}

tonemap::Plane cells(int w, int h) {
  tonemap::Plane p(w, h, 1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) p.at(x, y) = 1.0 + x + 1000.0 * y;
  }
  return p;
}

TEST(Sampling, DownsampleIsTheMeanOfEachCell) {
  // 32 x 16 pixels, 256 samples: a 23 x 11 grid; the first cell spans x 0 (32 / 23 < 2) and
  // y 0 (16 / 11 < 2): the pixel itself; the mean of a linear function is its centre's value.
  sp::SamplingParams params;
  params.strategy = sp::Strategy::Downsample;
  params.samples = 256;
  sp::Sampler sampler(params);
  const tonemap::Plane l = cells(64, 64);  // 16 x 16 grid of 4 x 4 cells
  const auto s = sampler.draw(l, true);
  ASSERT_EQ(s.size(), 256u);
  EXPECT_DOUBLE_EQ(s[0], 1.0 + 1.5 + 1000.0 * 1.5);
  EXPECT_DOUBLE_EQ(s[17], 1.0 + 5.5 + 1000.0 * 5.5);  // cell (1, 1)
}

TEST(Sampling, HaltonReadsTheHaltonPixels) {
  sp::SamplingParams params;
  params.samples = 256;
  sp::Sampler sampler(params);
  const tonemap::Plane l = cells(64, 64);
  const auto s = sampler.draw(l, true);
  ASSERT_EQ(s.size(), 256u);
  EXPECT_EQ(s[0], l.at(32, 21));  // (1/2, 1/3) of 64
  EXPECT_EQ(s[1], l.at(16, 42));  // (1/4, 2/3)
}

TEST(Sampling, RandomSamplesOneWindowPerStratum) {
  sp::SamplingParams params;
  params.strategy = sp::Strategy::Random;
  params.samples = 256;
  params.filter_radius = 0;
  sp::Sampler sampler(params);
  const tonemap::Plane l = cells(64, 64);
  const auto s = sampler.draw(l, true);
  for (size_t i = 0; i < s.size(); ++i) {
    const int x = static_cast<int>(std::fmod(s[i] - 1.0, 1000.0));
    const int y = static_cast<int>((s[i] - 1.0) / 1000.0);
    EXPECT_EQ(x / 4, static_cast<int>(i % 16)) << i;
    EXPECT_EQ(y / 4, static_cast<int>(i / 16)) << i;
  }
}

TEST(Sampling, TemporalReuseDrawsTheFractionAnew) {
  sp::SamplingParams params;
  params.samples = 1024;
  params.refresh = 0.125;
  sp::Sampler sampler(params);
  const tonemap::Plane a(64, 64, 1, 1.0), b(64, 64, 1, 2.0);
  sampler.draw(a, true);
  EXPECT_EQ(sampler.drawn_last(), 1024u);
  for (int frame = 1; frame <= 8; ++frame) {
    const auto s = sampler.draw(b, false);
    EXPECT_EQ(sampler.drawn_last(), 128u);
    size_t fresh = 0;
    for (double v : s) fresh += v == 2.0;
    EXPECT_EQ(fresh, 128u * frame);  // after 8 frames every sample is from b
  }
  sampler.draw(a, true);
  EXPECT_EQ(sampler.drawn_last(), 1024u);
}

TEST(Sampling, BadValuesAreRefusedPrecisely) {
  sp::SamplingParams p;
  p.samples = 100;
  EXPECT_THROW(
      {
        try {
          p.validate();
        } catch (const tonemap::ParameterError& e) {
          EXPECT_STREQ(e.what(),
                       "--samples: 100 is invalid (out of range; expected an integer from 256 "
                       "to 65536)");
          throw;
        }
      },
      tonemap::ParameterError);
  EXPECT_THROW(sp::strategy_named("sobol"), tonemap::ParameterError);
}

TEST(Curve, ExactOnAPiecewiseLinearFunctionInLogLog) {
  // g = ln(Ld + e) linear in x = ln Lw from (0, ln(0.1 + e)) to (2, ln(0.2 + e)), then to
  // (3, ln(0.5 + e)): 2 segments, the knot at x = 2 found among 1000 samples.
  const double e = tonemap::ToneCurve::kLogOffset;
  const auto g = [e](double x) {
    return x <= 2.0 ? std::log(0.1 + e) + (std::log(0.2 + e) - std::log(0.1 + e)) * x / 2.0
                    : std::log(0.2 + e) + (std::log(0.5 + e) - std::log(0.2 + e)) * (x - 2.0);
  };
  std::vector<double> w, d;
  for (int i = 0; i < 1000; ++i) {
    const double x = 3.0 * i / 999.0;
    w.push_back(std::exp(x));
    d.push_back(std::exp(g(x)) - e);
  }
  w.push_back(std::exp(2.0));
  d.push_back(0.2);
  const tonemap::ToneCurve c = tonemap::fit_curve(w, d, 2, 0.0);
  ASSERT_EQ(c.segments(), 2);
  EXPECT_NEAR(c.log_luminance[1], 2.0, 1e-15);
  // Halfway between the knots in x: the geometric mean of the offset values.
  EXPECT_NEAR(c.evaluate(std::exp(1.0)), std::sqrt((0.1 + e) * (0.2 + e)) - e, 1e-14);
  EXPECT_NEAR(c.evaluate(std::exp(2.5)), std::sqrt((0.2 + e) * (0.5 + e)) - e, 1e-14);
  // Outside the samples: linear in Lw down to display_at_zero, the last value above.
  EXPECT_NEAR(c.evaluate(0.5), 0.05, 1e-15);
  EXPECT_EQ(c.evaluate(0.0), 0.0);
  EXPECT_NEAR(c.evaluate(1e10), 0.5, 1e-14);
  const std::vector<double> table = c.uniform_table(4);  // ln Lw = 0, 1, 2, 3
  EXPECT_NEAR(table[1], std::sqrt((0.1 + e) * (0.2 + e)) - e, 1e-14);
  EXPECT_NEAR(table[3], 0.5, 1e-14);
}

TEST(Curve, ErrorDrivenKnotsGoWhereTheCurveBends) {
  // A smooth step in log luminance: with 4 segments the knots cluster around the step, and
  // the error falls as segments are added.
  std::vector<double> w, d;
  for (int i = 0; i < 4096; ++i) {
    const double x = -10.0 + 20.0 * i / 4095.0;
    w.push_back(std::exp(x));
    d.push_back(1.0 / (1.0 + std::exp(-3.0 * x)));
  }
  double previous = 1e9;
  for (int k : {4, 8, 16, 32}) {
    const tonemap::ToneCurve c = tonemap::fit_curve(w, d, k, 0.0);
    EXPECT_EQ(c.segments(), k);
    double worst = 0.0;
    for (size_t i = 0; i < w.size(); ++i)
      worst = std::max(worst, std::abs(c.evaluate(w[i]) - d[i]));
    EXPECT_LT(worst, previous);
    previous = worst;
    if (k == 4) {
      for (size_t i = 1; i + 1 < c.log_luminance.size(); ++i) {
        EXPECT_LT(std::abs(c.log_luminance[i]), 3.0) << "knot " << i;
      }
    }
  }
  // Knots spread evenly would leave h^2 / 8 max|f''| = 0.625^2 / 8 * 0.866 = 0.042 at 32.
  EXPECT_LT(previous, 0.01);
}

// The sampled path against the exact operator on the real images: the targets,
// <= 0.5 % mean and <= 1 % RMS of display values, >= 99 % of pixels within one 8-bit code.
tonemap::DisplayError sampled_error(const tonemap::Image& image, std::string_view op,
                                    sp::Strategy strategy) {
  tonemap::OperatorFrameOptions options;
  options.color = false;
  options.sampling.strategy = sp::Strategy::Exact;
  tonemap::OperatorFrames exact(tonemap::operators::make_operator(op, {}), options);
  const tonemap::Plane reference = exact.process(image, 0.0, true).display;
  options.sampling.strategy = strategy;
  tonemap::OperatorFrames sampled(tonemap::operators::make_operator(op, {}), options);
  return tonemap::display_error(reference, sampled.process(image, 0.0, true).display);
}

void expect_targets(const tonemap::DisplayError& e, const std::string& what) {
  EXPECT_LE(e.mean_percent, 0.5) << what;
  EXPECT_LE(e.rms_percent, 1.0) << what;
  EXPECT_GE(e.within_one_code, 0.99) << what;
}

const char* const kImages[] = {"city.exr", "forest.exr", "interior.exr", "studio.exr",
                               "sunrise.exr"};

TEST(OperatorFrame, DefaultsMeetTheTargetsOnTheRealImages) {
  // 16384 Halton samples, 32 segments, every operator.
  for (const char* name : kImages) {
    const tonemap::Image image = tonemap::read_image(test::data_path(std::string("hdr/") + name));
    for (const auto& info : tonemap::operators::operator_list()) {
      expect_targets(sampled_error(image, info.name, sp::Strategy::Halton),
                     std::string(name) + " " + std::string(info.name));
    }
  }
}

TEST(OperatorFrame, BoxFilteredSamplesMeetTheTargetsButForHistograms) {
  // Downsampling and filtered random sampling read means of blocks: the curves of operators
  // that read the frame's scalars meet the targets; ward97's histogram of block means is not
  // the pixels' (docs/operators.md: 10-34 % mean error), so it is not among them.
  for (const char* name : {"city.exr", "interior.exr"}) {
    const tonemap::Image image = tonemap::read_image(test::data_path(std::string("hdr/") + name));
    for (const auto& info : tonemap::operators::operator_list()) {
      if (info.name == "ward97") continue;
      for (sp::Strategy s : {sp::Strategy::Downsample, sp::Strategy::Random}) {
        expect_targets(sampled_error(image, info.name, s), std::string(name) + " " +
                                                               std::string(info.name) + " " +
                                                               std::string(sp::strategy_name(s)));
      }
    }
  }
}

// Temporal reuse on a static frame: with every Halton sample new each frame the curve moves a
// little (new points); with 1/8 new it moves less; downsampling reads the same cells and the
// curve does not move at all.
TEST(OperatorFrame, ReuseCalmsAStaticFrame) {
  const tonemap::Image full = tonemap::read_image(test::data_path("hdr/city.exr"));
  tonemap::Image image(256, 128, 3);
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 256; ++x) {
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = full.at(4 * x, 4 * y, c);
    }
  }
  const auto change = [&](sp::Strategy s, double refresh) {
    tonemap::OperatorFrameOptions options;
    options.color = false;
    options.sampling.strategy = s;
    options.sampling.samples = 1024;
    options.sampling.refresh = refresh;
    tonemap::OperatorFrames frames(tonemap::operators::make_operator("ward97", {}), options);
    double total = 0.0;
    std::vector<double> previous;
    for (int f = 0; f < 6; ++f) {
      frames.process(image, 1.0 / 30, f == 0);
      std::vector<double> now;
      for (int i = 0; i < 64; ++i) now.push_back(frames.display(std::pow(10.0, -3.0 + i / 10.0)));
      for (size_t i = 0; i < previous.size(); ++i) total += std::abs(now[i] - previous[i]);
      previous = now;
    }
    return total;
  };
  const double all_new = change(sp::Strategy::Halton, 1.0);
  const double eighth = change(sp::Strategy::Halton, 0.125);
  EXPECT_GT(all_new, 0.0);
  EXPECT_LT(eighth, 0.7 * all_new);
  EXPECT_EQ(change(sp::Strategy::Downsample, 1.0), 0.0);
}

}  // namespace
