// Against real peers on the five real images: pfstmo_reinhard02 and luminance-hdr-cli, run
// once by the peers_run test (tools/peers/compare_peers.py, the command behind docs/peers.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

class Peers : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string text = test::read_text(PEERS_RESULTS);
    ASSERT_FALSE(text.empty()) << PEERS_RESULTS << " is missing: the peers_run test failed";
    results_ = nlohmann::json::parse(text);
    ASSERT_EQ(results_.size(), 5u);
  }
  nlohmann::json results_;
};

TEST_F(Peers, GlobalOperatorMatchesPfstmoOnDisplayLuminance) {
  for (const auto& r : results_) {
    EXPECT_LE(r["pfstmo_global"]["rms_percent"].get<double>(), 0.1) << r["image"];
    EXPECT_GT(r["pfstmo_global"]["samples"].get<double>(), 0.99 * 1024 * 512) << r["image"];
  }
}

TEST_F(Peers, PfstmoFailsExactlyOnZeroLuminancePixels) {
  // pfstmo divides by Y with no guard: its NaN pixels are the black ones, which we map to 0.
  for (const auto& r : results_) {
    EXPECT_EQ(r["pfstmo_global_nan_pixels"], r["clamped_stats"]["zero_luminance_pixels"])
        << r["image"];
    EXPECT_EQ(r["pfstmo_global"]["skipped_nonfinite"], r["pfstmo_global_nan_pixels"]) << r["image"];
  }
}

TEST_F(Peers, LocalOperatorIsCloserToPfstmosLocalThanTheGlobalOperatorIs) {
  // pfstmo approximates the Gaussians with a zero-padded dyadic pyramid (docs/peers.md), so
  // the two local operators differ; but ours must agree with it better than the global
  // operator does, on every image, in mean error and in PSNR.
  for (const auto& r : results_) {
    EXPECT_LT(r["pfstmo_local"]["mean_percent"].get<double>(),
              r["pfstmo_local_vs_global"]["mean_percent"].get<double>())
        << r["image"];
    EXPECT_GT(r["pfstmo_local"]["psnr_db"].get<double>(),
              r["pfstmo_local_vs_global"]["psnr_db"].get<double>())
        << r["image"];
  }
}

TEST_F(Peers, GlobalOperatorMatchesLuminanceHdr) {
  for (const auto& r : results_) {
    ASSERT_TRUE(r.contains("lhdr_global")) << "luminance-hdr-cli missing: run scripts/setup";
    EXPECT_LE(r["lhdr_global"]["rms_percent"].get<double>(), 0.1) << r["image"];
  }
}

}  // namespace
