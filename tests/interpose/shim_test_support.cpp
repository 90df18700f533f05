#include "shim_test_support.hpp"

#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "tonemap/encode.hpp"
#include "tonemap/expand.hpp"
#include "tonemap/io.hpp"
#include "tonemap/pipeline.hpp"

namespace shim_test {

std::string program(const std::string& name) {
  return std::string(PROGRAMS_DIR) + "/" + name;
}

std::string x_display() {
  std::ifstream in(XVFB_DISPLAY_FILE);
  std::string number;
  in >> number;
  return number.empty() ? "" : ":" + number;
}

OwnXvfb::OwnXvfb() {
  const std::string state = dir_.file("xvfb");
  const auto r = test::run("sh " + test::quote(XVFB_SCRIPT) + " start " + test::quote(state));
  if (r.exit_code != 0) {
    ADD_FAILURE() << "cannot start an X server: " << r.output;
    return;
  }
  std::string number = test::read_text(state + ".display");
  number.erase(number.find_last_not_of(" \n") + 1);
  display_ = ":" + number;
}

OwnXvfb::~OwnXvfb() {
  test::run("sh " + test::quote(XVFB_SCRIPT) + " stop " + test::quote(dir_.file("xvfb")));
}

std::string shell_wait_for_lines(const std::string& stats) {
  const std::string file = test::quote(stats);
  return "lines() { while [ ! -s " + file + " ] || [ $(wc -l < " + file +
         ") -lt $1 ]; do kill -0 $pid 2>/dev/null || break; sleep 0.01; done; }; ";
}

test::CommandResult run_with(const Env& env, const std::string& command, bool shim,
                             const std::string& display) {
  std::string line = "env DISPLAY=" + test::quote(display);
  if (shim) line += " LD_PRELOAD=" + test::quote(SHIM_PATH);
  for (const auto& [name, value] : env) line += " " + name + "=" + test::quote(value);
  return test::run(line + " " + command);
}

Rgb8 read_ppm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int max = 0;
  Rgb8 out;
  in >> magic >> out.width >> out.height >> max;
  in.get();
  out.data.resize(static_cast<size_t>(out.width) * out.height * 3);
  in.read(reinterpret_cast<char*>(out.data.data()), static_cast<std::streamsize>(out.data.size()));
  if (magic != "P6" || !in) ADD_FAILURE() << path << " is not a whole PPM";
  return out;
}

Rgb8 read_image8(const std::string& path) {
  Rgb8 out;
  int channels = 0;
  unsigned char* pixels = stbi_load(path.c_str(), &out.width, &out.height, &channels, 3);
  if (!pixels) {
    ADD_FAILURE() << "cannot read " << path;
    return out;
  }
  out.data.assign(pixels, pixels + static_cast<size_t>(out.width) * out.height * 3);
  stbi_image_free(pixels);
  return out;
}

Rgb8 reference_of(const tonemap::Image& input, int zones, double key) {
  tonemap::ToneMapParams params;
  params.zones = zones;
  return reference_of(input, params, key);
}

Rgb8 reference_of(const tonemap::Image& input, const tonemap::ToneMapParams& params, double key) {
  tonemap::KeyLuminance key_luminance;
  if (key > 0) key_luminance = [key](double) { return key; };
  const tonemap::Image8 encoded =
      tonemap::encode_srgb8(tonemap::tone_map(input, params, key_luminance).image);
  Rgb8 out{encoded.width, encoded.height, {}};
  for (size_t i = 0; i < encoded.pixels(); ++i) {
    for (int c = 0; c < 3; ++c) out.data.push_back(encoded.pixel(i)[c]);
  }
  return out;
}

Rgb8 as_window_bytes(const tonemap::Image& input) {
  Rgb8 out{input.width, input.height, {}};
  for (size_t i = 0; i < input.pixels(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const float v = std::clamp(input.pixel(i)[std::min(c, input.channels - 1)], 0.0f, 1.0f);
      out.data.push_back(static_cast<unsigned char>(std::lround(v * 255.0f)));
    }
  }
  return out;
}

int max_difference(const Rgb8& a, const Rgb8& b) {
  if (a.width != b.width || a.height != b.height) return 256;
  int worst = 0;
  for (size_t i = 0; i < a.data.size(); ++i)
    worst = std::max(worst, std::abs(a.data[i] - b.data[i]));
  return worst;
}

std::string capture_base(const std::string& dir, int frame) {
  char suffix[64];
  std::snprintf(suffix, sizeof suffix, "-frame%06d-input.exr", frame);
  std::string best;
  int best_context = -1;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("ctx", 0) != 0 || name.size() < std::strlen(suffix) ||
        name.compare(name.size() - std::strlen(suffix), std::string::npos, suffix) != 0)
      continue;
    const int context = std::atoi(name.c_str() + 3);
    if (context > best_context) {
      best_context = context;
      best = dir + "/" + name.substr(0, name.size() - std::strlen("-input.exr"));
    }
  }
  if (best.empty()) ADD_FAILURE() << "no capture of frame " << frame << " in " << dir;
  return best;
}

tonemap::ToneMapParams expanded_params(const tonemap::Expansion& expansion) {
  tonemap::ToneMapParams params;
  params.saturation = 1;
  params.gamut = tonemap::Gamut::Scale;
  params.max_lift = expansion.white / expansion.peak;
  return params;
}

void expect_capture_matches_reference(const std::string& dir, int frame, int zones) {
  const std::string base = capture_base(dir, frame);
  if (base.empty()) return;
  tonemap::Image input = tonemap::read_image(base + "-input.exr");
  for (float v : input.data) ASSERT_TRUE(std::isfinite(v)) << base << ": non-finite input";
  // The capture holds what the program wrote. A program that writes display values (no
  // GL_FRAMEBUFFER_SRGB) is tone-mapped from their linear radiance (HDRSHIM_INPUT=srgb) or,
  // by default, from their expansion with the 8-bit defaults (settings.hpp, params_for).
  const auto statistics = nlohmann::json::parse(test::read_text(base + "-stats.json"));
  const tonemap::Expansion expansion;  // HDRSHIM_EXPAND_WHITE, _PEAK, _LIFT at their defaults
  tonemap::ToneMapParams params =
      statistics.at("input") == "expand" ? expanded_params(expansion) : tonemap::ToneMapParams{};
  params.zones = zones;
  if (statistics.at("input") == "srgb") {
    for (size_t i = 0; i < input.pixels(); ++i) {
      for (int c = 0; c < std::min(input.channels, 3); ++c)
        input.pixel(i)[c] = static_cast<float>(tonemap::srgb_decode(input.pixel(i)[c]));
    }
  } else if (statistics.at("input") == "expand") {
    input = tonemap::expand(input, expansion, true);
  }
  const Rgb8 output = read_image8(base + "-output.png");
  EXPECT_LE(max_difference(reference_of(input, params), output), 1) << base;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

const Env kExact = {{"HDRSHIM_DITHER", "0"}, {"HDRSHIM_DT", "0.016"}};

Env with(Env env, const Env& more) {
  for (const auto& [k, v] : more) env[k] = v;
  return env;
}

}  // namespace shim_test
