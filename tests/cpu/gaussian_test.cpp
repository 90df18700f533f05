// The fast path's blurs (cpu/gaussian.cpp) against the reference's on the same input: the
// direct kernels within their float rounding, the recursive filter within the distance of its
// impulse response from the reference's kernel, on every size (band seams, the tail columns
// past the 32-sample blocks, planes smaller than a kernel) and every zone.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cpu/gaussian.hpp"
#include "cpu_test_support.hpp"
#include "tonemap/reference.hpp"

namespace {

using cpu_test::kU;
using tonemap::cpu::Blur;

// One pass of radius r: the pair sum (x_-j + x_+j), its product with the weight and the
// accumulation of r + 1 terms, each of non-negative values: at most (r + 2) u of the exact
// pass; two passes and the weights' own rounding to float: (2 r + 5) u of the exact result.
double direct_bound(int zone) {
  return (2.0 * tonemap::gaussian_radius(tonemap::zone_scale(zone)) + 5) * kU;
}

tonemap::Plane random_plane(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> log_l(-3.0, 3.0);
  tonemap::Plane p(w, h, 1);
  for (double& v : p.data) v = static_cast<float>(std::pow(10.0, log_l(rng)));  // float inputs
  return p;
}

struct Size {
  int w, h;
};
// Bands are 64 rows, blocks 32 columns: sizes on and off both, and below every kernel.
constexpr Size kSizes[] = {{1, 1},   {1, 77},  {77, 1},    {3, 5},
                           {31, 64}, {32, 65}, {100, 129}, {257, 200}};

TEST(CpuGaussian, DirectIsTheReferencesKernelWithinFloatRounding) {
  for (const Size& size : kSizes) {
    const tonemap::Plane in = random_plane(size.w, size.h, size.w * 131 + size.h);
    const tonemap::cpu::FloatPlane fin = cpu_test::to_float_plane(in);
    tonemap::cpu::FloatPlane out(size.w, size.h);
    for (int zone = 0; zone < tonemap::kMaxZones; ++zone) {
      const tonemap::Plane want = tonemap::gaussian_blur(in, tonemap::zone_scale(zone));
      tonemap::cpu::gaussian_blur(fin, out, zone, {});
      const double bound = direct_bound(zone);
      for (int y = 0; y < size.h; ++y) {
        for (int x = 0; x < size.w; ++x) {
          ASSERT_NEAR(out.at(x, y), want.at(x, y), bound * want.at(x, y))
              << size.w << "x" << size.h << " zone " << zone << " at " << x << "," << y;
        }
      }
    }
  }
}

TEST(CpuGaussian, ConstantPlaneStaysConstantAndTheLargestFloatsStayFinite) {
  for (float c : {0.25f, std::numeric_limits<float>::max()}) {
    tonemap::cpu::FloatPlane in(70, 90), out(70, 90);
    for (int y = 0; y < 90; ++y) std::fill(in.row(y), in.row(y) + 70, c);
    for (Blur blur : {Blur::Direct, Blur::Recursive}) {
      for (int zone = 0; zone < tonemap::kMaxZones; ++zone) {
        tonemap::cpu::gaussian_blur(in, out, zone, cpu_test::with_threads(0, blur));
        // Direct: the weights sum to 1 within the bound. Recursive: its gain is normalised to 1
        // in double, but a fourth-order recursion's steady state moves by each coefficient's
        // rounding times sum |d_i| / (1 + sum d_i), about 1100 for zone 7's poles (modulus
        // e^(-1.72 / 6.7), angles 0.094 and 0.30 rad): 2^-13 relative.
        const bool direct = blur == Blur::Direct || zone < tonemap::cpu::kFirstRecursiveZone;
        const double bound = direct ? direct_bound(zone) : 0x1p-13;
        for (int y = 0; y < 90; ++y) {
          for (int x = 0; x < 70; ++x) {
            ASSERT_TRUE(std::isfinite(out.at(x, y)));
            ASSERT_NEAR(out.at(x, y), c, bound * c) << zone << " " << x << "," << y;
          }
        }
      }
    }
  }
}

// The recursive filter is an approximation: its impulse response (measured here where no edge
// reaches it) is within 2 x 7.3e-4 in L1 of the reference's 2-D kernel for zones 5..7 (the
// 1-D distance, computed from Deriche's constants in gaussian.cpp, twice for the separable
// product), so a blurred image is off by at most that times the largest value within reach;
// below kFirstRecursiveZone it is the direct kernel. One impulse sits in the middle of a band,
// one on the last row of a band: the next band's halo must see it.
TEST(CpuGaussian, RecursiveImpulseResponseIsNearTheReferenceKernel) {
  const int n = 301;
  for (const int row : {150, tonemap::cpu::kBandRows - 1}) {
    tonemap::Plane delta(n, n, 1, 0.0);
    delta.at(150, row) = 1.0;
    const tonemap::cpu::FloatPlane in = cpu_test::to_float_plane(delta);
    tonemap::cpu::FloatPlane out(n, n);
    for (int zone = 0; zone < tonemap::kMaxZones; ++zone) {
      SCOPED_TRACE("zone " + std::to_string(zone) + ", impulse on row " + std::to_string(row));
      tonemap::cpu::gaussian_blur(in, out, zone, cpu_test::with_threads(0, Blur::Recursive));
      const tonemap::Plane want = tonemap::gaussian_blur(delta, tonemap::zone_scale(zone));
      double l1 = 0, lowest = 0;
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          l1 += std::abs(out.at(x, y) - want.at(x, y));
          lowest = std::min(lowest, static_cast<double>(out.at(x, y)));
        }
      }
      EXPECT_EQ(lowest, 0.0) << "the blur's output is clamped at 0";
      if (zone < tonemap::cpu::kFirstRecursiveZone) {
        EXPECT_LT(l1, 1e-6);  // direct: float rounding of a kernel of sum 1
      } else {
        EXPECT_LT(l1, 2 * 7.3e-4);
        EXPECT_GT(l1, 1e-5) << "not the direct kernel";
      }
    }
  }
}

// A recursive band starts its vertical recursions kHaloSigmas sigma above and below itself,
// from the steady state of the rows there: a plane shifted by one row (so every band seam
// falls elsewhere) blurs to the same rows shifted, within what is left of the start's error
// after the halo (2^-24 of the values' range, here [0.5, 2]) and the rounding of the two
// recursions, which the fourth-order direct form amplifies as it does its coefficients'
// (2^-13, above), far from the top and bottom edges. A halo of 3 sigma leaves e^(-1.72 x 3):
// 0.6 % of the range.
TEST(CpuGaussian, RecursiveBandsSeeAcrossTheirSeams) {
  const int w = 40, h = 400;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> value(0.5f, 2.0f);
  tonemap::cpu::FloatPlane a(w, h), b(w, h), va(w, h), vb(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) a.at(x, y) = value(rng);
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) b.at(x, y) = a.at(x, std::max(0, y - 1));
  }
  for (int zone = tonemap::cpu::kFirstRecursiveZone; zone < tonemap::kMaxZones; ++zone) {
    tonemap::cpu::gaussian_blur(a, va, zone, cpu_test::with_threads(0, Blur::Recursive));
    tonemap::cpu::gaussian_blur(b, vb, zone, cpu_test::with_threads(0, Blur::Recursive));
    for (int y = 100; y < h - 100; ++y) {
      for (int x = 0; x < w; ++x)
        ASSERT_NEAR(vb.at(x, y + 1), va.at(x, y), 0x1p-13 * va.at(x, y)) << zone << " row " << y;
    }
  }
}

TEST(CpuGaussian, BandsAndThreadsDoNotChangeTheResult) {
  const tonemap::cpu::FloatPlane in = cpu_test::to_float_plane(random_plane(300, 333, 9));
  for (Blur blur : {Blur::Direct, Blur::Recursive}) {
    tonemap::cpu::FloatPlane one(300, 333), many(300, 333);
    tonemap::cpu::gaussian_blur(in, one, 7, cpu_test::with_threads(1, blur));
    for (int threads : {2, 5}) {
      tonemap::cpu::gaussian_blur(in, many, 7, cpu_test::with_threads(threads, blur));
      for (int y = 0; y < 333; ++y) {
        for (int x = 0; x < 300; ++x) ASSERT_EQ(many.at(x, y), one.at(x, y)) << threads;
      }
    }
  }
}

}  // namespace
