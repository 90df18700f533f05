#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.hpp"
#include "test_support.hpp"

namespace {

tonemap::Image ramp(int w, int h) {
  tonemap::Image image(w, h, 3);
  for (size_t i = 0; i < image.pixels(); ++i) {
    for (int c = 0; c < 3; ++c)
      image.pixel(i)[c] = static_cast<float>(std::pow(2.0, (i % 97) / 4.0 - 12.0) * (c + 1));
  }
  return image;
}

TEST(RadianceHdr, RoundTripWithinRgbePrecision) {
  test::TempDir dir;
  for (int w : {5, 64}) {  // short rows are flat, long rows run-length encoded
    const tonemap::Image image = ramp(w, 9);
    tonemap::write_radiance_hdr(dir.file("a.hdr"), image);
    const tonemap::Image back = tonemap::read_image(dir.file("a.hdr"));
    ASSERT_EQ(back.width, w);
    for (size_t i = 0; i < image.data.size(); ++i) {
      // RGBE keeps 8 mantissa bits relative to the largest channel of the pixel.
      const size_t p = i / 3 * 3;
      const float largest = std::max({image.data[p], image.data[p + 1], image.data[p + 2]});
      EXPECT_NEAR(back.data[i], image.data[i], largest / 128.0);
    }
  }
}

TEST(RadianceHdr, TruncatedAndCorruptFiles) {
  test::TempDir dir;
  tonemap::write_radiance_hdr(dir.file("good.hdr"), ramp(64, 32));
  const std::string bytes = test::read_text(dir.file("good.hdr"));
  test::write_text(dir.file("cut.hdr"), bytes.substr(0, bytes.size() - 100));
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(dir.file("cut.hdr")); }),
            dir.file("cut.hdr") + ": truncated Radiance .hdr file");
  test::write_text(dir.file("header.hdr"), "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 10\n");
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(dir.file("header.hdr")); }),
            dir.file("header.hdr") + ": invalid image size 10x0");
  // A zero run length would make stb_image loop forever.
  std::string zero_run = bytes;
  zero_run[zero_run.find("+X 64\n") + 6 + 4] = 0;
  test::write_text(dir.file("zero.hdr"), zero_run);
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(dir.file("zero.hdr")); }),
            dir.file("zero.hdr") + ": corrupt Radiance .hdr data (zero run length in row 0)");
  test::write_text(dir.file("huge.hdr"), "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 40000 +X 10\n");
  EXPECT_EQ(
      test::io_error_of([&] { tonemap::read_image(dir.file("huge.hdr")); }),
      dir.file("huge.hdr") + ": image size 10x40000 exceeds the limit of 32768 pixels a side");
}

}  // namespace
