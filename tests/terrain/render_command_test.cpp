// hdrterrain render as a user runs it, on llvmpipe through OSMesa: G4's crack pixels over
// grazing and flyover frames, the picture it writes, the CSV's columns, the exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "terrain_test_support.hpp"
#include "tonemap/encode.hpp"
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

// One word for sh, whatever `s` holds.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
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
  // Both llvmpipe, the same draw calls: the pictures agree but for rasterisation order noise,
  // after the window's sRGB encoding where it has one (the program enables
  // GL_FRAMEBUFFER_SRGB, its values being linear; OSMesa's buffer holds them as they are).
  // read_png decodes both files; the bytes are its inverse.
  const auto byte = [](float v) { return std::round(255.0 * tonemap::srgb_encode(v)); };
  double plain = 0, encoded = 0, rounding = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    plain += std::abs(a.data[i] - b.data[i]);
    const double in_osmesa = byte(a.data[i]) / 255.0, in_window = byte(b.data[i]) / 255.0;
    encoded += std::abs(in_osmesa - tonemap::srgb_decode(in_window));
    // Half a step of each buffer's rounding, the window's through the decode's slope.
    const double slope = in_window <= 0.04045
                             ? 1.0 / 12.92
                             : 2.4 / 1.055 * std::pow((in_window + 0.055) / 1.055, 1.4);
    rounding += 0.5 / 255.0 * (1.0 + slope);
  }
  const double n = double(a.data.size());
  EXPECT_LT(std::min(plain / n, encoded / n - rounding / n), 1e-3)
      << "as they are " << plain / n << ", encoded " << encoded / n << " (rounding " << rounding / n
      << ")";
  EXPECT_GT(b.at(80, 119, 1), 0.0f);
}

// An interactive flight in a 160x120 window on a private Xvfb: hdrterrain render with
// `options`, writing to `out`, then the shell `steps` (which may use `printed PATTERN N`, a wait
// until N printed lines match PATTERN, `$w`, the window, and `$send`, xdotool's key command for
// it), then Esc. Every wait is bounded. Returns the exit status (3: Esc did not end the
// program) and what the program printed.
std::pair<int, std::string> fly(const std::string& out, const std::string& options,
                                const std::string& steps) {
  const std::string script =
      "printed() { for i in $(seq 600); do [ $(grep -c \"$1\" " + out +
      ") -ge $2 ] && return; sleep 0.1; done; }; " + std::string(HDRTERRAIN_PATH) + " render " +
      data() +
      " --window --path interactive --width 160 --height 120 --measure-every 0 --flight-dt 0.02 " +
      options + " --frames 1000000 > " + out +
      " 2>&1 & pid=$!; printed '^interactive flight' 1; "
      "w=$(xdotool search --sync --name '^hdrterrain$' | head -n 1); send=\"xdotool key --window "
      "$w\"; " +
      steps +
      " $send Escape; for i in $(seq 600); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done; "
      "kill $pid 2>/dev/null && exit 3; wait $pid";
  const std::string command = "timeout 300 xvfb-run -a -s '-screen 0 320x240x24' sh -c " +
                              shell_quote(script) + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(out);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1,
          std::string{std::istreambuf_iterator<char>(in), {}}};
}

// Interactive flight in a window on an Xvfb server of its own, driven by xdotool: keys sent to
// the window (XSendEvent), a mouse drag through XTEST. The printed keyframes show the camera
// moved along its heading by whole steps of the fixed dt, turned by the drag's share of the field
// of view, sped up; Esc ends it (else the frame cap would not be reached within the timeout).
TEST(HdrterrainRender, InteractiveFlightByKeysAndMouse) {
  if (std::system("command -v xvfb-run > /dev/null && command -v xdotool > /dev/null") != 0) {
    GTEST_SKIP() << "no xvfb-run or xdotool";
  }
  const std::string dir = temp_dir("flight"), out = dir + "/out.txt";
  // Each keyframe printed before the next input is sent, so that the inputs fall on frames of
  // their own (the first frame, uploading the tiles, takes long).
  const auto [status, text] =
      fly(out, "",
          "$send p; printed '^keyframe' 1; "
          "xdotool keydown --window $w w; sleep 0.5; xdotool keyup --window $w w; "
          "$send p; printed '^keyframe' 2; "
          "xdotool mousemove 40 60 mousedown 1 mousemove 100 60 mouseup 1; "
          "$send p; printed '^keyframe' 3; $send plus; $send p; printed '^keyframe' 4;");
  ASSERT_EQ(status, 0) << text;
  struct Key {
    double u, v, agl, yaw, pitch, speed;
  };
  std::vector<Key> keys;
  std::stringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    Key k;
    if (std::sscanf(line.c_str(), "keyframe {%lf, %lf, %lf, %lf, %lf} speed %lf", &k.u, &k.v,
                    &k.agl, &k.yaw, &k.pitch, &k.speed) == 6) {
      keys.push_back(k);
    }
  }
  ASSERT_EQ(keys.size(), 4u) << text;
  // W: forward along the heading (v counts southwards), n steps of 0.02 s at 0.05 extents/s.
  const double du = keys[1].u - keys[0].u, dv = -(keys[1].v - keys[0].v);
  const double heading = std::atan2(dv, du) * 180 / M_PI;
  EXPECT_NEAR(std::remainder(heading - keys[0].yaw, 360.0), 0, 0.5) << text;
  const double steps = std::hypot(du, dv) / (0.02 * 0.05 * std::cos(keys[0].pitch * M_PI / 180));
  EXPECT_GE(steps, 0.5) << text;
  EXPECT_NEAR(steps, std::round(steps), 0.05) << text;
  // The drag: 60 pixels right of a 120-pixel-high window turn right by half of 50°.
  EXPECT_NEAR(std::remainder(keys[2].yaw - keys[1].yaw, 360.0), -25.0, 0.02) << text;
  EXPECT_EQ(keys[2].pitch, keys[1].pitch);
  EXPECT_EQ(keys[2].u, keys[1].u);
  EXPECT_EQ(keys[1].speed, 0.05);
  EXPECT_EQ(keys[3].speed, 0.1);
  EXPECT_NE(text.find("nested interactive, tau 1 px"), std::string::npos) << text;
}

// A resized interactive window (xdotool windowsize: ConfigureNotify) is drawn whole at its new
// size: the picture written has the window's size and terrain across its whole bottom row
// (with the start's 160 × 120 viewport the right of it would stay the black background), and
// the camera's height in pixels is the window's, so the same 60-pixel drag turns by 60 / 240 of
// the 50° field of view instead of 60 / 120. The frame's size is what the selection's τ is in
// pixels of (the camera's), and the program prints it.
TEST(HdrterrainRender, InteractiveWindowFollowsItsResize) {
  if (std::system("command -v xvfb-run > /dev/null && command -v xdotool > /dev/null") != 0) {
    GTEST_SKIP() << "no xvfb-run or xdotool";
  }
  const std::string dir = temp_dir("resize"), out = dir + "/out.txt", png = dir + "/resized.png";
  const auto [status, text] =
      fly(out, "--lighting flat --sun-radiance 1 --sky-radiance 0 --png " + png,
          "xdotool windowsize $w 240 240; printed '^window 240x240' 1; "
          "$send p; printed '^keyframe' 1; "
          "xdotool mousemove 40 60 mousedown 1 mousemove 100 60 mouseup 1; "
          "$send p; printed '^keyframe' 2;");
  ASSERT_EQ(status, 0) << text;
  std::vector<double> yaw;
  std::stringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    double u, v, agl, y, pitch;
    if (std::sscanf(line.c_str(), "keyframe {%lf, %lf, %lf, %lf, %lf}", &u, &v, &agl, &y, &pitch) ==
        5) {
      yaw.push_back(y);
    }
  }
  ASSERT_EQ(yaw.size(), 2u) << text;
  EXPECT_NEAR(std::remainder(yaw[1] - yaw[0], 360.0), -12.5, 0.02) << text;
  EXPECT_NE(text.find("nested interactive, tau 1 px, 240x240"), std::string::npos) << text;
  const tonemap::Image p = tonemap::read_png(png);
  ASSERT_EQ(p.width, 240);
  ASSERT_EQ(p.height, 240);
  int lit = 0;
  for (int x = 0; x < p.width; ++x) lit += p.at(x, p.height - 1, 1) > 0.0f;
  EXPECT_EQ(lit, p.width) << "terrain in " << lit << " of the bottom row's pixels";
}

// hdrterrain render-bench: a row a size and mode, the GL strings, every frame in the JSON; the
// brute force draws more than the uniform grids it shares its meshes and culling with. No time
// is checked.
TEST(HdrterrainRender, BenchPrintsTheSpeedTable) {
  const std::string dir = temp_dir("bench");
  const Result r =
      run("render-bench " + data() + " --frames 2 --sizes 128x96,64x48 --json " + dir + "/b.json");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* size : {"128 × 96", "64 × 48"}) {
    for (const char* mode : {"nested", "grid", "full"}) {
      EXPECT_NE(r.output.find("| " + std::string(size) + " | " + mode + " | 8 |"),
                std::string::npos)
          << size << " " << mode << "\n"
          << r.output;
    }
  }
  EXPECT_NE(r.output.find("GL_RENDERER "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("LP_NUM_THREADS "), std::string::npos) << r.output;
  std::ifstream in(dir + "/b.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* path : {"flyover", "grazing", "zoom", "yaw"}) {
    const nlohmann::json& full = j["128x96"]["full"][path];
    const nlohmann::json& grid = j["128x96"]["grid"][path];
    ASSERT_EQ(full.size(), 2u) << path;
    double full_triangles = 0, grid_triangles = 0;
    for (size_t i = 0; i < 2; ++i) {
      full_triangles += full[i]["triangles"].get<double>();
      grid_triangles += grid[i]["triangles"].get<double>();
      EXPECT_GT(full[i]["ms"].get<double>(), 0);
    }
    EXPECT_GT(full_triangles, grid_triangles) << path;
  }
  EXPECT_EQ(run("render-bench " + data() + " --frames 0").code, 2);
  EXPECT_EQ(run("render-bench " + data() + " --sizes 10x10").code, 2);
  EXPECT_EQ(run("render-bench /nonexistent").code, 1);
}

TEST(HdrterrainRender, BadInputAndUsage) {
  Result r = run("render /nonexistent/terrain.hdrt");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("/nonexistent/terrain.hdrt"), std::string::npos) << r.output;
  EXPECT_EQ(run("render " + data() + " --tau 0").code, 2);
  EXPECT_EQ(run("render " + data() + " --path nowhere").code, 2);
  EXPECT_EQ(run("render " + data() + " --mode wireframe").code, 2);
  EXPECT_EQ(run("render " + data() + " --altitude 1e6").code, 2);  // above the air
  EXPECT_EQ(run("render " + data() + " --lighting moon").code, 2);
  EXPECT_EQ(run("render " + data() + " --sun-elevation 95").code, 2);
  EXPECT_EQ(run("render " + data() + " --turbidity 1").code, 2);
  EXPECT_EQ(run("render").code, 2);
  EXPECT_EQ(run("render " + data() + " --path interactive").code, 2);  // needs --window
}

// --store paged as a user runs it: the CSV's paging columns a frame each, within the cap and
// the pool; the first frame has nothing read yet (the frame does not wait), so it counts its
// tiles missing; the resident store uploads once. Options that cannot go together exit 2.
TEST(HdrterrainRender, PagedStoreColumnsAndUsage) {
  const std::string dir = temp_dir("paged");
  const std::string common = " --path yaw --frames 30 --width 160 --height 120 --measure-every 0";
  Result r =
      run("render " + data() + common + " --pool 16 --upload-cap 256 --csv " + dir + "/p.csv");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("paged store, pool 16 MB, upload cap 256 KB"), std::string::npos)
      << r.output;
  const std::vector<std::string> upload = column(dir + "/p.csv", "upload_bytes");
  const std::vector<std::string> high = column(dir + "/p.csv", "pool_high_water_bytes");
  const std::vector<std::string> missing = column(dir + "/p.csv", "missing_levels");
  ASSERT_EQ(upload.size(), 30u);
  ASSERT_EQ(high.size(), 30u);
  for (size_t i = 0; i < upload.size(); ++i) {
    EXPECT_LE(std::stoll(upload[i]), 256 * 1024) << "frame " << i;
    EXPECT_LE(std::stoll(high[i]), 16ll << 20) << "frame " << i;
  }
  EXPECT_GT(std::stoll(missing[0]), 0);
  EXPECT_EQ(column(dir + "/p.csv", "tiles")[0], "0");

  r = run("render " + data() + common + " --csv " + dir + "/r.csv");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<std::string> resident = column(dir + "/r.csv", "upload_bytes");
  EXPECT_GT(std::stoll(resident[0]), 0);
  EXPECT_EQ(std::stoll(resident[1]), 0);
  EXPECT_EQ(column(dir + "/r.csv", "missing_levels")[0], "0");
  EXPECT_EQ(column(dir + "/r.csv", "pool_used_bytes")[0], "0");

  EXPECT_EQ(run("render " + data() + " --store resident --pool 4").code, 2);
  EXPECT_EQ(run("render " + data() + " --store paged --mode grid").code, 2);
  r = run("render " + data() + " --upload-cap 16");  // below two 43,704-byte textures
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("two tile textures"), std::string::npos) << r.output;
  EXPECT_EQ(run("render " + data() + " --store somewhere").code, 2);
}
