// hdrterrain render as a user runs it, on llvmpipe through OSMesa: G4's crack pixels over
// grazing and flyover frames, the picture it writes, the CSV's columns, the exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "terrain_test_support.hpp"
#include "tonemap/io.hpp"

namespace {

using terrain_test::Result;
using terrain_test::run;
using terrain_test::temp_dir;

// A generated 1025² data set (4 × 4 tiles) with textures, built once.
const std::string& data() {
  static const std::string dir = [] {
    const std::string d = temp_dir("data");
    const Result r = run("build --generate 1025 --seed 3 -o " + d);
    EXPECT_EQ(r.code, 0) << r.output;
    return d;
  }();
  return dir;
}

// One column of a CSV file by its header's name, a row a frame (not the last column: a
// trailing empty cell would be missed).
std::vector<std::string> column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  std::stringstream header(line);
  int index = -1;
  for (int i = 0; std::getline(header, cell, ','); ++i) {
    if (cell == name) index = i;
  }
  EXPECT_GE(index, 0) << name;
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    for (int i = 0; std::getline(row, cell, ',') && i <= index; ++i) {
      if (i == index) out.push_back(cell);
    }
  }
  return out;
}

long long crack_total(const std::string& path) {
  long long total = 0;
  for (const std::string& c : column(path, "crack_pixels")) total += std::stoll(c);
  return total;
}

}  // namespace

TEST(HdrterrainRender, G4NoCrackPixels) {
  const std::string dir = temp_dir("cracks");
  const std::string common =
      " --frames 6 --measure-every 0 --crack-every 1 --width 320 "
      "--height 240 --csv ";
  for (const char* path : {"grazing --start-frame 100", "grazing --start-frame 400",
                           "flyover --start-frame 0", "yaw --start-frame 200"}) {
    const Result r = run("render " + data() + " --path " + path + common + dir + "/c.csv");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(column(dir + "/c.csv", "crack_pixels").size(), 6u);
    EXPECT_EQ(crack_total(dir + "/c.csv"), 0) << path;
  }
  // The check sees the cracks that the stitches close.
  const Result r = run("render " + data() + " --path flyover --start-frame 0 --no-stitch" + common +
                       dir + "/n.csv");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GT(crack_total(dir + "/n.csv"), 0);
}

TEST(HdrterrainRender, WritesThePictureAndTheColumns) {
  const std::string dir = temp_dir("picture");
  const Result r = run("render " + data() +
                       " --frames 2 --width 160 --height 120 --lighting flat --sun-radiance 1 "
                       "--sky-radiance 0 --png " +
                       dir + "/f.png --csv " + dir + "/f.csv");
  ASSERT_EQ(r.code, 0) << r.output;
  const tonemap::Image p = tonemap::read_png(dir + "/f.png");
  ASSERT_EQ(p.width, 160);
  ASSERT_EQ(p.height, 120);
  // Black sky at the top, lit terrain at the bottom.
  EXPECT_EQ(p.at(80, 0, 1), 0.0f);
  EXPECT_GT(p.at(80, 119, 1), 0.0f);
  for (const char* name : {"triangles", "stitch_triangles", "tiles_L0", "sse_max_px", "pop_px",
                           "upload_bytes", "pool_used_bytes", "cpu_select_ms", "draw_ms"}) {
    EXPECT_EQ(column(dir + "/f.csv", name).size(), 2u) << name;
  }
  const std::vector<std::string> sse = column(dir + "/f.csv", "sse_max_px");
  EXPECT_LE(std::stod(sse[0]), 1.0 + 1e-3);
  EXPECT_GT(std::stod(column(dir + "/f.csv", "triangles")[1]), 0);
}

// The same frames in a GLX window (on an Xvfb server of its own) as through OSMesa.
TEST(HdrterrainRender, WindowDrawsWhatOsMesaDraws) {
  if (std::system("command -v xvfb-run > /dev/null") != 0) GTEST_SKIP() << "no xvfb-run";
  const std::string dir = temp_dir("window");
  const std::string args =
      " --frames 2 --width 160 --height 120 --lighting flat --sun-radiance 1 "
      "--sky-radiance 0.25 --measure-every 0 --png ";
  Result r = run("render " + data() + args + dir + "/osmesa.png");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string command = "xvfb-run -a -s '-screen 0 320x240x24' " +
                              std::string(HDRTERRAIN_PATH) + " render " + data() + " --window" +
                              args + dir + "/window.png 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const tonemap::Image a = tonemap::read_png(dir + "/osmesa.png");
  const tonemap::Image b = tonemap::read_png(dir + "/window.png");
  ASSERT_EQ(b.width, 160);
  ASSERT_EQ(b.height, 120);
  // Both llvmpipe, the same draw calls: the pictures agree but for rasterisation order noise.
  double mean = 0;
  for (size_t i = 0; i < a.data.size(); ++i) mean += std::abs(a.data[i] - b.data[i]);
  mean /= double(a.data.size());
  EXPECT_LT(mean, 1e-3);
  EXPECT_GT(b.at(80, 119, 1), 0.0f);
}

TEST(HdrterrainRender, BadInputAndUsage) {
  Result r = run("render /nonexistent/terrain.hdrt");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("/nonexistent/terrain.hdrt"), std::string::npos) << r.output;
  EXPECT_EQ(run("render " + data() + " --tau 0").code, 2);
  EXPECT_EQ(run("render " + data() + " --path nowhere").code, 2);
  EXPECT_EQ(run("render " + data() + " --mode wireframe").code, 2);
  EXPECT_EQ(run("render " + data() + " --lighting moon").code, 2);
  EXPECT_EQ(run("render " + data() + " --sun-elevation 95").code, 2);
  EXPECT_EQ(run("render " + data() + " --turbidity 1").code, 2);
  EXPECT_EQ(run("render").code, 2);
}
