// zones = auto in the reference (docs/operator.md §6a): the settled-block bound is checked
// against the full local operator pixel by pixel, on real and generated scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scenes.hpp"
#include "test_support.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/io.hpp"
#include "tonemap/pipeline.hpp"

namespace {

tonemap::ToneMapParams with_zones(const std::string& zones) {
  tonemap::ToneMapParams p;
  p.set_zones(zones);
  return p;
}

// Largest difference of the continuous sRGB encodings (0..1) over the channels of a pixel.
double encoded_gap(const tonemap::ImageD& a, const tonemap::ImageD& b, size_t i) {
  double gap = 0;
  for (int c = 0; c < 3; ++c)
    gap = std::max(
        gap, std::abs(tonemap::srgb_encode(a.pixel(i)[c]) - tonemap::srgb_encode(b.pixel(i)[c])));
  return gap;
}

std::vector<std::pair<std::string, tonemap::Image>> all_scenes() {
  auto scenes = test::low_range_scenes(1024, 512);
  for (auto& s : test::mixed_scenes(256, 128)) scenes.push_back(std::move(s));
  scenes.emplace_back("valleys", test::valleys(1024, 64));
  scenes.emplace_back("pits", test::pits(1024, 128));
  for (const char* name : {"city", "forest", "interior", "studio", "sunrise"})
    scenes.emplace_back(name,
                        tonemap::read_image(test::data_path(std::string("hdr/") + name + ".exr")));
  return scenes;
}

TEST(ZoneChoiceSpan, IsZeroForBlackOrAnExactWindowAndOneForNonsense) {
  EXPECT_EQ(tonemap::zone_choice_span(0.0, 0.1, 5.0), 0.0);
  EXPECT_EQ(tonemap::zone_choice_span(0.3, 0.2, 0.2), 0.0);
  EXPECT_EQ(tonemap::zone_choice_span(NAN, 0.2, 0.3), 1.0);
  EXPECT_EQ(tonemap::zone_choice_span(0.3, 0.5, 0.2), 1.0);
  // enc(m) - enc(m q) by hand: m = 0.3 / 1.2 = 0.25, q = 1.2 / 1.4.
  const double m = 0.25, q = 1.2 / 1.4;
  EXPECT_NEAR(tonemap::zone_choice_span(0.3, 0.2, 0.4),
              tonemap::srgb_encode(m) - tonemap::srgb_encode(m * q), 1e-15);
  EXPECT_NEAR(tonemap::zone_choice_span(INFINITY, 0.2, INFINITY), 1.0, 1e-15);
}

// The bound itself: in every block it calls settled, the global operator's display value is
// within the tolerance of the full 8-zone result, channel by channel.
TEST(AutoZones, SettledBlocksAreWithinTheToleranceOfEightZones) {
  for (const auto& [name, image] : all_scenes()) {
    const tonemap::FrameResult eight = tonemap::tone_map(image, with_zones("8"));
    const tonemap::FrameResult global = tonemap::tone_map(image, with_zones("0"));
    const tonemap::Plane lw = tonemap::luminance(image);
    const tonemap::ToneMapParams p = with_zones("auto");
    const tonemap::SettledBlocks blocks = tonemap::settled_blocks(
        image, lw, p.key / eight.key_luminance, p.saturation, p.zone_tolerance,
        tonemap::gaussian_radius(tonemap::zone_scale(7)), tonemap::kernel_mean_offset(8));
    size_t settled = 0;
    double worst = 0;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        if (!blocks.pixel(x, y)) continue;
        ++settled;
        const size_t i = static_cast<size_t>(y) * image.width + x;
        const double gap = encoded_gap(eight.image, global.image, i);
        worst = std::max(worst, gap);
        ASSERT_LT(gap, p.zone_tolerance) << name << " at " << x << "," << y;
      }
    }
    // The bound is not idle: it settles blocks whose gap is a fair part of the tolerance.
    if (name == "valleys" || name == "pits") {
      EXPECT_GE(worst, 0.15 * p.zone_tolerance) << name;
    }
    if (name == "sky" || name == "flat" || name == "black" || name == "fog") {
      EXPECT_EQ(settled, image.pixels()) << name;
    }
  }
}

// Required: auto matches 8 zones within 1/255 of display value on >= 99.9 % of pixels; by
// construction it does on all, to one 8-bit code.
TEST(AutoZones, MatchesEightZonesToOneCodeEverywhere) {
  for (const auto& [name, image] : all_scenes()) {
    const tonemap::FrameResult automatic = tonemap::tone_map(image, with_zones("auto"));
    const tonemap::FrameResult eight = tonemap::tone_map(image, with_zones("8"));
    const tonemap::Image8 a = tonemap::encode_srgb8(automatic.image);
    const tonemap::Image8 b = tonemap::encode_srgb8(eight.image);
    int worst = 0;
    for (size_t i = 0; i < a.data.size(); ++i)
      worst = std::max(worst, std::abs(a.data[i] - b.data[i]));
    EXPECT_LE(worst, 1) << name;
  }
}

TEST(AutoZones, LowRangeScenesRunNoScale) {
  for (const auto& [name, image] : test::low_range_scenes(1030, 515)) {
    const tonemap::FrameResult r = tonemap::tone_map(image, with_zones("auto"));
    EXPECT_EQ(r.zones_run, 0) << name;
    EXPECT_EQ(r.settled_pixels, image.pixels()) << name;
    const tonemap::FrameResult g = tonemap::tone_map(image, with_zones("0"));
    for (size_t i = 0; i < g.image.data.size(); ++i)
      ASSERT_EQ(r.image.data[i], g.image.data[i]) << name;
  }
}

// A 2-pixel checkerboard of 0.01 / 100: every pixel finds its zone within the first scales,
// so auto stops early, with the 8-zone result; beside a flat half, only if the settled
// pixels are closed too.
TEST(AutoZones, StopsOnceEveryPixelHasItsZone) {
  const auto scenes = test::mixed_scenes(128, 64);
  for (const char* name : {"checker", "half checker"}) {
    const tonemap::Image& image = std::find_if(scenes.begin(), scenes.end(), [&](const auto& s) {
                                    return s.first == name;
                                  })->second;
    const tonemap::FrameResult r = tonemap::tone_map(image, with_zones("auto"));
    const tonemap::FrameResult eight = tonemap::tone_map(image, with_zones("8"));
    EXPECT_LT(r.zones_run, 8) << name;
    const tonemap::Image8 a = tonemap::encode_srgb8(r.image),
                          b = tonemap::encode_srgb8(eight.image);
    for (size_t i = 0; i < a.data.size(); ++i)
      ASSERT_LE(std::abs(a.data[i] - b.data[i]), 1) << name;
  }
}

// Ordinary photographs: the local operator changes them, so auto must not leave it out.
TEST(AutoZones, RealImagesRunEveryScale) {
  for (const char* name : {"city", "forest", "interior", "studio", "sunrise"}) {
    const tonemap::FrameResult r =
        tonemap::tone_map(tonemap::read_image(test::data_path(std::string("hdr/") + name + ".exr")),
                          with_zones("auto"));
    EXPECT_EQ(r.zones_run, 8) << name;
  }
}

TEST(AutoZones, ParametersParseAndValidate) {
  tonemap::ToneMapParams p;
  p.set_zones("auto");
  EXPECT_TRUE(p.auto_zones);
  EXPECT_EQ(p.zones, 8);
  EXPECT_EQ(p.zones_text(), "auto");
  p.set_zones("3");
  EXPECT_FALSE(p.auto_zones);
  EXPECT_EQ(p.zones_text(), "3");
  EXPECT_THROW(p.set_zones("9"), std::invalid_argument);
  EXPECT_THROW(p.set_zones(""), std::invalid_argument);
  EXPECT_THROW(p.set_zones("auto8"), std::invalid_argument);
  p.zone_tolerance = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.zone_tolerance = NAN;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
