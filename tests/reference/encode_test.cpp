#include <gtest/gtest.h>

#include <cmath>

#include "tonemap/encode.hpp"

namespace {

TEST(Srgb, KnownValuesAndClamping) {
  EXPECT_DOUBLE_EQ(tonemap::srgb_encode(0.0), 0.0);
  EXPECT_DOUBLE_EQ(tonemap::srgb_encode(1.0), 1.0);
  EXPECT_NEAR(tonemap::srgb_encode(0.18), 0.46135612950044164, 1e-12);
  EXPECT_NEAR(tonemap::srgb_encode(0.002), 0.02584, 1e-12);  // linear segment
  EXPECT_EQ(tonemap::srgb_encode(-1.0), 0.0);
  EXPECT_EQ(tonemap::srgb_encode(7.0), 1.0);
  EXPECT_EQ(tonemap::srgb_encode(NAN), 0.0);
}

TEST(Srgb, EveryByteSurvivesDecodeAndEncode) {
  tonemap::Image8 all(256, 1, 3);
  for (int i = 0; i < 256; ++i) {
    for (int c = 0; c < 3; ++c) all.at(i, 0, c) = static_cast<unsigned char>(i);
  }
  EXPECT_EQ(tonemap::encode_srgb8(tonemap::decode_srgb8(all)).data, all.data);
}

TEST(Srgb, DitherIsReproducibleAndUnbiased) {
  tonemap::ImageD flat(256, 256, 3, tonemap::srgb_decode(100.3 / 255.0));
  const tonemap::Image8 a = tonemap::encode_srgb8(flat, true, 1);
  EXPECT_EQ(a.data, tonemap::encode_srgb8(flat, true, 1).data);
  EXPECT_NE(a.data, tonemap::encode_srgb8(flat, true, 2).data);
  double mean = 0.0;
  for (unsigned char v : a.data) {
    EXPECT_GE(v, 99);
    EXPECT_LE(v, 102);
    mean += v;
  }
  EXPECT_NEAR(mean / a.data.size(), 100.3, 0.02);
  for (unsigned char v : tonemap::encode_srgb8(flat, false).data) EXPECT_EQ(v, 100);
}

TEST(Srgb, AlphaIsNotGammaEncoded) {
  tonemap::ImageD rgba(1, 1, 4, 0.5);
  const tonemap::Image8 e = tonemap::encode_srgb8(rgba);
  EXPECT_EQ(e.data[0], 188);
  EXPECT_EQ(e.data[3], 128);
}

}  // namespace
