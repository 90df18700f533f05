#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "test_support.hpp"
#include "tonemap/encode.hpp"

namespace {

TEST(Png, RoundTripOfEncodedBytes) {
  test::TempDir dir;
  for (int channels : {3, 4}) {
    tonemap::Image8 image(17, 5, channels);
    for (size_t i = 0; i < image.data.size(); ++i)
      image.data[i] = static_cast<unsigned char>(i * 37);
    tonemap::write_png(dir.file("a.png"), image);
    const tonemap::Image back = tonemap::read_image(dir.file("a.png"));
    EXPECT_EQ(back.channels, channels);
    EXPECT_EQ(tonemap::encode_srgb8(tonemap::convert_raster<double>(back)).data, image.data);
  }
}

TEST(Png, TruncatedFileIsReported) {
  test::TempDir dir;
  tonemap::Image8 image(64, 64, 3);
  for (size_t i = 0; i < image.data.size(); ++i)
    image.data[i] = static_cast<unsigned char>(i * 7919 >> 3);
  tonemap::write_png(dir.file("a.png"), image);
  const std::string bytes = test::read_text(dir.file("a.png"));
  test::write_text(dir.file("cut.png"), bytes.substr(0, bytes.size() / 2));
  const std::string message = test::io_error_of([&] { tonemap::read_image(dir.file("cut.png")); });
  EXPECT_EQ(message.rfind(dir.file("cut.png") + ": ", 0), 0u) << message;
  EXPECT_NE(message, "(no error)");
}

}  // namespace
