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
  // The cap and the gamut, as the shim and hdrtm take them; a refused one changes nothing.
  EXPECT_EQ(tmSetMaxLift(INFINITY), TM_OK);
  EXPECT_EQ(tmSetMaxLift(2), TM_OK);
  EXPECT_EQ(tmSetMaxLift(0), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetMaxLift(NAN), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetGamut("scale"), TM_OK);
  EXPECT_EQ(tmSetGamut("desaturate"), TM_OK);
  EXPECT_EQ(tmSetGamut("hue"), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(std::string(tmGetErrorMessage()).rfind("tmSetGamut: gamut: 'hue' is invalid", 0), 0u)
      << tmGetErrorMessage();
  EXPECT_EQ(tmSetGamut(nullptr), TM_ERROR_INVALID_VALUE);
  // The same values through the table's text check agree.
  EXPECT_TRUE(tonemap::check(Id::Saturation, "4.5"));
  EXPECT_FALSE(tonemap::check(Id::Saturation, "4"));
  EXPECT_TRUE(tonemap::check(Id::Key, "inf"));
}

// The operator and its sampled path: the table's words and ranges; an operator's own parameter
// by its key, in its range. Nothing changes on a refused value.
TEST(TmSetters, OperatorSamplingAndTheOperatorsParameters) {
  EXPECT_STREQ(tmGetOperator(), "reinhard");
  EXPECT_EQ(tmSetOperator("drago03"), TM_OK);
  EXPECT_STREQ(tmGetOperator(), "drago03");
  EXPECT_EQ(tmSetOperator("Drago03"), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               ("tmSetOperator: operator: 'Drago03' is invalid (not one of the choices; expected " +
                tonemap::expected(tonemap::parameter(Id::Operator)) + ")")
                   .c_str());
  EXPECT_EQ(tmSetOperator(nullptr), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetOperator(), "drago03");
  EXPECT_EQ(tmSetSampling("random"), TM_OK);
  EXPECT_EQ(tmSetSampling("exact"), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               "tmSetSampling: sampling: 'exact' is invalid (not one of the choices; expected "
               "halton, downsample or random)");
  EXPECT_EQ(tmSetSamples(256), TM_OK);
  EXPECT_EQ(tmSetSamples(255), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               "tmSetSamples: samples: out of range; expected an integer from 256 to 65536");
  EXPECT_EQ(tmSetSamples(65537), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetSegments(4096), TM_OK);
  EXPECT_EQ(tmSetSegments(0), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetSampleRefresh(1), TM_OK);
  EXPECT_EQ(tmSetSampleRefresh(0), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               "tmSetSampleRefresh: sample_refresh: out of range; expected a number in (0, 1]");
  EXPECT_EQ(tmSetSampleRefresh(NAN), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetOperatorParameter("drago03-bias", 0.7), TM_OK);
  EXPECT_EQ(tmSetOperatorParameter("drago03-bias", 1.5), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               "tmSetOperatorParameter: drago03-bias: out of range; expected a number in [0.5, "
               "1]");
  // Another operator's parameter is kept for when that operator is chosen.
  EXPECT_EQ(tmSetOperatorParameter("ward97-bins", 50), TM_OK);
  EXPECT_EQ(tmSetOperatorParameter("ward97-bins", 50.5), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               "tmSetOperatorParameter: ward97-bins: not an integer; expected an integer in [2, "
               "100000]");
  EXPECT_EQ(tmSetOperatorParameter("drago03_bias", 0.7), TM_ERROR_INVALID_VALUE);
  EXPECT_STREQ(tmGetErrorMessage(),
               "tmSetOperatorParameter: 'drago03_bias' is no operator's parameter "
               "(docs/parameters.md: drago03-bias, ...)");
  EXPECT_EQ(tmSetOperatorParameter(nullptr, 1), TM_ERROR_INVALID_VALUE);
  EXPECT_EQ(tmSetOperator("ward97"), TM_OK);
  EXPECT_EQ(tmSetOperator("reinhard"), TM_OK);
  EXPECT_STREQ(tmGetOperator(), "reinhard");
  EXPECT_STREQ(tmGetErrorMessage(), "");
}

}  // namespace
