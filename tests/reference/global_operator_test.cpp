#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "tonemap/io.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(GlobalOperator, Equation3) {
  tonemap::Plane l(4, 1, 1);
  l.data = {0.0, 0.5, 1.0, 1e300};
  const tonemap::Plane ld = tonemap::global_operator(l, kInf);
  EXPECT_EQ(ld.data[0], 0.0);
  EXPECT_DOUBLE_EQ(ld.data[1], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(ld.data[2], 0.5);
  EXPECT_DOUBLE_EQ(ld.data[3], 1.0);
}

TEST(GlobalOperator, BurnOutMapsWhiteToOne) {
  tonemap::Plane l(3, 1, 1);
  l.data = {0.25, 2.0, 7.0};
  const double white = tonemap::resolve_white(tonemap::White{tonemap::White::Mode::Max}, l);
  EXPECT_EQ(white, 7.0);
  const tonemap::Plane ld = tonemap::global_operator(l, white);
  EXPECT_DOUBLE_EQ(ld.data[2], 1.0);
  EXPECT_DOUBLE_EQ(ld.data[0], 0.25 * (1 + 0.25 / 49.0) / 1.25);
  EXPECT_EQ(tonemap::resolve_white(tonemap::White::parse("3.5"), l), 3.5);
  EXPECT_EQ(tonemap::resolve_white(tonemap::White::parse("inf"), l), kInf);
}

// An all-black frame has no white to burn out: white = max falls back to +inf (Eq. 3), and
// the frame, tone-mapped whole or streamed, stays black: log-average exp(log(delta)) = delta.
TEST(GlobalOperator, BlackImageWithMaxWhiteStaysBlack) {
  tonemap::Plane l(8, 8, 1, 0.0);
  EXPECT_EQ(tonemap::resolve_white(tonemap::White{tonemap::White::Mode::Max}, l), kInf);
  const tonemap::Image black(8, 8, 3, 0.0f);
  tonemap::ToneMapParams params;
  params.white = tonemap::White{tonemap::White::Mode::Max};
  const tonemap::FrameResult r = tonemap::tone_map(black, params);
  EXPECT_EQ(r.white, kInf);
  // exp(log(delta)): half an ulp of |log delta| = 11.5 becomes a relative error, 8.9e-16.
  EXPECT_NEAR(r.log_average, params.delta, 1e-15 * params.delta);
  for (double v : r.image.data) EXPECT_EQ(v, 0.0);
  size_t rows = 0;
  const tonemap::FrameResult streamed =
      tonemap::tone_map_global_rows(black, params, {}, [&](int, const double* row) {
        for (int i = 0; i < 8 * 3; ++i) EXPECT_EQ(row[i], 0.0);
        ++rows;
      });
  EXPECT_EQ(rows, 8u);
  EXPECT_EQ(streamed.white, kInf);
}

// The streamed global operator (what hdrtm map runs with zones = 0) is tone_map's result to
// the bit, with its statistics, on the real images and on a frame of every sanitised kind,
// for each white mode, a tiny white, saturations 0 and 1 and an adapted key.
TEST(GlobalOperator, StreamedRowsAreToneMapExactly) {
  std::vector<tonemap::Image> images;
  for (const char* name : {"city", "forest", "interior", "studio", "sunrise"})
    images.push_back(tonemap::read_image(test::data_path(std::string("hdr/") + name + ".exr")));
  tonemap::Image odd(7, 5, 4, 0.25f);  // RGBA with NaN, infinities, negatives and alpha
  const float specials[] = {
      std::numeric_limits<float>::quiet_NaN(), HUGE_VALF, -HUGE_VALF, -2.0f, 1e30f, 3e-41f, 0.0f};
  for (size_t i = 0; i < odd.data.size(); ++i) odd.data[i] = i % 3 ? specials[i % 7] : 0.5f;
  images.push_back(odd);
  struct Variant {
    const char* white;
    double saturation;
    bool adapted;
  };
  for (const Variant v :
       {Variant{"inf", 0.6, false}, Variant{"max", 1.0, false}, Variant{"2.5", 0.0, false},
        Variant{"1e-20", 0.6, false}, Variant{"inf", 0.6, true}}) {
    tonemap::ToneMapParams params;
    params.white = tonemap::White::parse(v.white);
    params.saturation = v.saturation;
    tonemap::KeyLuminance key;
    if (v.adapted) key = [](double log_average) { return 3.0 * log_average; };
    for (const tonemap::Image& image : images) {
      const tonemap::FrameResult whole = tonemap::tone_map(image, params, key);
      const size_t row_size = static_cast<size_t>(image.width) * image.channels;
      int next = 0;
      const tonemap::FrameResult streamed =
          tonemap::tone_map_global_rows(image, params, key, [&](int y, const double* row) {
            ASSERT_EQ(y, next++);
            ASSERT_TRUE(std::equal(row, row + row_size, &whole.image.at(0, y)))
                << v.white << ", row " << y;
          });
      EXPECT_EQ(next, image.height);
      EXPECT_EQ(streamed.log_average, whole.log_average);
      EXPECT_EQ(streamed.key_luminance, whole.key_luminance);
      EXPECT_EQ(streamed.white, whole.white);
      EXPECT_EQ(streamed.sanitized.total(), whole.sanitized.total());
      EXPECT_EQ(streamed.sanitized.nan, whole.sanitized.nan);
      EXPECT_EQ(streamed.sanitized.negative, whole.sanitized.negative);
    }
  }
}

}  // namespace
