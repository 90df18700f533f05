// What the interposer's end-to-end tests share: running programs under the shim on the tests'
// Xvfb, reading what they and the shim wrote, and the CPU reference of a captured frame.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "tonemap/expand.hpp"
#include "tonemap/params.hpp"
#include "tonemap/raster.hpp"

namespace shim_test {

using Env = std::map<std::string, std::string>;

// One of our test programs (tests/interpose/programs).
std::string program(const std::string& name);
// The tests' X display (":N"), or "" when the xvfb_start fixture did not run.
std::string x_display();

// An X server of a test's own (tests/interpose/xvfb.sh), for tests that change what every
// client of a server sees: the keyboard's state, the screen's gamma ramp.
class OwnXvfb {
 public:
  OwnXvfb();
  ~OwnXvfb();
  OwnXvfb(const OwnXvfb&) = delete;
  OwnXvfb& operator=(const OwnXvfb&) = delete;
  const std::string& display() const { return display_; }  // ":N", "" if it did not start

 private:
  test::TempDir dir_;
  std::string display_;
};

// For `sh -c` scripts that start a program in the background as $pid and act while it runs:
// the text of a shell function `lines N` that waits until the statistics file `stats` has N
// lines, or the program has ended.
std::string shell_wait_for_lines(const std::string& stats);

// Runs `command` with `env` added and DISPLAY set to `display` (the tests' Xvfb unless given);
// `shim` preloads us.
test::CommandResult run_with(const Env& env, const std::string& command, bool shim = true,
                             const std::string& display = x_display());

struct Rgb8 {
  int width = 0, height = 0;
  std::vector<unsigned char> data;  // RGB, rows top-down
};

Rgb8 read_ppm(const std::string& path);
// PNG, TGA, anything stb_image reads, as 8-bit RGB.
Rgb8 read_image8(const std::string& path);

// The double-precision reference of what the shim does to a captured frame: the global
// operator with the frame's own log-average as the key luminance (the adaptation has converged
// on a still scene), or with `key` when given, and sRGB 8-bit encoding without dither.
Rgb8 reference_of(const tonemap::Image& input, int zones = 0, double key = 0);
Rgb8 reference_of(const tonemap::Image& input, const tonemap::ToneMapParams& params,
                  double key = 0);

// A captured input as the program's 8-bit window would hold it without the shim: its values,
// clamped (programs without GL_FRAMEBUFFER_SRGB write display values).
Rgb8 as_window_bytes(const tonemap::Image& input);

// Largest difference in 8-bit steps (256 when the sizes differ).
int max_difference(const Rgb8& a, const Rgb8& b);

// The capture of `frame` ("DIR/ctxN-frameF"), of whichever context drew it (programs such as
// SDL create a context of their own first); the newest context wins.
std::string capture_base(const std::string& dir, int frame);

// What the shim tone-maps an expanded frame with, the other parameters at their defaults: the
// 8-bit defaults (saturation 1, gamut scale; settings.hpp's params_for) and HDRSHIM_EXPAND_LIFT's
// 1, a / L̄w at most white / peak (the program's own picture).
tonemap::ToneMapParams expanded_params(const tonemap::Expansion& expansion);

// Checks a captured frame: the output is the reference tone mapping of the input, decoded or
// expanded as its statistics say with the parameters' defaults otherwise (to one
// 8-bit step: GPU float against CPU double at rounding boundaries) and the input is finite.
void expect_capture_matches_reference(const std::string& dir, int frame, int zones = 0);

std::vector<std::string> lines_of(const std::string& path);

// Settings that make frames comparable with the reference: no dither, a fixed time step.
extern const Env kExact;
Env with(Env env, const Env& more);

}  // namespace shim_test
