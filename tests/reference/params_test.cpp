#include <gtest/gtest.h>

#include <cmath>

#include "tonemap/params.hpp"

namespace {

TEST(White, ParsesTheThreeForms) {
  EXPECT_EQ(tonemap::White::parse("inf").mode, tonemap::White::Mode::Infinite);
  EXPECT_EQ(tonemap::White::parse("max").mode, tonemap::White::Mode::Max);
  const tonemap::White w = tonemap::White::parse("2.5");
  EXPECT_EQ(w.mode, tonemap::White::Mode::Value);
  EXPECT_EQ(w.value, 2.5);
  for (const char* bad : {"", "-1", "0", "nan", "2.5x", "white"}) {
    EXPECT_THROW(tonemap::White::parse(bad), std::invalid_argument) << bad;
  }
}

TEST(ToneMapParams, ValidateNamesTheParameter) {
  tonemap::ToneMapParams p;
  EXPECT_NO_THROW(p.validate());
  p.zones = 9;
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zones"), std::string::npos);
  }
  p = {};
  p.key = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.delta = NAN;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
