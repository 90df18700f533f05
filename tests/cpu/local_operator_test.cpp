// The fast path's local operator (cpu/local_operator.cpp) against the reference's on the real
// images at every zone count: every pixel whose zone the reference chose with a margin above
// float's rounding has the reference's zone and Ld within the rounding of its blur; the pixels
// whose activity lies within that rounding of epsilon (which either may send to the next
// zone) are counted, and few.
#include <gtest/gtest.h>

#include <cmath>

#include "cpu_test_support.hpp"
#include "tonemap/reference.hpp"

namespace {

using cpu_test::kU;

// V in float is within e_V = (2 r + 5) u of the reference's (gaussian_test.cpp), r = 27 at
// most. |V_i - V_i+1| > eps (s + V_i) in float then moves by e_V (V_i + V_i+1) plus 3 u of
// each side; relative to s + V_i, with V_i+1 <= V_i (1 + |A|), that is below
// e_V (2 + |A| + eps) + 4 u: activities within kAmbiguous of epsilon may go either way.
constexpr double kVBound = (2 * 27 + 5) * kU;
constexpr double kAmbiguous = kVBound * 2.2 + 4 * kU;
// Ld = Lw / (Lbar / a + V): V's bound, Lw's rounding to float and Ld's.
constexpr double kDisplayBound = kVBound + 2 * kU;

struct Reference {
  tonemap::LocalOperatorResult result;
  std::vector<double> margin;  // per pixel: how far its deciding activities are from epsilon
};

// The reference on the scaled luminance of the fast path's own Lw, and each pixel's margin:
// the smallest ||A_i| - eps| / (1 + |A_i|) over the scales it was compared at.
Reference reference_of(const tonemap::cpu::FloatPlane& lw, double key_luminance,
                       const tonemap::ToneMapParams& p) {
  Reference r;
  const tonemap::Plane scaled =
      tonemap::scale_luminance(cpu_test::to_plane(lw), p.key, key_luminance);
  r.result = tonemap::local_operator(scaled, p.key, p.phi, p.epsilon, p.zones);
  std::vector<tonemap::Plane> v;
  for (int i = 0; i < p.zones; ++i)
    v.push_back(tonemap::gaussian_blur(scaled, tonemap::zone_scale(i)));
  r.margin.assign(scaled.pixels(), HUGE_VAL);
  for (size_t q = 0; q < scaled.pixels(); ++q) {
    const int m = r.result.zone.data[q];
    for (int i = 0; i <= std::min(m, p.zones - 2); ++i) {
      const double s = tonemap::zone_scale(i);
      const double a =
          (v[i].data[q] - v[i + 1].data[q]) / (std::exp2(p.phi) * p.key / (s * s) + v[i].data[q]);
      r.margin[q] = std::min(r.margin[q], std::abs(std::abs(a) - p.epsilon));
    }
  }
  return r;
}

TEST(CpuLocalOperator, EveryUnambiguousPixelHasTheReferencesZoneAndLd) {
  for (const std::string& name : cpu_test::real_images()) {
    const tonemap::Image image = cpu_test::real_image(name);
    tonemap::cpu::FloatPlane lw(image.width, image.height);
    tonemap::cpu::luminance(image, lw, {});
    const double key_luminance = tonemap::cpu::log_average(lw, 1e-5, {});
    for (int zones : {1, 2, 5, 8}) {
      SCOPED_TRACE(name + ", " + std::to_string(zones) + " zones");
      tonemap::ToneMapParams p;
      p.zones = zones;
      const Reference ref = reference_of(lw, key_luminance, p);
      tonemap::cpu::FloatPlane display(image.width, image.height);
      const tonemap::cpu::LocalResult got =
          tonemap::cpu::local_operator(lw, key_luminance, p, nullptr, display, {});
      size_t ambiguous = 0, off = 0;
      for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
          const size_t q = static_cast<size_t>(y) * image.width + x;
          const double want = ref.result.display.data[q];
          const bool within = std::abs(display.at(x, y) - want) <= kDisplayBound * want + 1e-38;
          if (ref.margin[q] <= kAmbiguous * (1 + p.epsilon)) {
            ++ambiguous;
          } else if (!within) {
            ++off;
            ADD_FAILURE() << "pixel " << x << "," << y << ": Ld " << display.at(x, y) << " against "
                          << want << ", margin " << ref.margin[q];
          }
        }
      }
      EXPECT_EQ(off, 0u);
      // Data, not a bound: on the real images the activities of 1.8e-4 of the pixels at most lie
      // that near epsilon (forest, 8 zones: 96 pixels); what pipeline_test.cpp admits is 1e-3.
      EXPECT_LE(ambiguous, image.pixels() / 1000);
      size_t count_difference = 0;
      for (int z = 0; z < zones; ++z) {
        count_difference += static_cast<size_t>(std::abs(
            static_cast<long>(got.zone_counts[z]) - static_cast<long>(ref.result.zone_counts[z])));
      }
      EXPECT_LE(count_difference, 2 * ambiguous);
      EXPECT_EQ(got.zones_run, ref.result.zones_run);
      EXPECT_EQ(got.settled_pixels, 0u);
    }
  }
}

// docs/stability.md's closed forms: a constant plane takes the last zone everywhere with Ld =
// L / (1 + L); a 1e-6/1e6 checkerboard takes the first; a ramp growing 2.3 % a pixel the last.
TEST(CpuLocalOperator, ConstantCheckerboardAndRampTakeTheirZones) {
  auto plane = [](int w, int h, auto f) {
    tonemap::cpu::FloatPlane p(w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) p.at(x, y) = f(x, y);
    }
    return p;
  };
  tonemap::ToneMapParams p;
  p.zones = 8;
  struct Case {
    const char* name;
    tonemap::cpu::FloatPlane lw;
    int zone;
  } cases[] = {
      {"constant", plane(40, 70, [](int, int) { return 0.7f; }), 7},
      {"checkerboard", plane(64, 64, [](int x, int y) { return (x + y) % 2 ? 1e6f : 1e-6f; }), 0},
      {"ramp", plane(1200, 4, [](int x, int) { return std::pow(10.0f, x / 100.0f - 6.0f); }), 7},
  };
  for (Case& c : cases) {
    tonemap::cpu::FloatPlane display(c.lw.width(), c.lw.height());
    const tonemap::cpu::LocalResult r =
        tonemap::cpu::local_operator(c.lw, 0.7, p, nullptr, display, {});
    EXPECT_EQ(r.zone_counts[c.zone], c.lw.size()) << c.name;
    if (std::string(c.name) == "constant") {
      const double l = 0.18, ld = l / (1 + l);  // L = a Lw / Lbar = 0.18
      for (int y = 0; y < c.lw.height(); ++y) {
        for (int x = 0; x < c.lw.width(); ++x)
          ASSERT_NEAR(display.at(x, y), ld, kDisplayBound * ld);
      }
    }
  }
}

// zones = auto: settled pixels take the global operator, Lw / (Lbar / a + Lw), and no blur runs
// for a band all of whose pixels are settled.
TEST(CpuLocalOperator, SettledPixelsTakeTheGlobalOperator) {
  tonemap::cpu::FloatPlane lw(64, 130);
  for (int y = 0; y < 130; ++y) {
    for (int x = 0; x < 64; ++x) lw.at(x, y) = y < 64 ? 0.5f : 0.5f + 0.4f * ((x * 7 + y) % 3);
  }
  tonemap::SettledBlocks settled;
  settled.width = 8;
  settled.height = 17;
  settled.settled.assign(8 * 17, 0);
  for (int b = 0; b < 8 * 8; ++b) settled.settled[b] = 1;  // the first 64 rows: one band
  tonemap::ToneMapParams p;
  p.zones = 8;
  tonemap::cpu::FloatPlane display(64, 130);
  const tonemap::cpu::LocalResult r =
      tonemap::cpu::local_operator(lw, 0.5, p, &settled, display, {});
  EXPECT_EQ(r.settled_pixels, 64u * 64u);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const double l = 0.18 * lw.at(x, y) / 0.5;
      ASSERT_NEAR(display.at(x, y), l / (1 + l), 2 * kU * l) << x << "," << y;
    }
  }
  size_t counted = r.settled_pixels;
  for (size_t c : r.zone_counts) counted += c;
  EXPECT_EQ(counted, lw.size());
}

}  // namespace
