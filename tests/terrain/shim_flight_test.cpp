// hdrterrain render under the shim, headless (OSMesa), on the sunward flight (camera_path.hpp):
// from a sunlit ridge, the sun behind, down into a valley facing the sun (the slopes seen face
// away from it), then up into the sun. The shim's per-frame statistics (HDRSHIM_STATS) must
// show the scene doing that (the frames' log-average falls and rises) and the adaptation
// following it: its adapted luminance is the adaptation law (tonemap::Adaptation) run over
// the frames' own log-averages.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "terrain/sky.hpp"
#include "terrain_test_support.hpp"
#include "tonemap/adaptation.hpp"

namespace {

struct Frame {
  double time, log_average, adapted, max_luminance;
};

std::vector<Frame> fly(const std::string& dir) {
  const terrain_test::Result built = terrain_test::run(
      "build --generate 513 --seed 5 --sun-azimuth 270 --sun-elevation 25 -o " + dir);
  EXPECT_EQ(built.code, 0) << built.output;
  const std::string stats = dir + "/frames.jsonl";
  const std::string command = std::string(LAUNCHER_PATH) +
                              " --dt 0.0166667 --precision fp32 --statistics all --stats " + stats +
                              " -- " + HDRTERRAIN_PATH + " render " + dir +
                              " --path sunward --frames 600 --width 128 --height 96 "
                              "--measure-every 0 > " +
                              dir + "/out.txt 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::vector<Frame> frames;
  std::ifstream in(stats);
  double t = 0;
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    t += j["dt"].get<double>();
    frames.push_back({t, j["log_average"].get<double>(), j["adapted_luminance"].get<double>(),
                      j["max_luminance"].get<double>()});
  }
  return frames;
}

// The mean of ln(log-average) over frames whose time is in [from, to), the last frame's
// adapted luminance there, the largest pixel's luminance.
struct Phase {
  double log_scene = 0, adapted = 0, brightest = 0;
};
Phase phase(const std::vector<Frame>& frames, double from, double to) {
  Phase p;
  int n = 0;
  for (const Frame& f : frames) {
    if (f.time < from || f.time >= to || f.log_average <= 0) continue;
    p.log_scene += std::log(f.log_average);
    p.adapted = f.adapted;
    p.brightest = std::max(p.brightest, f.max_luminance);
    ++n;
  }
  EXPECT_GT(n, 0);
  p.log_scene /= std::max(n, 1);
  return p;
}

}  // namespace

TEST(ShimFlight, AdaptationFollowsTheRidgeTheValleyAndTheSun) {
  const std::vector<Frame> frames = fly(terrain_test::temp_dir("shim-flight"));
  ASSERT_EQ(frames.size(), 600u);
  // The path's stretches (camera_path.cpp): the ridge until 3 s, the valley from 5.5 s until
  // the view rises, the sun coming into view towards 10 s.
  const Phase ridge = phase(frames, 1.0, 3.0), valley = phase(frames, 6.5, 8.3),
              sun = phase(frames, 9.5, 10.1);
  std::printf(
      "ln log-average: ridge %.3f, valley %.3f, sun %.3f; adapted %.4g, %.4g, %.4g; brightest "
      "%.4g, %.4g, %.4g\n",
      ridge.log_scene, valley.log_scene, sun.log_scene, ridge.adapted, valley.adapted, sun.adapted,
      ridge.brightest, valley.brightest, sun.brightest);
  // The scene: the valley, its slopes facing away from the sun, darker than the ridge by more
  // than 2 (2.5 measured; 1.6 with the sun behind the camera all the way), the sun's view
  // brighter than the valley by more than 1.5 (4.5); the sun's disc in view at its radiance
  // (terrain::Sky's, cd/m²: the shim's luminance weights are Rec. 709's, as sky.hpp's to 10⁻⁴)
  // only at the end.
  EXPECT_LT(valley.log_scene, ridge.log_scene - std::log(2.0));
  EXPECT_GT(sun.log_scene, valley.log_scene + std::log(1.5));
  terrain::SkyParams params;
  const double az = 270 * M_PI / 180, el = 25 * M_PI / 180;
  params.sun_direction = {std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
  const double disc = terrain::Sky(params).sun_luminance();
  EXPECT_NEAR(sun.brightest / disc, 1.0, 1e-3);
  EXPECT_LT(std::max(ridge.brightest, valley.brightest), 1e-3 * disc);
  // The adaptation: down into the valley, up into the sun, each most of the scene's way.
  const double fall = ridge.log_scene - valley.log_scene, rise = sun.log_scene - valley.log_scene;
  EXPECT_LT(std::log(valley.adapted), std::log(ridge.adapted) - 0.5 * fall);
  EXPECT_GT(std::log(sun.adapted), std::log(valley.adapted) + 0.5 * rise);

  // Frame by frame: the adaptation law over the statistics' own log-averages (each line's
  // statistics are one frame's: its log-average and the adapted luminance it was mapped with),
  // the defaults' time constants and this run's dt.
  tonemap::Adaptation law;
  double previous_time = 0, worst = 0;
  for (const Frame& f : frames) {
    const double want = law.update(f.log_average, f.time - previous_time);
    previous_time = f.time;
    if (f.log_average <= 0) continue;  // the first frame's statistics have not arrived
    worst = std::max(worst, std::abs(std::log(f.adapted / want)));
  }
  // The GPU keeps the state in float: 1.4e-6 measured at 160 × 120.
  std::printf("largest |ln(adapted / the law's)| %.3g\n", worst);
  EXPECT_LT(worst, 1e-4);
}
