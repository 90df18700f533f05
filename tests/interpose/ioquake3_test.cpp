// ioquake3 under the shim: the id Tech 3 engine (the GPL release of Quake III Arena's) as
// Debian packages it, which loads GL the way id Tech 3 engines do: SDL2 dlopen()s libGL.so.1
// and looks the GLX functions up with dlsym, and the renderer's qgl layer looks every GL
// function up with glXGetProcAddressARB. No game data is free to package, but the engine
// runs without it: a game folder of our own (an empty default.cfg, Debian's native ui and
// cgame modules) shows the main menu drawn with the renderer's default textures.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "shim_test_support.hpp"
#include "test_support.hpp"
#include "tonemap/io.hpp"

namespace {

using namespace shim_test;

const std::string kEngineFolder = "/usr/lib/ioquake3";  // Debian's ioquake3 package
const std::string kEngine = kEngineFolder + "/ioquake3";

class Ioquake3 : public ::testing::Test {
 protected:
  void SetUp() override {
    if (x_display().empty()) GTEST_SKIP() << "no Xvfb (the xvfb_start fixture did not run)";
    if (!std::filesystem::exists(kEngine)) GTEST_SKIP() << "ioquake3 missing (scripts/setup)";
  }

  // A home folder for one run, with the game folder the engine starts (it writes its
  // configuration and screenshots there too).
  std::string home(const std::string& name) {
    const std::filesystem::path game = std::filesystem::path(dir.file(name)) / "hdrgame";
    std::filesystem::create_directories(game);
    std::ofstream(game / "default.cfg") << "// the engine refuses to start without one\n";
    for (const char* module : {"uix86_64.so", "cgamex86_64.so"})
      std::filesystem::create_symlink(std::filesystem::path(kEngineFolder) / "baseq3" / module,
                                      game / module);
    return dir.file(name);
  }

  // The engine in a 160x120 window, no sound, no network, with `renderer`, each frame 16 ms
  // of its clock (the menu's animation is then the same in every run): the menu for 40
  // frames of its command buffer, a screenshot (the engine reads its window back), quit.
  static std::string command(const std::string& home, const std::string& renderer) {
    return kEngine + " +set com_basegame hdrgame +set fs_basepath " + test::quote(home) +
           " +set fs_homepath " + test::quote(home) +
           " +set r_mode -1 +set r_customwidth 160 +set r_customheight 120 +set r_fullscreen 0"
           " +set s_initsound 0 +set net_enabled 0 +set vm_ui 0 +set vm_cgame 0"
           " +set fixedtime 16 +set cl_renderer " +
           renderer + " +wait 40 +screenshot +wait 5 +quit";
  }

  static std::string screenshot(const std::string& home) {
    return home + "/hdrgame/screenshots/shot0000.tga";
  }

  test::TempDir dir;
};

// Whether `image` is, to one 8-bit step, the input of one of the frames captured from
// `first` on.
bool is_a_captured_frame(const Rgb8& image, const std::string& captures, int first, int count) {
  for (int f = first; f < first + count; ++f) {
    const std::string base = capture_base(captures, f);
    if (base.empty()) return false;
    if (max_difference(as_window_bytes(tonemap::read_image(base + "-input.exr")), image) <= 1)
      return true;
  }
  return false;
}

// Both renderers (opengl1: fixed function; opengl2: GLSL, through framebuffers of its own):
// the frames are tone-mapped as the reference maps them; the frame the engine reads back of
// its window is the one it reads without the shim, and one of the frames it drew under it.
TEST_F(Ioquake3, BothRenderersAreToneMappedAndReadBackWhatTheyDrew) {
  constexpr int kFirst = 10, kCount = 10;  // the menu, after the engine's first black frames
  for (const std::string renderer : {"opengl1", "opengl2"}) {
    const std::string plain_home = home("plain-" + renderer);
    const auto plain = run_with({}, command(plain_home, renderer), false);
    ASSERT_EQ(plain.exit_code, 0) << renderer << ": " << plain.output;
    const Rgb8 plain_screenshot = read_image8(screenshot(plain_home));
    ASSERT_EQ(plain_screenshot.width, 160) << renderer;
    ASSERT_EQ(plain_screenshot.height, 120) << renderer;
    std::set<unsigned char> values(plain_screenshot.data.begin(), plain_screenshot.data.end());
    ASSERT_GE(values.size(), 3u) << renderer << ": the engine drew no menu";

    // Instant adaptation: each frame is mapped with the log-average of the one before, the
    // same as its own on the still menu.
    const std::string shim_home = home("shim-" + renderer);
    const std::string captures = dir.file("capture-" + renderer);
    const std::string stats = dir.file("stats-" + renderer + ".jsonl");
    const auto shim =
        run_with(with(kExact, {{"HDRSHIM_CAPTURE_DIR", captures},
                               {"HDRSHIM_CAPTURE_FRAMES", std::to_string(kFirst) + "-"},
                               {"HDRSHIM_STATS", stats},
                               {"HDRSHIM_TAU_UP", "0"},
                               {"HDRSHIM_TAU_DOWN", "0"}}),
                 command(shim_home, renderer));
    ASSERT_EQ(shim.exit_code, 0) << renderer << ": " << shim.output;
    const std::vector<std::string> frames = lines_of(stats);
    ASSERT_GE(frames.size(), static_cast<size_t>(kFirst + kCount)) << renderer;
    // The engine writes display values (no GL_FRAMEBUFFER_SRGB): the shim takes them so and
    // expands them (HDRSHIM_INPUT=auto).
    EXPECT_EQ(nlohmann::json::parse(frames.back())["input"], "expand") << renderer;
    expect_capture_matches_reference(captures, kFirst + kCount / 2);
    EXPECT_LE(max_difference(read_image8(screenshot(shim_home)), plain_screenshot), 1)
        << renderer << ": the engine read back of its window what it does not read without us";
    EXPECT_TRUE(is_a_captured_frame(plain_screenshot, captures, kFirst, kCount))
        << renderer << ": no frame drawn under the shim is the one drawn without it";
  }
}

}  // namespace
