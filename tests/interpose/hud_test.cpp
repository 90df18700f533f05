// The HUD (HDRSHIM_HUD): in what the window shows and the captures hold, inside the rectangle
// the statistics give for it and nowhere else; never in what the program reads of its window or
// in its GL state.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

#include "shim_test_support.hpp"
#include "test_support.hpp"
#include "tonemap/io.hpp"

namespace {

using namespace shim_test;

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
  bool contains(int px, int py) const {
    return px >= x && px < x + width && py >= y && py < y + height;
  }
};

nlohmann::json statistics_of(const std::string& base) {
  std::ifstream in(base + "-stats.json");
  return nlohmann::json::parse(in);
}

// The HUD's rectangle in a capture's statistics; fails the test when there is none.
Rect hud_rect(const std::string& base) {
  const nlohmann::json s = statistics_of(base);
  EXPECT_TRUE(s.contains("hud")) << base << ": no HUD drawn";
  if (!s.contains("hud")) return {};
  return {s["hud"]["x"], s["hud"]["y"], s["hud"]["width"], s["hud"]["height"]};
}

// Outside `rect` the two pictures are the same to the byte; inside, at least a quarter of the
// pixels differ by more than 8 steps (the panel darkens what is under it by 65%, the text is
// near white: only a picture already near black under the panel and white under the glyphs
// would differ less).
void expect_differs_inside_only(const Rgb8& with_hud, const Rgb8& without, const Rect& rect) {
  ASSERT_EQ(with_hud.width, without.width);
  ASSERT_EQ(with_hud.height, without.height);
  ASSERT_GT(rect.width * rect.height, 0);
  int outside = 0, inside_changed = 0;
  for (int y = 0; y < with_hud.height; ++y) {
    for (int x = 0; x < with_hud.width; ++x) {
      int most = 0;
      for (int k = 0; k < 3; ++k) {
        const size_t i = (static_cast<size_t>(y) * with_hud.width + x) * 3 + k;
        most = std::max(most, std::abs(with_hud.data[i] - without.data[i]));
      }
      if (rect.contains(x, y)) {
        inside_changed += most > 8;
      } else {
        outside = std::max(outside, most);
      }
    }
  }
  EXPECT_EQ(outside, 0) << "the HUD reached outside its rectangle";
  EXPECT_GE(inside_changed * 4, rect.width * rect.height) << inside_changed << " pixels changed";
}

class Hud : public ::testing::Test {
 protected:
  void SetUp() override {
    if (x_display().empty()) GTEST_SKIP() << "no Xvfb (the xvfb_start fixture did not run)";
  }
  test::TempDir dir;
  Env capture(const std::string& folder, const Env& more = {}) {
    return with(with(kExact, {{"HDRSHIM_CAPTURE_DIR", dir.file(folder)}}), more);
  }
};

// glx_scene's window (96x64) with the HUD small in its bottom-left corner: the program reads
// the middle of band 2 back (40, 16 from the bottom: under the HUD) and finds what it drew; its
// frame, the captured input, is the same as without the HUD; the output differs inside the
// HUD's rectangle alone, which sits where HDRSHIM_HUD_POSITION put it.
TEST_F(Hud, InTheCaptureAndNotInWhatTheProgramReads) {
  const auto plain =
      run_with(capture("plain", {{"HDRSHIM_EXPECT_HDR", "1"}}), program("glx_scene") + " core 4");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const auto hud = run_with(capture("hud", {{"HDRSHIM_EXPECT_HDR", "1"},
                                            {"HDRSHIM_HUD", "1"},
                                            {"HDRSHIM_HUD_POSITION", "bottom-left"},
                                            {"HDRSHIM_HUD_SCALE", "0.5"},
                                            {"HDRSHIM_HUD_CONTENTS", "key"}}),
                            program("glx_scene") + " core 4");
  ASSERT_EQ(hud.exit_code, 0) << "the program read the HUD back: " << hud.output;
  const std::string with_base = capture_base(dir.file("hud"), 3),
                    plain_base = capture_base(dir.file("plain"), 3);
  ASSERT_FALSE(with_base.empty());
  ASSERT_FALSE(plain_base.empty());
  EXPECT_FALSE(statistics_of(plain_base).contains("hud")) << "off by default";

  const Rect rect = hud_rect(with_base);
  EXPECT_EQ(rect.x, 3) << "the margin, 6 pixels at scale 0.5";
  EXPECT_EQ(rect.y + rect.height, 64 - 3);
  EXPECT_GT(rect.height, 8);
  EXPECT_TRUE(rect.contains(40, 64 - 1 - 16)) << "the pixel the program reads back";

  const tonemap::Image in_plain = tonemap::read_image(plain_base + "-input.exr"),
                       in_hud = tonemap::read_image(with_base + "-input.exr");
  ASSERT_EQ(in_plain.width, in_hud.width);
  ASSERT_EQ(in_plain.data.size(), in_hud.data.size());
  EXPECT_TRUE(in_plain.data == in_hud.data) << "the program's frame changed";
  expect_differs_inside_only(read_image8(with_base + "-output.png"),
                             read_image8(plain_base + "-output.png"), rect);
}

// Every line and the plot, at the other corners, on the demo scene (hdr_scene, OSMesa, a frame
// large enough for the whole HUD): the rectangle is in its corner, 6 pixels in, and the
// pictures differ inside it alone. OSMesa's buffer is the program's screen: it holds the HUD.
TEST_F(Hud, EveryLineInEachCorner) {
  const std::string scene = test::quote(HDR_SCENE_PATH) + " " + test::quote(dir.file("sheet.png")) +
                            " 0.2 30 100 400 240";
  const auto plain = run_with(capture("plain", {{"HDRSHIM_DT", "0.0333"}}), scene);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const std::string plain_base = capture_base(dir.file("plain"), 5);
  ASSERT_FALSE(plain_base.empty());
  const Rgb8 without = read_image8(plain_base + "-output.png");
  for (const std::string corner : {"top-right", "bottom-right"}) {
    const auto hud = run_with(
        capture(corner,
                {{"HDRSHIM_DT", "0.0333"}, {"HDRSHIM_HUD", "1"}, {"HDRSHIM_HUD_POSITION", corner}}),
        scene);
    ASSERT_EQ(hud.exit_code, 0) << hud.output;
    const std::string base = capture_base(dir.file(corner), 5);
    ASSERT_FALSE(base.empty()) << corner;
    const Rect rect = hud_rect(base);
    EXPECT_EQ(rect.x + rect.width, 400 - 6) << corner;
    EXPECT_EQ(corner == "top-right" ? rect.y : rect.y + rect.height,
              corner == "top-right" ? 6 : 240 - 6)
        << corner;
    EXPECT_GT(rect.height, 7 * 16) << corner << ": six lines of text and the plot";
    expect_differs_inside_only(read_image8(base + "-output.png"), without, rect);
  }
}

// The programs that check their GL state (over 150 pieces, before and after each swap) and
// their reads of the window (every API) pass with the HUD drawn on every frame.
TEST_F(Hud, LeavesTheProgramsStateAndReadsAlone) {
  const std::pair<std::string, int> runs[] = {
      {"state_probe compatibility 6", 6}, {"state_probe core 6", 6}, {"window_reads_probe", 2}};
  int run = 0;
  for (const auto& [command, frames] : runs) {
    const std::string stats = dir.file("stats" + std::to_string(run++) + ".jsonl");
    const auto r = run_with({{"HDRSHIM_HUD", "1"}, {"HDRSHIM_STATS", stats}}, program(command));
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.output;
    // HDRSHIM_STATS' lines say where each frame's HUD went: it was drawn on every frame.
    const auto lines = lines_of(stats);
    EXPECT_EQ(lines.size(), static_cast<size_t>(frames)) << command;
    for (const std::string& line : lines)
      EXPECT_TRUE(nlohmann::json::parse(line).contains("hud")) << command << ": " << line;
  }
}

}  // namespace
