// The demo (scripts/demo): hdr_scene, an OSMesa program that pans from a sunlit outdoor view
// into a dim interior, run under the launcher. Every frame is tone-mapped as the CPU
// reference maps it, with the key luminance the reference's adaptation reaches over the
// frames the program drew, and the contact sheet the program writes shows those frames.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "shim_test_support.hpp"
#include "test_support.hpp"
#include "tonemap/adaptation.hpp"
#include "tonemap/io.hpp"
#include "tonemap/params.hpp"
#include "tonemap/reference.hpp"

namespace {

using namespace shim_test;

constexpr int kFrames = 30, kStep = 10, kWidth = 320, kHeight = 180;  // hdr_scene's defaults
constexpr double kDt = 0.0333;

// Tile `t` of the sheet (4 columns of kWidth x kHeight).
Rgb8 tile(const Rgb8& sheet, int t) {
  Rgb8 out{kWidth, kHeight, {}};
  const int x0 = (t % 4) * kWidth, y0 = (t / 4) * kHeight;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth * 3; ++x)
      out.data.push_back(sheet.data[(static_cast<size_t>(y0 + y) * sheet.width) * 3 + x0 * 3 + x]);
  }
  return out;
}

TEST(DemoScene, EveryFrameIsTheReferenceAdaptedOverTheFramesAndTheSheetShowsThem) {
  test::TempDir dir;
  const std::string captures = dir.file("capture"), stats = dir.file("frames.jsonl");
  const auto r = test::run("env HDRSHIM_DITHER=0 HDRSHIM_CAPTURE_DIR=" + test::quote(captures) +
                           " " + test::quote(LAUNCHER_PATH) + " --dt " + std::to_string(kDt) +
                           " --stats " + test::quote(stats) + " -- " + test::quote(HDR_SCENE_PATH) +
                           " " + test::quote(dir.file("sheet.png")) + " 1 30 10");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> lines = lines_of(stats);
  ASSERT_EQ(lines.size(), static_cast<size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f) {
    const auto line = nlohmann::json::parse(lines[f]);
    EXPECT_EQ(line["frame"], f);
    EXPECT_DOUBLE_EQ(line["dt"].get<double>(), kDt);
    EXPECT_EQ(line["input"], "linear") << "the scene enables GL_FRAMEBUFFER_SRGB";
  }

  // The reference's adaptation over the frames as drawn (the captured inputs): the first
  // adopted at once, each later one kDt after the one before.
  const tonemap::ToneMapParams params;
  tonemap::Adaptation adaptation;
  const Rgb8 sheet = read_image8(dir.file("sheet.png"));
  ASSERT_EQ(sheet.width, 4 * kWidth);
  double first_key = 0, last_key = 0;
  for (int f = 0; f < kFrames; ++f) {
    const std::string base = capture_base(captures, f);
    ASSERT_FALSE(base.empty());
    const tonemap::Image input = tonemap::read_image(base + "-input.exr");
    ASSERT_EQ(input.width, kWidth);
    ASSERT_EQ(input.height, kHeight);
    const double key =
        adaptation.update(tonemap::log_average(tonemap::luminance(input), params.delta), kDt);
    if (f == 0) first_key = key;
    last_key = key;
    const Rgb8 output = read_image8(base + "-output.png");
    EXPECT_LE(max_difference(reference_of(input, 0, key), output), 1) << "frame " << f;
    // What the program found in its buffer after glFinish, in its sheet: that very frame.
    if (f % kStep == 0) {
      EXPECT_EQ(max_difference(tile(sheet, f / kStep), output), 0) << "sheet tile " << f / kStep;
    }
  }
  // The camera went from daylight into the interior: the eye adapted down by orders of
  // magnitude, which is what the demo is there to show.
  EXPECT_GT(first_key / last_key, 100.0) << first_key << " -> " << last_key;
}

}  // namespace
