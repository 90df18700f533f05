// The tm* setters take the ranges of the parameter table and say what is wrong in its words.
// Setters keep per-thread settings and need no GL context.
#include <gtest/gtest.h>

#include <cmath>

#include "tonemap/parameters.hpp"
#include "tonemap/tm.h"

namespace {

using Id = tonemap::ParameterId;

TEST(TmSetters, RangesAndMessagesAreTheTables) {
  EXPECT_EQ(tmSetKey(INFINITY), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(), "tmSetKey: key: must be finite; expected a number > 0");
  EXPECT_EQ(tmSetKey(NAN), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetKey(0), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetKey(0.3), TM_OK);
  EXPECT_EQ(tmGetKey(), 0.3);
  EXPECT_STREQ(tmGetErrorMessage(), "");
  // Saturation in [0, 4], phi in [0, 64], as hdrtm and the shim take them.
  EXPECT_EQ(tmSetSaturation(4), TM_OK);
  EXPECT_EQ(tmSetSaturation(4.5), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               "tmSetSaturation: saturation: out of range; expected a number in [0, 4]");
  EXPECT_EQ(tmGetSaturation(), 4);  // nothing changed
  EXPECT_EQ(tmSetPhi(64), TM_OK);
  EXPECT_EQ(tmSetPhi(64.5), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetEpsilon(INFINITY), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetZones(TM_ZONES_AUTO), TM_OK);
  EXPECT_EQ(tmGetZones(), TM_ZONES_AUTO);
  EXPECT_EQ(tmSetZones(9), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               "tmSetZones: zones: out of range; expected 0..8 or auto (TM_ZONES_AUTO)");
  EXPECT_EQ(tmSetZones(-2), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetTau(0, 0.5), TM_OK);
  EXPECT_EQ(tmSetTau(0.1, INFINITY), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(), "tmSetTau: tau_down: must be finite; expected seconds >= 0");
  EXPECT_EQ(tmSetTau(-1, 0.4), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetWhite(0), TM_OK);
  EXPECT_EQ(tmSetWhite(-1), TM_OK);
  EXPECT_EQ(tmSetWhite(2.5), TM_OK);
  EXPECT_EQ(tmSetWhite(INFINITY), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               "tmSetWhite: white: must be finite; expected inf, max or a number > 0");
  EXPECT_EQ(tmSetWhite(NAN), TM_ERROR_INVALID_VALUE);
  // The same values through the table's text check agree.
  EXPECT_TRUE(tonemap::check(Id::Saturation, "4.5"));
  EXPECT_FALSE(tonemap::check(Id::Saturation, "4"));
  EXPECT_TRUE(tonemap::check(Id::Key, "inf"));
}

}  // namespace
