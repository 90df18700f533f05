// tools/tm_example, the tm* API's example program, checked against the CPU reference: the
// statistics it prints follow the reference's log-average and adaptation of its scene, and
// its last tone-mapped frame is the reference's.
#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "tonemap/adaptation.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace {

constexpr int kWidth = 320, kHeight = 240, kFrames = 60, kLightsOn = 10;
constexpr double kDt = 1.0 / 30.0;

// The example's scene, as its header describes it: a grey background of `level` and a 60x40
// window at (100, 80) from the bottom-left corner of (10, 9, 8) x level.
tonemap::Image scene(float level) {
  tonemap::Image image(kWidth, kHeight, 3, level);
  for (int y = kHeight - 80 - 40; y < kHeight - 80; ++y) {  // image rows run top-down
    for (int x = 100; x < 160; ++x) {
      image.at(x, y, 0) = 10.0f * level;
      image.at(x, y, 1) = 9.0f * level;
      image.at(x, y, 2) = 8.0f * level;
    }
  }
  return image;
}

float level_of(int frame) {
  return frame < kLightsOn ? 0.01f : 10.0f;
}

struct Statistics {
  double log_average, adapted;
};

// The reference's statistics of every frame: its log-average (Eq. 1), and the adapted
// luminance it is shown with, the adaptation fed each frame's log-average every kDt.
std::vector<Statistics> reference_statistics() {
  const tonemap::ToneMapParams params;
  tonemap::Adaptation adaptation;
  std::vector<Statistics> out;
  for (int f = 0; f < kFrames; ++f) {
    const double log_average =
        tonemap::log_average(tonemap::luminance(scene(level_of(f))), params.delta);
    out.push_back({log_average, adaptation.update(log_average, kDt)});
  }
  return out;
}

struct Printed {
  int frame;
  Statistics statistics;
};

std::vector<Printed> parse(const std::string& output) {
  std::vector<Printed> out;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    Printed p{};
    if (std::sscanf(line.c_str(), "frame %d: log-average %lf, adapted %lf", &p.frame,
                    &p.statistics.log_average, &p.statistics.adapted) == 3)
      out.push_back(p);
  }
  return out;
}

// Four significant digits printed (5e-4 relative at worst) of values from fp16 colours
// (2^-12 relative each): 1e-3 relative.
bool close(double printed, double expected) {
  return std::abs(printed - expected) <= 1e-3 * std::abs(expected);
}

TEST(TmExample, PrintedStatisticsFollowTheReferenceAdaptation) {
  test::TempDir dir;
  const auto r = test::run(test::quote(TM_EXAMPLE_PATH) + " " + test::quote(dir.file("r.png")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<Printed> printed = parse(r.output);
  ASSERT_EQ(printed.size(), static_cast<size_t>(kFrames / 5)) << r.output;
  const std::vector<Statistics> expected = reference_statistics();
  // Statistics reach the CPU without a stall: each printed pair is that of the frame just
  // compressed or of one of the two before (none before the first has arrived: zeros).
  for (const Printed& p : printed) {
    bool matched = false;
    for (int k = p.frame - 2; k <= p.frame && !matched; ++k) {
      matched = k < 0 ? p.statistics.log_average == 0 && p.statistics.adapted == 0
                      : close(p.statistics.log_average, expected[k].log_average) &&
                            close(p.statistics.adapted, expected[k].adapted);
    }
    const Statistics& before = expected[std::max(p.frame - 1, 0)];
    EXPECT_TRUE(matched) << "frame " << p.frame << ": log-average " << p.statistics.log_average
                         << ", adapted " << p.statistics.adapted << "; the reference's frame "
                         << p.frame - 1 << ": " << before.log_average << ", " << before.adapted;
  }
  // The lights came on: the eye adapts over a few frames, not at once (tau_up = 0.1 s).
  EXPECT_LT(expected[kLightsOn + 2].adapted, 0.1 * expected.back().adapted);
  EXPECT_TRUE(close(expected.back().adapted, expected.back().log_average));

  // The last frame, 4 zones, adapted to its own log-average by now: the reference's to one
  // 8-bit step (GPU float against CPU double at rounding boundaries).
  tonemap::ToneMapParams params;
  params.zones = 4;
  const double key = expected.back().adapted;
  const tonemap::Image8 reference = tonemap::encode_srgb8(
      tonemap::tone_map(scene(level_of(kFrames - 1)), params, [key](double) { return key; }).image);
  int width = 0, height = 0, channels = 0;
  unsigned char* result = stbi_load(dir.file("r.png").c_str(), &width, &height, &channels, 3);
  ASSERT_NE(result, nullptr) << "tm_example wrote no PNG";
  EXPECT_EQ(width, kWidth);
  EXPECT_EQ(height, kHeight);
  int worst = 0;
  for (size_t i = 0; i < reference.pixels() && width == kWidth && height == kHeight; ++i) {
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(reference.pixel(i)[c] - result[i * 3 + c]));
  }
  stbi_image_free(result);
  EXPECT_LE(worst, 1);
}

TEST(TmExample, MoreThanOneArgumentIsAUsageError) {
  EXPECT_EQ(test::run(test::quote(TM_EXAMPLE_PATH) + " a b").exit_code, 2);
}

}  // namespace
