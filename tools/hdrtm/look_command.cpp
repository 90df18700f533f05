// hdrtm look: what an 8-bit program's frames look like under the shim's choices for 8-bit
// input (docs/shim.md, "8-bit programs"). Each frame (the shim's capture of a program's window:
// its display values, sRGB-encoded) goes through the reference pipeline on its own under every
// configuration (input srgb or expand, the gamut, max_lift), is encoded to 8 bits as the shim
// shows it, and is compared in CIELAB with the program's own picture: hue error over its
// coloured pixels, RMS contrast of L*, mean L* shift, chroma. HDR images (--hdr) are compared
// with the hue of their radiance, for the gamut alone.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/expand.hpp"
#include "tonemap/io.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace hdrtm {

namespace {

struct LookArgs {
  std::vector<std::string> frames, hdr;
  std::string images;  // where the before/after pictures go ("": none)
};

struct Lab {
  double l, a, b;
  double chroma() const { return std::hypot(a, b); }
  double hue() const { return std::atan2(b, a) * 180.0 / M_PI; }
};

// Linear sRGB (D65) to CIELAB (CIE 15: the sRGB matrix of IEC 61966-2-1, white D65).
Lab lab(double r, double g, double b) {
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  const auto f = [](double t) {
    return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0;
  };
  return {116.0 * f(y) - 16.0, 500.0 * (f(x) - f(y)), 200.0 * (f(y) - f(z))};
}

std::vector<Lab> lab_of(const tonemap::Image8& shown) {
  std::vector<Lab> out(shown.pixels());
  for (size_t i = 0; i < shown.pixels(); ++i) {
    const unsigned char* p = shown.pixel(i);
    out[i] = lab(tonemap::srgb_decode(p[0] / 255.0), tonemap::srgb_decode(p[1] / 255.0),
                 tonemap::srgb_decode(p[2] / 255.0));
  }
  return out;
}

double hue_difference(const Lab& a, const Lab& b) {
  const double d = std::fabs(a.hue() - b.hue());
  return d > 180.0 ? 360.0 - d : d;
}

// The frame as the program showed it: its display values as 8-bit codes.
tonemap::Image8 as_shown(const tonemap::Image& display) {
  tonemap::ImageD linear(display.width, display.height, 3);
  for (size_t i = 0; i < display.pixels(); ++i)
    for (int c = 0; c < 3; ++c) linear.pixel(i)[c] = tonemap::srgb_decode(display.pixel(i)[c]);
  return tonemap::encode_srgb8(linear);
}

constexpr double kNoCap = std::numeric_limits<double>::infinity();

struct Config {
  std::string label;
  bool expand = false;
  double white = 8.0;
  tonemap::Gamut gamut = tonemap::Gamut::Clip;
  double max_lift = kNoCap;
  double saturation = 0.6;
};

std::vector<Config> configs() {
  std::vector<Config> out;
  const tonemap::Gamut gamuts[] = {tonemap::Gamut::Clip, tonemap::Gamut::Scale,
                                   tonemap::Gamut::Desaturate};
  for (tonemap::Gamut g : gamuts)
    out.push_back({std::string("srgb ") + tonemap::gamut_name(g), false, 8.0, g, kNoCap});
  for (double lift : {kNoCap, 1.0})
    for (double white : {4.0, 8.0, 32.0})
      for (tonemap::Gamut g : gamuts) {
        char label[96];
        std::snprintf(label, sizeof label, "expand %g %s%s", white, tonemap::gamut_name(g),
                      std::isinf(lift) ? "" : " lift 1");
        out.push_back({label, true, white, g, lift});
      }
  // Saturation 1: colour recovery keeps the chromaticity, as the program's picture has it.
  for (double lift : {kNoCap, 1.0})
    for (tonemap::Gamut g : gamuts)
      out.push_back({std::string("expand 8 ") + tonemap::gamut_name(g) +
                         (std::isinf(lift) ? "" : " lift 1") + " sat 1",
                     true, 8.0, g, lift, 1.0});
  return out;
}

// The shim's picture of `display` under `c` (a frame mapped on its own: a settled adaptation).
tonemap::Image8 under(const tonemap::Image& display, const Config& c) {
  tonemap::Image radiance(display.width, display.height, 3);
  if (c.expand) {
    radiance = tonemap::expand(display, tonemap::Expansion{c.white, c.white}, true);
  } else {
    for (size_t i = 0; i < display.pixels(); ++i)
      for (int k = 0; k < 3; ++k)
        radiance.pixel(i)[k] = static_cast<float>(tonemap::srgb_decode(display.pixel(i)[k]));
  }
  tonemap::ToneMapParams params;
  params.gamut = c.gamut;
  params.max_lift = c.max_lift;
  params.saturation = c.saturation;
  return tonemap::encode_srgb8(tonemap::tone_map(radiance, params).image);
}

struct Measure {
  double hue_mean = 0, hue_p95 = 0, contrast = 0, lightness_shift = 0, chroma = 0;
  bool coloured = false;  // the program's picture has pixels of C*ab >= 10
};

// `own` is the program's picture; coloured pixels: C*ab >= 10 and L* >= 5 there.
Measure compare(const std::vector<Lab>& own, const std::vector<Lab>& shown) {
  Measure m;
  std::vector<double> hues;
  double chroma = 0, sum_own = 0, sum_shown = 0, sq_own = 0, sq_shown = 0;
  for (size_t i = 0; i < own.size(); ++i) {
    sum_own += own[i].l, sq_own += own[i].l * own[i].l;
    sum_shown += shown[i].l, sq_shown += shown[i].l * shown[i].l;
    if (own[i].chroma() < 10 || own[i].l < 5) continue;
    hues.push_back(hue_difference(own[i], shown[i]));
    chroma += shown[i].chroma() / own[i].chroma();
  }
  const double n = static_cast<double>(own.size());
  const double sd_own = std::sqrt(std::max(0.0, sq_own / n - (sum_own / n) * (sum_own / n)));
  const double sd_shown =
      std::sqrt(std::max(0.0, sq_shown / n - (sum_shown / n) * (sum_shown / n)));
  m.contrast = sd_own > 0 ? sd_shown / sd_own : 1.0;
  m.lightness_shift = (sum_shown - sum_own) / n;
  m.coloured = !hues.empty();
  if (!hues.empty()) {
    for (double h : hues) m.hue_mean += h;
    m.hue_mean /= static_cast<double>(hues.size());
    std::sort(hues.begin(), hues.end());
    m.hue_p95 = hues[static_cast<size_t>(0.95 * static_cast<double>(hues.size() - 1))];
    m.chroma = chroma / static_cast<double>(hues.size());
  }
  return m;
}

void print_row(const std::string& label, const Measure& m) {
  if (!m.coloured) {  // nothing to take a hue of
    std::printf("| %-30s | %8s | %8s | %8.3f | %+8.2f | %6s |\n", label.c_str(), "—", "—",
                m.contrast, m.lightness_shift, "—");
    return;
  }
  std::printf("| %-30s | %8.2f | %8.2f | %8.3f | %+8.2f | %6.3f |\n", label.c_str(), m.hue_mean,
              m.hue_p95, m.contrast, m.lightness_shift, m.chroma);
}

void print_header(const std::string& what) {
  std::printf("\n%s\n\n| %-30s | %8s | %8s | %8s | %8s | %6s |\n", what.c_str(), "configuration",
              "hue mean", "hue p95", "contrast", "ΔL* mean", "chroma");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: |\n");
}

std::string stem(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

// own | today's default | the chosen configuration, side by side, 4 pixels apart.
void write_pictures(const std::string& dir, const std::string& name,
                    const std::vector<tonemap::Image8>& pictures) {
  const int w = pictures[0].width, h = pictures[0].height, gap = 4;
  const int n = static_cast<int>(pictures.size());
  tonemap::Image8 sheet(n * w + (n - 1) * gap, h, 3);
  std::fill(sheet.data.begin(), sheet.data.end(), 255);
  for (int k = 0; k < n; ++k)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) sheet.at(k * (w + gap) + x, y, c) = pictures[k].at(x, y, c);
  std::filesystem::create_directories(dir);
  tonemap::write_png(dir + "/" + name + ".png", sheet);
}

int run_look(const LookArgs& args) {
  const std::vector<Config> all = configs();
  // The pictures: today's default (srgb clip) and the documented choice for 8-bit programs.
  const size_t today = 0;
  size_t chosen = 0;
  for (size_t i = 0; i < all.size(); ++i)
    if (all[i].label == "expand 8 scale lift 1 sat 1") chosen = i;
  std::vector<Measure> total(all.size());
  std::vector<int> coloured(all.size(), 0);
  std::vector<std::vector<Measure>> per_frame;
  for (const std::string& path : args.frames) {
    const tonemap::Image display = tonemap::read_image(path);
    const tonemap::Image8 own8 = as_shown(display);
    const std::vector<Lab> own = lab_of(own8);
    std::vector<Measure> row;
    std::vector<tonemap::Image8> pictures{own8};
    for (size_t i = 0; i < all.size(); ++i) {
      const tonemap::Image8 shown = under(display, all[i]);
      row.push_back(compare(own, lab_of(shown)));
      if (i == today || i == chosen) pictures.push_back(shown);
    }
    if (!args.images.empty()) write_pictures(args.images, stem(path), pictures);
    for (size_t i = 0; i < all.size(); ++i) {
      total[i].contrast += row[i].contrast / static_cast<double>(args.frames.size());
      total[i].lightness_shift += row[i].lightness_shift / static_cast<double>(args.frames.size());
      if (!row[i].coloured) continue;
      ++coloured[i];
      total[i].hue_mean += row[i].hue_mean;
      total[i].hue_p95 += row[i].hue_p95;
      total[i].chroma += row[i].chroma;
    }
    per_frame.push_back(std::move(row));
  }
  for (size_t i = 0; i < all.size(); ++i) {
    total[i].coloured = coloured[i] > 0;
    if (!total[i].coloured) continue;
    total[i].hue_mean /= coloured[i];
    total[i].hue_p95 /= coloured[i];
    total[i].chroma /= coloured[i];
  }
  if (!args.frames.empty()) {
    std::printf(
        "8-bit frames against the program's own picture (CIELAB; hue in degrees over pixels of "
        "C*ab >= 10, L* >= 5; contrast: RMS L* over the program's; chroma: C*ab over the "
        "program's; hue and chroma: the mean over the frames with coloured pixels)\n");
    print_header("Mean over " + std::to_string(args.frames.size()) + " frames");
    for (size_t i = 0; i < all.size(); ++i) print_row(all[i].label, total[i]);
    for (size_t f = 0; f < args.frames.size(); ++f) {
      print_header(stem(args.frames[f]));
      for (size_t i : {today, size_t{1}, size_t{2}, size_t{7}, size_t{16}, chosen})
        print_row(all[i].label, per_frame[f][i]);
    }
  }
  if (!args.hdr.empty()) {
    std::printf(
        "\nHDR images, default parameters, by gamut: the hue of the shown 8-bit picture against "
        "the hue of the radiance (each at L* 50, chromaticity alone)\n\n| %-10s | %-10s | %8s | "
        "%8s | %9s |\n| --- | --- | ---: | ---: | ---: |\n",
        "image", "gamut", "hue mean", "hue p95", "past 1 %");
    for (const std::string& path : args.hdr) {
      const tonemap::Image image = tonemap::read_image(path);
      std::vector<Lab> own(image.pixels());
      for (size_t i = 0; i < image.pixels(); ++i) {
        const float* p = image.pixel(i);
        const double y = tonemap::pixel_luminance(p);
        const double k = y > 0 ? 0.1842 / y : 0;  // L* 50
        own[i] = lab(k * tonemap::sanitize_sample(p[0]), k * tonemap::sanitize_sample(p[1]),
                     k * tonemap::sanitize_sample(p[2]));
        if (y <= 0) own[i] = {0, 0, 0};
      }
      size_t past = 0;  // the pixels the gamut acts on: past 1 under clip
      for (tonemap::Gamut g :
           {tonemap::Gamut::Clip, tonemap::Gamut::Scale, tonemap::Gamut::Desaturate}) {
        tonemap::ToneMapParams params;
        params.gamut = g;
        const tonemap::ImageD linear = tonemap::tone_map(image, params).image;
        std::vector<Lab> shown(image.pixels());
        const tonemap::Image8 encoded = tonemap::encode_srgb8(linear);
        std::vector<double> hues;
        for (size_t i = 0; i < image.pixels(); ++i) {
          const double* q = linear.pixel(i);
          if (g == tonemap::Gamut::Clip && std::max({q[0], q[1], q[2]}) > 1.0) ++past;
          const unsigned char* e = encoded.pixel(i);
          const double r = tonemap::srgb_decode(e[0] / 255.0),
                       gg = tonemap::srgb_decode(e[1] / 255.0),
                       b = tonemap::srgb_decode(e[2] / 255.0);
          const double y = tonemap::rec709_luminance(r, gg, b);
          if (y <= 0 || own[i].chroma() < 10) continue;
          const double k = 0.1842 / y;
          hues.push_back(hue_difference(own[i], lab(k * r, k * gg, k * b)));
        }
        double mean = 0;
        for (double h : hues) mean += h;
        mean /= std::max<size_t>(hues.size(), 1);
        std::sort(hues.begin(), hues.end());
        const double p95 =
            hues.empty() ? 0
                         : hues[static_cast<size_t>(0.95 * static_cast<double>(hues.size() - 1))];
        std::printf("| %-10s | %-10s | %8.2f | %8.2f | %9.3f |\n", stem(path).c_str(),
                    tonemap::gamut_name(g), mean, p95,
                    100.0 * static_cast<double>(past) / static_cast<double>(image.pixels()));
      }
    }
  }
  return 0;
}

}  // namespace

Action add_look_command(CLI::App& app) {
  auto args = std::make_shared<LookArgs>();
  CLI::App* cmd = app.add_subcommand(
      "look", "Hue error and contrast of 8-bit program frames under the choices for 8-bit input");
  cmd->add_option("--frames", args->frames,
                  "The shim's captures of 8-bit programs (-input.exr: their display values)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--hdr", args->hdr, "HDR images, for the gamut alone")->check(CLI::ExistingFile);
  cmd->add_option("--images", args->images,
                  "Write, per frame, the program's own picture, today's default and the chosen "
                  "configuration side by side (PNG) into this folder");
  return [args] {
    if (args->frames.empty() && args->hdr.empty()) throw UsageError("look: give --frames or --hdr");
    return run_look(*args);
  };
}

}  // namespace hdrtm
