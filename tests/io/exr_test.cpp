#include <ImfChannelList.h>
#include <ImfDeepFrameBuffer.h>
#include <ImfDeepScanLineOutputFile.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfRgbaFile.h>
#include <ImfTiledOutputFile.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io_test_util.hpp"
#include "test_support.hpp"
#include "tonemap/io.hpp"

namespace {

// A smooth HDR test pattern spanning six orders of magnitude, distinct per channel.
float pattern(int x, int y, int c) {
  return static_cast<float>(std::pow(10.0, (x + 2 * y) / 40.0 - 3.0) * (1 + c));
}

tonemap::Image pattern_image(int w, int h, int channels = 3) {
  tonemap::Image image(w, h, channels);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < channels; ++c) image.at(x, y, c) = c == 3 ? 0.5f : pattern(x, y, c);
    }
  }
  return image;
}

// Writes R, G, B (and optional A) with the given pixel type, compression and layout.
void write_with_openexr(const std::string& path, int w, int h, Imf::PixelType type,
                        Imf::Compression compression, bool tiled,
                        const std::vector<std::string>& names = {"R", "G", "B"}) {
  Imf::Header header(w, h);
  header.compression() = compression;
  std::vector<float> floats(static_cast<size_t>(w) * h * names.size());
  std::vector<half> halves(floats.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (size_t c = 0; c < names.size(); ++c) {
        const size_t i = (static_cast<size_t>(y) * w + x) * names.size() + c;
        floats[i] = pattern(x, y, static_cast<int>(c));
        halves[i] = floats[i];
      }
    }
  }
  Imf::FrameBuffer frame;
  const size_t elem = type == Imf::FLOAT ? sizeof(float) : sizeof(half);
  char* base = type == Imf::FLOAT ? reinterpret_cast<char*>(floats.data())
                                  : reinterpret_cast<char*>(halves.data());
  for (size_t c = 0; c < names.size(); ++c) {
    header.channels().insert(names[c], Imf::Channel(type));
    frame.insert(names[c],
                 Imf::Slice(type, base + c * elem, elem * names.size(), elem * names.size() * w));
  }
  if (tiled) {
    header.setTileDescription(Imf::TileDescription(16, 8, Imf::ONE_LEVEL));
    Imf::TiledOutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame);
    file.writeTiles(0, file.numXTiles() - 1, 0, file.numYTiles() - 1);
  } else {
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(h);
  }
}

TEST(Exr, FloatRoundTripIsExact) {
  test::TempDir dir;
  for (int channels : {3, 4}) {
    const tonemap::Image image = pattern_image(37, 21, channels);
    tonemap::write_exr(dir.file("a.exr"), image);
    const tonemap::Image back = tonemap::read_exr(dir.file("a.exr"));
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.channels, channels);
    EXPECT_EQ(back.data, image.data);
  }
}

struct CompressionCase {
  Imf::Compression compression;
  double tolerance;  // relative; 0 = lossless
};

class ExrCompression
    : public ::testing::TestWithParam<std::tuple<CompressionCase, Imf::PixelType, bool>> {};

TEST_P(ExrCompression, EveryCompressionTypeAndLayoutReads) {
  const auto [c, type, tiled] = GetParam();
  test::TempDir dir;
  const std::string path = dir.file("c.exr");
  write_with_openexr(path, 45, 23, type, c.compression, tiled);
  const tonemap::Image image = tonemap::read_exr(path);
  ASSERT_EQ(image.width, 45);
  ASSERT_EQ(image.height, 23);
  // Half storage rounds to 11 significant bits; lossy codecs add their own error.
  const double tolerance = std::max(c.tolerance, type == Imf::HALF ? 1.0 / 2048 : 0.0);
  for (int y = 0; y < 23; ++y) {
    for (int x = 0; x < 45; ++x) {
      for (int ch = 0; ch < 3; ++ch) {
        const double expected = pattern(x, y, ch);
        ASSERT_NEAR(image.at(x, y, ch), expected, tolerance * expected + 1e-30) << x << "," << y;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllCodecs, ExrCompression,
    ::testing::Combine(::testing::Values(CompressionCase{Imf::NO_COMPRESSION, 0},
                                         CompressionCase{Imf::RLE_COMPRESSION, 0},
                                         CompressionCase{Imf::ZIPS_COMPRESSION, 0},
                                         CompressionCase{Imf::ZIP_COMPRESSION, 0},
                                         CompressionCase{Imf::PIZ_COMPRESSION, 0},
                                         CompressionCase{Imf::PXR24_COMPRESSION, 1.0 / 32768},
                                         CompressionCase{Imf::B44_COMPRESSION, 0.02},
                                         CompressionCase{Imf::B44A_COMPRESSION, 0.02},
                                         CompressionCase{Imf::DWAA_COMPRESSION, 0.05},
                                         CompressionCase{Imf::DWAB_COMPRESSION, 0.05}),
                       ::testing::Values(Imf::HALF, Imf::FLOAT), ::testing::Bool()));

TEST(Exr, LuminanceOnlyIsGrey) {
  test::TempDir dir;
  write_with_openexr(dir.file("y.exr"), 8, 4, Imf::FLOAT, Imf::ZIP_COMPRESSION, false, {"Y"});
  const tonemap::Image image = tonemap::read_exr(dir.file("y.exr"));
  EXPECT_EQ(image.at(5, 2, 0), pattern(5, 2, 0));
  EXPECT_EQ(image.at(5, 2, 1), pattern(5, 2, 0));
  EXPECT_EQ(image.at(5, 2, 2), pattern(5, 2, 0));
}

TEST(Exr, LuminanceChromaIsReconstructed) {
  test::TempDir dir;
  const std::string path = dir.file("yc.exr");
  std::vector<Imf::Rgba> pixels(16 * 8, Imf::Rgba(0.8f, 0.4f, 0.2f, 1.0f));
  {
    Imf::RgbaOutputFile file(path.c_str(), 16, 8, Imf::WRITE_YC);
    file.setFrameBuffer(pixels.data(), 1, 16);
    file.writePixels(8);
  }
  const tonemap::Image image = tonemap::read_exr(path);
  EXPECT_NEAR(image.at(7, 3, 0), 0.8, 0.02);
  EXPECT_NEAR(image.at(7, 3, 1), 0.4, 0.01);
  EXPECT_NEAR(image.at(7, 3, 2), 0.2, 0.01);
}

TEST(Exr, DataWindowOffsetIsHonoured) {
  test::TempDir dir;
  const std::string path = dir.file("dw.exr");
  Imf::Header header(Imath::Box2i({0, 0}, {99, 99}), Imath::Box2i({10, 20}, {13, 22}));
  header.channels().insert("R", Imf::Channel(Imf::FLOAT));
  header.channels().insert("G", Imf::Channel(Imf::FLOAT));
  header.channels().insert("B", Imf::Channel(Imf::FLOAT));
  std::vector<float> rgb(4 * 3 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<float>(i);
  Imf::FrameBuffer frame;
  char* base = reinterpret_cast<char*>(rgb.data()) - (10 + 20 * 4) * 12;
  for (int c = 0; c < 3; ++c)
    frame.insert(std::string(1, "RGB"[c]), Imf::Slice(Imf::FLOAT, base + 4 * c, 12, 48));
  {
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(3);
  }
  const tonemap::Image image = tonemap::read_exr(path);
  EXPECT_EQ(image.width, 4);
  EXPECT_EQ(image.height, 3);
  EXPECT_EQ(image.data, rgb);
}

TEST(Exr, MultiPartFilesAreRefused) {
  test::TempDir dir;
  const std::string path = dir.file("mp.exr");
  std::vector<Imf::Header> headers(2, Imf::Header(4, 4));
  for (int i = 0; i < 2; ++i) {
    headers[i].setName("part" + std::to_string(i));
    headers[i].setType(Imf::SCANLINEIMAGE);
    headers[i].channels().insert("R", Imf::Channel(Imf::FLOAT));
  }
  {
    Imf::MultiPartOutputFile file(path.c_str(), headers.data(), 2);
    std::vector<float> r(16, 1.0f);
    for (int i = 0; i < 2; ++i) {
      Imf::OutputPart part(file, i);
      Imf::FrameBuffer frame;
      frame.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(r.data()), 4, 16));
      part.setFrameBuffer(frame);
      part.writePixels(4);
    }
  }
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(path); }),
            path + ": multi-part OpenEXR files are not supported (this one has 2 parts)");
}

TEST(Exr, DeepFilesAreRefused) {
  test::TempDir dir;
  const std::string path = dir.file("deep.exr");
  Imf::Header header(2, 2);
  header.setType(Imf::DEEPSCANLINE);
  header.compression() = Imf::ZIPS_COMPRESSION;
  header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
  {
    Imf::DeepScanLineOutputFile file(path.c_str(), header);
    std::vector<unsigned int> counts(4, 1);
    std::vector<float> z(4, 1.0f);
    std::vector<float*> pointers = {&z[0], &z[1], &z[2], &z[3]};
    Imf::DeepFrameBuffer frame;
    frame.insertSampleCountSlice(
        Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data()), 4, 8));
    frame.insert("Z", Imf::DeepSlice(Imf::FLOAT, reinterpret_cast<char*>(pointers.data()),
                                     sizeof(float*), 2 * sizeof(float*), sizeof(float)));
    file.setFrameBuffer(frame);
    file.writePixels(2);
  }
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(path); }),
            path + ": deep OpenEXR images are not supported");
}

TEST(Exr, UnsupportedChannelLayoutIsNamed) {
  test::TempDir dir;
  const std::string path = dir.file("z.exr");
  write_with_openexr(path, 4, 4, Imf::FLOAT, Imf::ZIP_COMPRESSION, false, {"R", "G", "Z"});
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(path); }),
            path +
                ": unsupported channel layout (channels: G, R, Z); expected R, G, B or Y, with "
                "optional A");
  // A channel name's bytes >= 0x80 and control bytes are escaped: one plain ASCII line.
  write_with_openexr(path, 4, 4, Imf::FLOAT, Imf::ZIP_COMPRESSION, false,
                     {"R", "G", "\xc3\x84\x1b"});
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(path); }),
            path +
                ": unsupported channel layout (channels: G, R, \\xc3\\x84\\x1b); expected R, G, "
                "B or Y, with optional A");
}

TEST(Exr, AbsurdDimensionsAreRefusedBeforeAllocating) {
  test::TempDir dir;
  const std::string path = dir.file("wide.exr");
  write_with_openexr(path, 40000, 1, Imf::HALF, Imf::ZIP_COMPRESSION, false);
  EXPECT_EQ(test::io_error_of([&] { tonemap::read_image(path); }),
            path + ": image size 40000x1 exceeds the limit of 32768 pixels a side");
}

TEST(Exr, TruncatedAndCorruptFilesGetOneError) {
  test::TempDir dir;
  const std::string good = dir.file("good.exr");
  write_with_openexr(good, 64, 64, Imf::FLOAT, Imf::ZIP_COMPRESSION, false);
  const std::string bytes = test::read_text(good);
  for (size_t keep : {size_t{3}, size_t{100}, bytes.size() / 2, bytes.size() - 10}) {
    const std::string path = dir.file("cut.exr");
    test::write_text(path, bytes.substr(0, keep));
    const std::string message = test::io_error_of([&] { tonemap::read_image(path); });
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message, "(no error)") << "kept " << keep;
  }
  std::string corrupt = bytes;
  for (size_t i = 400; i < corrupt.size(); i += 7)
    corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5a);
  test::write_text(dir.file("corrupt.exr"), corrupt);
  EXPECT_NE(test::io_error_of([&] { tonemap::read_image(dir.file("corrupt.exr")); }), "(no error)");
}

TEST(Exr, RealImagesRead) {
  for (const char* name : {"city", "forest", "interior", "studio", "sunrise"}) {
    const tonemap::Image image =
        tonemap::read_image(test::data_path(std::string("hdr/") + name + ".exr"));
    EXPECT_EQ(image.width, 1024);
    EXPECT_EQ(image.height, 512);
    EXPECT_EQ(image.channels, 3);
  }
}

}  // namespace
