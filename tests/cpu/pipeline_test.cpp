// One frame through the fast path (cpu::tone_map) against the reference's tone_map: the real
// images at every zone count and two saturations, the synthetic extremes, every white mode, a
// sequence with adaptation, alpha, and the same result on any number of threads.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cpu_test_support.hpp"
#include "scenes.hpp"
#include "tonemap/adaptation.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/metrics.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace {

using cpu_test::kU;
using tonemap::cpu::Blur;

struct Agreement {
  double within_one_code = 0;  // fraction of pixels within one 8-bit code in every channel
  double rms_percent = 0;      // Eq. 7 of the linear display values, over those pixels
};

// Eq. 7's relative error (floor 1e-3, operator.md §10) over the pixels within one code: the
// ones whose zone both choose; the others (a pixel whose activity lies within rounding of
// epsilon takes another zone, by any amount) are what within_one_code counts.
Agreement agreement(const tonemap::ImageD& want, const tonemap::Image& got) {
  const tonemap::Image8 a = tonemap::encode_srgb8(want);
  const tonemap::Image8 b = tonemap::cpu::encode_srgb8(got, false, 0, {});
  size_t within = 0;
  double squares = 0;
  for (size_t i = 0; i < got.pixels(); ++i) {
    bool ok = true;
    for (int c = 0; c < 3; ++c) ok &= std::abs(a.pixel(i)[c] - b.pixel(i)[c]) <= 1;
    if (!ok) continue;
    ++within;
    for (int c = 0; c < 3; ++c) {
      const double p = want.pixel(i)[c], e = (got.pixel(i)[c] - p) / std::max(std::abs(p), 1e-3);
      squares += e * e;
    }
  }
  return {static_cast<double>(within) / got.pixels(),
          within ? 100 * std::sqrt(squares / (3.0 * within)) : 0.0};
}

// Every linear output is a float, finite and non-negative.
void expect_defined(const tonemap::Image& out, const std::string& what) {
  size_t bad = 0;
  for (float v : out.data) bad += !(std::isfinite(v) && v >= 0.0f);
  EXPECT_EQ(bad, 0u) << what;
}

// A pixel whose zone both choose is within the local operator's bound, (2 r + 7) u (its test),
// plus colour recovery's (about 2^-20 + 3 u); in 8 bits that is within one code, which only a
// pixel whose activity lies within float's rounding of epsilon may miss (1e-3 of the pixels at
// most, local_operator_test.cpp): at least 99.9 % within one code, and over those an RMS of
// at most 100 (2^-20 + 64 u) % = 4.7e-4 %, doubled for the log-average's share.
constexpr double kWithinOneCode = 0.999;
constexpr double kRmsPercent = 2 * 100 * (0x1p-20 + 64 * kU);

TEST(CpuToneMap, RealImagesAgreeWithTheReferenceAtEveryZoneCount) {
  for (const std::string& name : cpu_test::real_images()) {
    const tonemap::Image image = cpu_test::real_image(name);
    for (const char* zones : {"0", "1", "2", "3", "4", "5", "6", "7", "8", "auto"}) {
      for (double saturation : {0.6, 1.0}) {
        SCOPED_TRACE(name + ", zones " + zones + ", saturation " + std::to_string(saturation));
        tonemap::ToneMapParams p;
        p.set_zones(zones);
        p.saturation = saturation;
        const tonemap::FrameResult want = tonemap::tone_map(image, p);
        tonemap::Image got = image;
        const tonemap::FrameResult r = tonemap::cpu::tone_map(got, p);
        expect_defined(got, "fast path");
        const Agreement a = agreement(want.image, got);
        EXPECT_GE(a.within_one_code, kWithinOneCode);
        EXPECT_LE(a.rms_percent, kRmsPercent);
        EXPECT_EQ(r.sanitized.total(), want.sanitized.total());
        EXPECT_NEAR(r.log_average, want.log_average, 3e-7 * want.log_average);
        EXPECT_EQ(r.zones_run, want.zones_run);
        EXPECT_EQ(r.settled_pixels, want.settled_pixels);
      }
    }
  }
}

// The gamut stage (cpu/gamut.cpp) and the lift cap: the reference's fit_gamut in double on the
// fast path's colours, so within the same bounds, globally and locally; saturation 1 takes
// bright colours past 1, and a cap at half the image's own a / L̄w binds.
TEST(CpuToneMap, GamutAndMaxLiftAgreeWithTheReference) {
  for (const std::string& name : cpu_test::real_images()) {
    const tonemap::Image image = cpu_test::real_image(name);
    for (tonemap::Gamut g : {tonemap::Gamut::Scale, tonemap::Gamut::Desaturate}) {
      for (const char* zones : {"0", "4"}) {
        SCOPED_TRACE(name + ", " + tonemap::gamut_name(g) + ", zones " + zones);
        tonemap::ToneMapParams p;
        p.set_zones(zones);
        p.saturation = 1.0;
        p.gamut = g;
        p.max_lift = 0.5 * p.key / tonemap::log_average(tonemap::luminance(image), p.delta);
        const tonemap::FrameResult want = tonemap::tone_map(image, p);
        tonemap::Image got = image;
        tonemap::cpu::tone_map(got, p);
        const Agreement a = agreement(want.image, got);
        EXPECT_GE(a.within_one_code, kWithinOneCode);
        EXPECT_LE(a.rms_percent, kRmsPercent);
        p.max_lift = std::numeric_limits<double>::infinity();
        EXPECT_NE(tonemap::tone_map(image, p).image.data, want.image.data) << "the cap binds";
      }
    }
  }
}

// The recursive blur's approximation (gaussian_test.cpp) moves activities by up to 1.5e-3 of
// the surround: more pixels change zone, still few.
TEST(CpuToneMap, RecursiveBlurStaysCloseOnTheRealImages) {
  for (const std::string& name : cpu_test::real_images()) {
    SCOPED_TRACE(name);
    const tonemap::Image image = cpu_test::real_image(name);
    tonemap::ToneMapParams p;
    p.zones = 8;
    tonemap::Image got = image;
    tonemap::cpu::tone_map(got, p, {}, cpu_test::with_threads(0, Blur::Recursive));
    expect_defined(got, "recursive");
    const Agreement a = agreement(tonemap::tone_map(image, p).image, got);
    EXPECT_GE(a.within_one_code, 0.995);
    EXPECT_LE(a.rms_percent, 0.5);  // V within 1.5e-3 of the surround, activities too
  }
}

TEST(CpuToneMap, LibmMathAgreesAsThePolynomialDoes) {
  const tonemap::Image image = cpu_test::real_image("studio");
  tonemap::ToneMapParams p;
  p.zones = 8;
  tonemap::cpu::Options libm;
  libm.math = tonemap::cpu::Math::Libm;
  tonemap::Image got = image;
  tonemap::cpu::tone_map(got, p, {}, libm);
  const Agreement a = agreement(tonemap::tone_map(image, p).image, got);
  EXPECT_GE(a.within_one_code, kWithinOneCode);
  EXPECT_LE(a.rms_percent, kRmsPercent);
}

// The generated scenes of zones = auto, and the extremes of docs/stability.md: defined output
// for every option, and the reference's within one code.
TEST(CpuToneMap, GeneratedAndExtremeScenesAgreeWithTheReference) {
  std::vector<std::pair<std::string, tonemap::Image>> scenes = test::low_range_scenes(256, 128);
  for (auto& s : test::mixed_scenes(256, 128)) scenes.push_back(std::move(s));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  tonemap::Image specials(64, 48, 3, 0.5f);
  for (size_t i = 0; i < specials.data.size(); ++i) {
    const int k = i % 11;
    if (k < 3) specials.data[i] = k == 0 ? nan : k == 1 ? inf : -inf;
  }
  scenes.emplace_back("NaN and infinities", specials);
  scenes.emplace_back("one pixel", tonemap::Image(1, 1, 3, 3.0f));
  scenes.emplace_back("one column",
                      test::grey_image(1, 257, [](int, int y) { return 0.01f * (1 + y); }));
  scenes.emplace_back("one row",
                      test::grey_image(257, 1, [](int x, int) { return 0.01f * (1 + x); }));
  for (const auto& [name, image] : scenes) {
    for (const char* zones : {"0", "8", "auto"}) {
      SCOPED_TRACE(name + ", zones " + zones);
      tonemap::ToneMapParams p;
      p.set_zones(zones);
      const tonemap::FrameResult want = tonemap::tone_map(image, p);
      for (Blur blur : {Blur::Direct, Blur::Recursive}) {
        tonemap::Image got = image;
        tonemap::cpu::tone_map(got, p, {}, cpu_test::with_threads(0, blur));
        expect_defined(got, tonemap::cpu::blur_name(blur));
        if (blur == Blur::Direct) {
          EXPECT_GE(agreement(want.image, got).within_one_code, kWithinOneCode);
        }
      }
    }
  }
}

TEST(CpuToneMap, EveryWhiteModeAndWhitePointStaysFinite) {
  const tonemap::Image image = cpu_test::real_image("studio");
  std::vector<tonemap::White> whites = {tonemap::White::parse("inf"), tonemap::White::parse("max")};
  for (int e = -300; e <= 300; e += 50)
    whites.push_back({tonemap::White::Mode::Value, std::pow(10.0, e)});
  for (const tonemap::White& white : whites) {
    SCOPED_TRACE(white.to_string());
    tonemap::ToneMapParams p;
    p.white = white;
    const tonemap::FrameResult want = tonemap::tone_map(image, p);
    tonemap::Image got = image;
    const tonemap::FrameResult r = tonemap::cpu::tone_map(got, p);
    expect_defined(got, "white");
    // White = max is the largest L, Lw / Lbar: Lbar's bound (luminance_test.cpp).
    if (std::isinf(want.white)) {
      EXPECT_EQ(r.white, want.white);
    } else {
      EXPECT_NEAR(r.white, want.white, 3e-7 * want.white);
    }
    EXPECT_GE(agreement(want.image, got).within_one_code, kWithinOneCode);
  }
}

// A sequence: the adaptation state is fed with each frame's log-average, which is within
// 3e-7 of the reference's (luminance_test.cpp), so the key luminance is too.
TEST(CpuToneMap, SequenceAdaptsAsTheReference) {
  const tonemap::Image dark(32, 16, 3, 0.01f), bright(32, 16, 3, 10.0f);
  tonemap::Adaptation ref_state, cpu_state;
  for (int f = 0; f < 12; ++f) {
    const tonemap::Image& frame = f < 3 ? dark : bright;
    tonemap::ToneMapParams p;
    p.zones = 8;
    const tonemap::FrameResult want =
        tonemap::tone_map(frame, p, [&](double l) { return ref_state.update(l, 1.0 / 30); });
    tonemap::Image got = frame;
    const tonemap::FrameResult r =
        tonemap::cpu::tone_map(got, p, [&](double l) { return cpu_state.update(l, 1.0 / 30); });
    EXPECT_NEAR(r.key_luminance, want.key_luminance, 3e-7 * want.key_luminance) << f;
    EXPECT_GE(agreement(want.image, got).within_one_code, 1.0) << f;
  }
}

TEST(CpuToneMap, AlphaIsSanitisedAndKept) {
  tonemap::Image image(40, 30, 4);
  for (size_t i = 0; i < image.pixels(); ++i) {
    float* p = image.pixel(i);
    p[0] = 0.1f * (i % 7), p[1] = 0.05f * (i % 5), p[2] = 0.3f;
    p[3] = i % 13 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.01f * (i % 100);
  }
  for (int zones : {0, 8}) {
    tonemap::ToneMapParams p;
    p.zones = zones;
    const tonemap::FrameResult want = tonemap::tone_map(image, p);
    tonemap::Image got = image;
    tonemap::cpu::tone_map(got, p);
    for (size_t i = 0; i < image.pixels(); ++i) ASSERT_EQ(got.pixel(i)[3], want.image.pixel(i)[3]);
    EXPECT_GE(agreement(want.image, got).within_one_code, kWithinOneCode);
  }
}

TEST(CpuToneMap, TheNumberOfThreadsDoesNotChangeTheResult) {
  const tonemap::Image image = cpu_test::real_image("city");
  for (const char* zones : {"0", "8", "auto"}) {
    for (Blur blur : {Blur::Direct, Blur::Recursive}) {
      tonemap::ToneMapParams p;
      p.set_zones(zones);
      tonemap::Image one = image;
      const tonemap::FrameResult r1 =
          tonemap::cpu::tone_map(one, p, {}, cpu_test::with_threads(1, blur));
      for (int threads : {2, 3}) {
        tonemap::Image many = image;
        const tonemap::FrameResult r =
            tonemap::cpu::tone_map(many, p, {}, cpu_test::with_threads(threads, blur));
        EXPECT_EQ(many.data, one.data) << zones << ", " << threads << " threads";
        EXPECT_EQ(r.log_average, r1.log_average);
        EXPECT_EQ(r.zone_counts, r1.zone_counts);
      }
    }
  }
}

TEST(CpuToneMap, RefusesWhatTheReferenceRefuses) {
  tonemap::Image grey(4, 4, 1, 1.0f);
  EXPECT_THROW(tonemap::cpu::tone_map(grey, {}), std::invalid_argument);
  tonemap::Image image(4, 4, 3, 1.0f);
  tonemap::ToneMapParams p;
  p.key = -1;
  EXPECT_THROW(tonemap::cpu::tone_map(image, p), std::invalid_argument);
  EXPECT_THROW(tonemap::cpu::tone_map(image, {}, [](double) { return 0.0; }),
               std::invalid_argument);
}

}  // namespace
