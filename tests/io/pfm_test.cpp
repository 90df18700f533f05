#include <gtest/gtest.h>

#include <cstring>

#include "io_test_util.hpp"
#include "test_support.hpp"

namespace {

TEST(Pfm, RoundTripIsExactAndRowsAreBottomUp) {
  test::TempDir dir;
  tonemap::Image image(3, 2, 3);
  for (size_t i = 0; i < image.data.size(); ++i)
    image.data[i] = static_cast<float>(i) * 1.5f - 2.0f;
  tonemap::write_pfm(dir.file("a.pfm"), image);
  EXPECT_EQ(tonemap::read_image(dir.file("a.pfm")).data, image.data);
  // The first stored row is the bottom one.
  const std::string bytes = test::read_text(dir.file("a.pfm"));
  float first;
  std::memcpy(&first, bytes.data() + std::string("PF\n3 2\n-1.0\n").size(), 4);
  EXPECT_EQ(first, image.at(0, 1, 0));
}

TEST(Pfm, GreyAndBigEndianFiles) {
  test::TempDir dir;
  std::string grey = "Pf\n2 1\n1.0\n";
  const unsigned char be[8] = {0x3f, 0x80, 0, 0, 0x40, 0, 0, 0};  // 1.0f, 2.0f big-endian
  grey.append(reinterpret_cast<const char*>(be), 8);
  test::write_text(dir.file("g.pfm"), grey);
  const tonemap::Image image = tonemap::read_image(dir.file("g.pfm"));
  EXPECT_EQ(image.data, (std::vector<float>{1, 1, 1, 2, 2, 2}));
}

TEST(Pfm, BadFilesGetPreciseMessages) {
  test::TempDir dir;
  const std::string p = dir.file("bad.pfm");
  auto message_for = [&](const std::string& contents) {
    test::write_text(p, contents);
    return test::io_error_of([&] { tonemap::read_image(p); });
  };
  EXPECT_EQ(message_for("PF\n0 4\n-1.0\n"), p + ": invalid image size 0x4");
  EXPECT_EQ(message_for("PF\n-3 4\n-1.0\n"), p + ": invalid image size -3x4");
  EXPECT_EQ(message_for("PF\n99999 4\n-1.0\n"),
            p + ": image size 99999x4 exceeds the limit of 32768 pixels a side");
  EXPECT_EQ(message_for("PF\n2 x\n-1.0\n"),
            p + ": corrupt PFM header: height 'x' is not an integer");
  EXPECT_EQ(message_for("PF\n2 2\n0\n"),
            p + ": corrupt PFM header: scale '0' is not a non-zero number");
  EXPECT_EQ(message_for("PF\n2 2\n-1.0\n" + std::string(20, 'a')),
            p + ": truncated PFM file: 20 bytes of pixel data, 48 expected");
  EXPECT_EQ(message_for("PF\n2 2"), p + ": truncated PFM header (no scale)");
  // Bytes from the file are escaped: the error stays one plain line.
  EXPECT_EQ(message_for("PF\n\x1b[2J\x07 2\n-1.0\n"),
            p + ": corrupt PFM header: width '\\x1b[2J\\x07' is not an integer");
  EXPECT_EQ(message_for("PF\n\xc3\xa9\xff 2\n-1.0\n"),
            p + ": corrupt PFM header: width '\\xc3\\xa9\\xff' is not an integer");
}

}  // namespace
