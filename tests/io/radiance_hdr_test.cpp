// The Radiance reader and writer: files of other programs (tests/data/radiance), checked
// against stb_image's decoder and their source pixels; hand-made byte sequences for the
// orientations, XYZE, the old-style run lengths and every class of bad file.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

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

// stb_image's decoding of a standard-orientation RGBE file: an independent decoder.
tonemap::Image stb_read(const std::string& path) {
  int w = 0, h = 0, c = 0;
  std::unique_ptr<float, void (*)(void*)> pixels(stbi_loadf(path.c_str(), &w, &h, &c, 3),
                                                 stbi_image_free);
  if (!pixels) throw std::runtime_error(path + ": stb_image cannot read it");
  tonemap::Image image(w, h, 3);
  image.data.assign(pixels.get(), pixels.get() + image.data.size());
  return image;
}

// m 2^(e - 136), the value of an RGBE component (docs/hdrtm.md).
float rgbe_value(int mantissa, int exponent) {
  return exponent == 0 ? 0.0f : std::ldexp(static_cast<float>(mantissa), exponent - 136);
}

std::string file_of(const std::string& header, const std::vector<unsigned char>& pixels) {
  return header + std::string(pixels.begin(), pixels.end());
}

const std::string kStandard = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n";

TEST(RadianceHdr, RoundTripWithinRgbePrecision) {
  test::TempDir dir;
  for (int w : {5, 64}) {  // short rows are flat, long rows run-length encoded
    const tonemap::Image image = ramp(w, 9);
    tonemap::write_radiance_hdr(dir.file("a.hdr"), image);
    const tonemap::Image back = tonemap::read_image(dir.file("a.hdr"));
    ASSERT_EQ(back.width, w);
    // Our writer's files read the same through stb_image.
    EXPECT_EQ(back.data, stb_read(dir.file("a.hdr")).data) << w;
    for (size_t i = 0; i < image.data.size(); ++i) {
      // RGBE truncates to 8 mantissa bits of the largest channel's exponent: less than one
      // step of 2^(e - 8) below the value, the largest channel being at least 2^(e - 1).
      const size_t p = i / 3 * 3;
      const float largest = std::max({image.data[p], image.data[p + 1], image.data[p + 2]});
      EXPECT_LE(back.data[i], image.data[i]);
      EXPECT_GT(back.data[i], image.data[i] - largest / 128.0f);
    }
  }
}

// Files of pfstools, OpenCV and ImageMagick: the same pixels as stb_image decodes, and for
// the two that keep values, the source crop to RGBE's precision.
TEST(RadianceHdr, FilesOfOtherProgramsReadAsStbImageReadsThem) {
  const tonemap::Image studio = tonemap::read_image(test::data_path("hdr/studio.exr"));
  for (const char* name : {"pfstools", "opencv", "opencv_flat", "imagemagick"}) {
    const std::string path = test::data_path(std::string("radiance/") + name + ".hdr");
    const tonemap::Image ours = tonemap::read_image(path);
    const tonemap::Image stb = stb_read(path);
    ASSERT_EQ(ours.width, stb.width) << name;
    ASSERT_EQ(ours.height, stb.height) << name;
    EXPECT_EQ(ours.data, stb.data) << name;
    if (std::string(name) == "imagemagick") continue;  // clamped and gamma-encoded (README)
    for (int y = 0; y < ours.height; ++y) {
      for (int x = 0; x < ours.width; ++x) {
        const float* source = &studio.at(392 + x, 168 + y);
        float largest = 0;
        for (int c = 0; c < 3; ++c) largest = std::max(largest, std::max(source[c], 0.0f));
        for (int c = 0; c < 3; ++c) {
          const float expected = std::max(source[c], 0.0f);
          EXPECT_LE(ours.at(x, y, c), expected) << name << " " << x << "," << y;
          EXPECT_GT(ours.at(x, y, c), expected - largest / 128.0f) << name << " " << x << "," << y;
        }
      }
    }
  }
}

// The eight orders of Radiance's resolution line (resolu.h: x to the right, y up, the first
// axis the order of the scanlines, the second the order within them), on a 3x2 picture whose
// top row is a b c and bottom row d e f. Each list is the order of the pixels in the file,
// written out by hand from that definition.
TEST(RadianceHdr, EveryOrientationIsTurnedIntoTheRaster) {
  // Pixels a..f: mantissas 130..135 on every channel, exponent 129.
  const std::array<float, 6> value = {rgbe_value(130, 129), rgbe_value(131, 129),
                                      rgbe_value(132, 129), rgbe_value(133, 129),
                                      rgbe_value(134, 129), rgbe_value(135, 129)};
  const struct {
    const char* line;
    const char* order;
  } cases[] = {
      {"-Y 2 +X 3", "abcdef"}, {"-Y 2 -X 3", "cbafed"}, {"+Y 2 +X 3", "defabc"},
      {"+Y 2 -X 3", "fedcba"}, {"+X 3 -Y 2", "adbecf"}, {"+X 3 +Y 2", "daebfc"},
      {"-X 3 -Y 2", "cfbead"}, {"-X 3 +Y 2", "fcebda"},
  };
  test::TempDir dir;
  for (const auto& k : cases) {
    std::vector<unsigned char> pixels;
    for (const char* p = k.order; *p; ++p) {
      const unsigned char m = static_cast<unsigned char>(130 + (*p - 'a'));
      pixels.insert(pixels.end(), {m, m, m, 129});
    }
    test::write_text(dir.file("o.hdr"), file_of(kStandard + k.line + "\n", pixels));
    const tonemap::Image image = tonemap::read_image(dir.file("o.hdr"));
    ASSERT_EQ(image.width, 3) << k.line;
    ASSERT_EQ(image.height, 2) << k.line;
    for (int i = 0; i < 6; ++i) {
      for (int c = 0; c < 3; ++c) EXPECT_EQ(image.at(i % 3, i / 3, c), value[i]) << k.line << i;
    }
  }
}

// The same orders on run-length encoded scanlines: pfstools' file under each resolution
// line is its scanlines turned as the flat case above says.
TEST(RadianceHdr, RunLengthEncodedScanlinesInEveryOrientation) {
  const std::string path = test::data_path("radiance/pfstools.hdr");
  const std::string bytes = test::read_text(path);
  const size_t line = bytes.find("-Y 24 +X 40\n");
  ASSERT_NE(line, std::string::npos);
  const tonemap::Image scans = stb_read(path);  // 40 x 24: scanline s is row s
  test::TempDir dir;
  for (const char* resolution : {"-Y 24 -X 40", "+Y 24 +X 40", "+Y 24 -X 40", "+X 24 -Y 40",
                                 "+X 24 +Y 40", "-X 24 -Y 40", "-X 24 +Y 40"}) {
    const std::string r = resolution;
    test::write_text(dir.file("t.hdr"), bytes.substr(0, line) + r + "\n" + bytes.substr(line + 12));
    const tonemap::Image image = tonemap::read_image(dir.file("t.hdr"));
    const bool y_major = r[1] == 'Y';
    const bool first_decreasing = r[0] == '-', second_decreasing = r[6] == '-';
    ASSERT_EQ(image.width, y_major ? 40 : 24) << r;
    ASSERT_EQ(image.height, y_major ? 24 : 40) << r;
    for (int s = 0; s < 24; ++s) {
      for (int p = 0; p < 40; ++p) {
        // Row-major: scanline s is row s from the top when Y decreases (from the bottom when
        // not), pixel p column p from the left (right). Column-major: scanline s is column s
        // from the left (right), pixel p row p from the top (bottom).
        int x, y;
        if (y_major) {
          y = first_decreasing ? s : 23 - s;
          x = second_decreasing ? 39 - p : p;
        } else {
          x = first_decreasing ? 23 - s : s;
          y = second_decreasing ? p : 39 - p;
        }
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(image.at(x, y, c), scans.at(p, s, c)) << r << " " << s << "," << p;
      }
    }
  }
}

// CIE XYZ to linear Rec. 709 RGB, derived here from the chromaticities (IEC 61966-2-1:
// r 0.64 0.33, g 0.30 0.60, b 0.15 0.06, white D65 0.3127 0.3290).
std::array<std::array<double, 3>, 3> xyz_to_rec709() {
  using M = std::array<std::array<double, 3>, 3>;
  auto inverse = [](const M& m) {
    M out{};
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const int a = (j + 1) % 3, b = (j + 2) % 3, c = (i + 1) % 3, d = (i + 2) % 3;
        out[i][j] = (m[a][c] * m[b][d] - m[a][d] * m[b][c]) / det;
      }
    }
    return out;
  };
  const double xy[4][2] = {{0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}, {0.3127, 0.3290}};
  M primaries{};  // columns: XYZ of each primary with Y = 1
  for (int k = 0; k < 3; ++k) {
    primaries[0][k] = xy[k][0] / xy[k][1];
    primaries[1][k] = 1.0;
    primaries[2][k] = (1 - xy[k][0] - xy[k][1]) / xy[k][1];
  }
  const double white[3] = {xy[3][0] / xy[3][1], 1.0, (1 - xy[3][0] - xy[3][1]) / xy[3][1]};
  const M p_inverse = inverse(primaries);
  M rgb_to_xyz{};
  for (int k = 0; k < 3; ++k) {
    const double s =
        p_inverse[k][0] * white[0] + p_inverse[k][1] * white[1] + p_inverse[k][2] * white[2];
    for (int i = 0; i < 3; ++i) rgb_to_xyz[i][k] = primaries[i][k] * s;
  }
  return inverse(rgb_to_xyz);
}

TEST(RadianceHdr, XyzePixelsBecomeRec709) {
  const auto m = xyz_to_rec709();
  // D65 white (0.9505, 1, 1.089) truncated to RGBE, saturated colours, black.
  const std::vector<std::array<int, 4>> pixels = {
      {121, 128, 139, 129}, {200, 100, 20, 129}, {10, 40, 250, 131}, {0, 0, 0, 0}};
  std::vector<unsigned char> bytes;
  for (const auto& p : pixels) bytes.insert(bytes.end(), p.begin(), p.end());
  test::TempDir dir;
  test::write_text(dir.file("x.hdr"),
                   file_of("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 4\n", bytes));
  const tonemap::Image image = tonemap::read_image(dir.file("x.hdr"));
  for (size_t k = 0; k < pixels.size(); ++k) {
    double xyz[3];
    for (int c = 0; c < 3; ++c) xyz[c] = rgbe_value(pixels[k][c], pixels[k][3]);
    for (int c = 0; c < 3; ++c) {
      const double expected = m[c][0] * xyz[0] + m[c][1] * xyz[1] + m[c][2] * xyz[2];
      // A double sum rounded to float: half a float ulp (6e-8) of the result, which is at
      // most the sum of the terms' magnitudes.
      const double terms =
          std::abs(m[c][0] * xyz[0]) + std::abs(m[c][1] * xyz[1]) + std::abs(m[c][2] * xyz[2]);
      EXPECT_NEAR(image.at(static_cast<int>(k), 0, c), expected, 1e-7 * terms) << k << " " << c;
    }
  }
}

// Old-style run lengths: (1, 1, 1, n) repeats the pixel before n times, n << 8 for a second
// repeat in a row (color.c's oldreadcolrs). 300 pixels, so the scanline could have been
// run-length encoded, but it does not start with 2 2.
TEST(RadianceHdr, OldStyleRunLengths) {
  std::vector<unsigned char> bytes = {200, 100, 50, 130,  // a
                                      1,   1,   1,  43,   // a 43 more times
                                      1,   1,   1,  1};   // and 1 << 8 = 256 more: 300
  bytes.insert(bytes.end(), {150, 140, 130, 128, 1, 1, 1, 43, 1, 1, 1, 1});  // b, the same
  test::TempDir dir;
  test::write_text(dir.file("old.hdr"), file_of(kStandard + "-Y 2 +X 300\n", bytes));
  const tonemap::Image image = tonemap::read_image(dir.file("old.hdr"));
  for (int x = 0; x < 300; ++x) {
    EXPECT_EQ(image.at(x, 0, 0), rgbe_value(200, 130)) << x;
    EXPECT_EQ(image.at(x, 0, 2), rgbe_value(50, 130)) << x;
    EXPECT_EQ(image.at(x, 1, 1), rgbe_value(140, 128)) << x;
  }
}

TEST(RadianceHdr, AnyProgramNameAndHeaderVariables) {
  // Radiance takes any "#?" name; EXPOSURE and the like are read past; a CR before the
  // newline of the resolution line is let pass.
  test::TempDir dir;
  test::write_text(
      dir.file("h.hdr"),
      file_of("#?SOMEPROGRAM\nEXPOSURE=2.5\nVIEW= -vtv\n\n-Y 1 +X 1\r\n", {128, 64, 0, 129}));
  const tonemap::Image image = tonemap::read_image(dir.file("h.hdr"));
  EXPECT_EQ(image.at(0, 0, 0), rgbe_value(128, 129));
  EXPECT_EQ(image.at(0, 0, 1), rgbe_value(64, 129));
  EXPECT_EQ(image.at(0, 0, 2), 0.0f);
}

TEST(RadianceHdr, BadFilesGetPreciseMessages) {
  test::TempDir dir;
  const std::string p = dir.file("bad.hdr");
  auto message_for = [&](const std::string& contents) {
    test::write_text(p, contents);
    return test::io_error_of([&] { tonemap::read_image(p); });
  };
  auto pixels = [](int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += std::string("\x80\x80\x80\x81", 4);
    return s;
  };
  // The header and the resolution line.
  EXPECT_EQ(test::io_error_of([&] {
              test::write_text(p, "#!RADIANCE\n\n-Y 1 +X 1\n");
              tonemap::read_radiance_hdr(p);
            }),
            p + ": not a Radiance .hdr file (no #? signature such as #?RADIANCE)");
  EXPECT_EQ(message_for("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n"),
            p + ": truncated Radiance .hdr header (no empty line ends it)");
  EXPECT_EQ(message_for(kStandard), p + ": missing resolution line after the Radiance .hdr header");
  EXPECT_EQ(message_for("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n-Y 1 +X 1\n" + pixels(1)),
            p + ": the Radiance .hdr header has no empty line before its resolution line "
                "'-Y 1 +X 1'");
  EXPECT_EQ(message_for(kStandard + "-Y 2 +Z 3\n"),
            p + ": bad Radiance .hdr resolution line '-Y 2 +Z 3' (expected two axes such as "
                "'-Y 512 +X 768')");
  EXPECT_EQ(message_for(kStandard + "-Y 2 -Y 3\n"),
            p + ": bad Radiance .hdr resolution line '-Y 2 -Y 3' (expected two axes such as "
                "'-Y 512 +X 768')");
  // Bytes from the file are escaped, those >= 0x80 too: the error stays one ASCII line.
  EXPECT_EQ(message_for(kStandard + "-Y \xc3\xa9 +X 3\x1b[2J\n"),
            p + ": bad Radiance .hdr resolution line '-Y \\xc3\\xa9 +X 3\\x1b[2J' (expected two "
                "axes such as '-Y 512 +X 768')");
  EXPECT_EQ(message_for("#?RADIANCE\nFORMAT=32-bit_rle_\xff\x01\n\n-Y 1 +X 1\n"),
            p + ": unsupported Radiance .hdr pixel format '32-bit_rle_\\xff\\x01' (expected "
                "32-bit_rle_rgbe or 32-bit_rle_xyze)");
  EXPECT_EQ(message_for(kStandard + "-Y 0 +X 10\n"), p + ": invalid image size 10x0");
  EXPECT_EQ(message_for(kStandard + "-Y 40000 +X 10\n"),
            p + ": image size 10x40000 exceeds the limit of 32768 pixels a side");
  EXPECT_EQ(message_for(kStandard + "+X 99999999999999 -Y 10\n"),
            p + ": image size 1099511627776x10 exceeds the limit of 32768 pixels a side");
  EXPECT_EQ(message_for("#?RADIANCE\n" + std::string(2 << 20, 'a')),
            p + ": a Radiance .hdr header line longer than 1048576 bytes (no empty line ends "
                "the header?)");
  // Data right after the header, without a resolution line: the line is cut, not a header.
  EXPECT_EQ(
      message_for(kStandard + std::string(300, '\x80')),
      p + ": bad Radiance .hdr resolution line '" +
          [] {
            std::string escaped;
            for (int i = 0; i < 80; ++i) escaped += "\\x80";
            return escaped;
          }() +
          "...' (expected two axes such as '-Y 512 +X 768')");

  // Flat and old-style data.
  EXPECT_EQ(message_for(kStandard + "-Y 2 +X 3\n" + pixels(5)),
            p + ": truncated Radiance .hdr file (scanline 2 of 2 ends early)");
  EXPECT_EQ(message_for(kStandard + "-Y 1 +X 3\n" + std::string("\x01\x01\x01\x02", 4)),
            p + ": corrupt Radiance .hdr data in scanline 1 of 1: an old-style repeat with no "
                "pixel before it");
  EXPECT_EQ(message_for(kStandard + "-Y 1 +X 3\n" + pixels(1) + std::string("\x01\x01\x01\x03", 4)),
            p + ": corrupt Radiance .hdr data in scanline 1 of 1: an old-style repeat of 3 at "
                "pixel 1 passes its end (3 pixels)");
  EXPECT_EQ(message_for(kStandard + "-Y 1 +X 3\n" + pixels(1) + std::string("\x01\x01\x01\x00", 4) +
                        std::string("\x01\x01\x01\x00", 4) + std::string("\x01\x01\x01\x00", 4) +
                        std::string("\x01\x01\x01\x00", 4) + std::string("\x01\x01\x01\x00", 4)),
            p + ": corrupt Radiance .hdr data in scanline 1 of 1: more than four old-style "
                "repeats in a row");

  // Run-length encoded data: 8 pixels a scanline, components one after the other.
  const std::string rle = kStandard + "-Y 2 +X 8\n";
  const std::string head = std::string("\x02\x02\x00\x08", 4);
  const std::string component = std::string("\x88\x80", 2);  // a run of 8
  const std::string good = head + component + component + component + component;
  EXPECT_EQ(message_for(rle + good + good).substr(0, 7), "(no err");
  EXPECT_EQ(message_for(rle + good + head + component),
            p + ": truncated Radiance .hdr file (scanline 2 of 2 ends early)");
  EXPECT_EQ(message_for(rle + good + std::string("\x02\x02\x00\x09", 4)),
            p + ": corrupt Radiance .hdr data in scanline 2 of 2: its run-length header says 9 "
                "pixels, the image has 8");
  EXPECT_EQ(message_for(rle + head + std::string("\x00", 1)),
            p + ": corrupt Radiance .hdr data in scanline 1 of 2: a run-length count of 0");
  EXPECT_EQ(message_for(rle + head + std::string("\x85\x80\x84\x80", 4)),
            p + ": corrupt Radiance .hdr data in scanline 1 of 2: a run of 4 at pixel 5 passes "
                "its end (8 pixels)");
  EXPECT_EQ(message_for(rle + head + std::string("\x09", 1) + std::string(9, '\x80')),
            p + ": corrupt Radiance .hdr data in scanline 1 of 2: a literal of 9 at pixel 0 "
                "passes its end (8 pixels)");
}

// Samples RGBE cannot hold are clamped into its range, never black or garbage: +Inf and the
// largest float become its largest value, NaN and negatives 0.
TEST(RadianceHdr, TheWriterClampsIntoRgbesRange) {
  const float inf = std::numeric_limits<float>::infinity();
  tonemap::Image image(9, 1, 3, 1.0f);
  image.at(0, 0, 0) = std::numeric_limits<float>::max();
  image.at(1, 0, 1) = inf;
  image.at(2, 0, 2) = std::numeric_limits<float>::quiet_NaN();
  image.at(3, 0, 0) = -5.0f;
  image.at(4, 0, 0) = image.at(4, 0, 1) = image.at(4, 0, 2) = inf;
  test::TempDir dir;
  tonemap::write_radiance_hdr(dir.file("c.hdr"), image);
  const tonemap::Image back = tonemap::read_image(dir.file("c.hdr"));
  const float largest = rgbe_value(255, 255);  // 255 2^119
  EXPECT_EQ(back.at(0, 0, 0), largest);
  EXPECT_EQ(back.at(1, 0, 1), largest);
  EXPECT_EQ(back.at(2, 0, 2), 0.0f);
  EXPECT_EQ(back.at(3, 0, 0), 0.0f);
  EXPECT_EQ(back.at(3, 0, 1), 1.0f);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(back.at(4, 0, c), largest);
  for (float v : back.data) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
