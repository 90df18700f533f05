// The local operator on the GPU (gpu/local_operator.cpp, shaders/local_operator*) against
// reference/local_operator.cpp: L within float rounding, V_m the reference's selection on the
// GPU's own L except where an activity lies within its rounding of epsilon, Ld from V_m; and
// the frame against Goodnight et al.'s Table 2 in fp16 and within 1 % with the pyramid.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "gpu_test_support.hpp"
#include "tonemap/accuracy.hpp"
#include "tonemap/reference.hpp"

namespace {

using gpu_test::kFloatRounding;
using gpu_test::kHalfRounding;
using tonemap::gpu::BlurMethod;
using tonemap::gpu::Precision;
using tonemap::gpu::Stage;
constexpr double u = kFloatRounding;

// gaussian_test.cpp's bound on a blur of the stored L, absolute.
double blur_error(int zone, Precision precision, double value) {
  return gpu_test::blur_relative_bound(zone, precision) * value +
         gpu_test::blur_absolute_bound(precision);
}

struct LocalFrame {
  tonemap::Plane scaled, local, display;
  double key_luminance = 0;
};

class GpuLocalOperator : public gpu_test::PipelineTest {
 protected:
  LocalFrame run(const tonemap::Image& image, const tonemap::ToneMapParams& params,
                 Precision precision, BlurMethod blur = BlurMethod::Exact) {
    pipeline_->set_parameters(params, {}, precision, blur);
    pipeline_->process_linear(image, 0.0, true);
    return {
        pipeline_->read_stage(Stage::ScaledLuminance), pipeline_->read_stage(Stage::LocalLuminance),
        pipeline_->read_stage(Stage::DisplayLuminance), pipeline_->last_statistics().key_luminance};
  }

  // V_m against the reference's selection on the GPU's own L. Where they differ beyond the
  // blur's rounding, the GPU must have taken another scale j whose blur it matches, and every
  // decision between the reference's scale m and j must lie within its rounding of epsilon:
  // the activity (V_i - V_{i+1}) / (2^phi a / s^2 + V_i) off by what its blurs are off by.
  void expect_selection(const tonemap::Image& image, const tonemap::ToneMapParams& params,
                        Precision precision, const std::string& what) {
    const LocalFrame frame = run(image, params, precision);
    const int zones = params.zones;
    std::vector<tonemap::Plane> v;
    for (int i = 0; i < zones; ++i)
      v.push_back(tonemap::gaussian_blur(frame.scaled, tonemap::zone_scale(i)));
    size_t flipped = 0, unexplained = 0;
    for (size_t p = 0; p < frame.scaled.pixels(); ++p) {
      std::vector<double> activity(zones, 0), band(zones, 0);
      int m = zones - 1;
      for (int i = 0; i + 1 < zones; ++i) {
        const double s = tonemap::zone_scale(i);
        const double c = std::exp2(params.phi) * params.key / (s * s);
        const double vi = v[i].data[p], vn = v[i + 1].data[p];
        activity[i] = (vi - vn) / (c + vi);
        const double ei = blur_error(i, precision, vi), en = blur_error(i + 1, precision, vn);
        band[i] =
            (ei + en + u * std::abs(vi - vn) + std::abs(activity[i]) * (ei + 2 * u * (c + vi))) /
                (c + vi) +
            2 * u * std::abs(activity[i]);
        if (m == zones - 1 && std::abs(activity[i]) > params.epsilon) m = i;
      }
      // V_m is stored once more (RG16F in fp16).
      const auto matches = [&](int j) {
        const double stored = precision == Precision::Fp16
                                  ? kHalfRounding * v[j].data[p] + gpu_test::kHalfSubnormalRounding
                                  : 0;
        return std::abs(frame.local.data[p] - v[j].data[p]) <=
               blur_error(j, precision, v[j].data[p]) + stored;
      };
      const double got = frame.local.data[p];
      if (matches(m)) continue;
      ++flipped;
      bool explained = false;
      for (int j = 0; j < zones && !explained; ++j) {
        if (j == m || !matches(j)) continue;
        const auto near_epsilon = [&](int i) {
          return std::abs(std::abs(activity[i]) - params.epsilon) <= band[i];
        };
        if (j < m) {
          explained = near_epsilon(j);
        } else {
          explained = near_epsilon(m);
          for (int i = m + 1; i < j && explained; ++i)
            explained = std::abs(activity[i]) <= params.epsilon + band[i];
        }
      }
      if (!explained && ++unexplained <= 3)
        ADD_FAILURE() << what << ": pixel " << p << " V_m " << got << ", reference scale " << m
                      << " gives " << v[m].data[p];
    }
    EXPECT_EQ(unexplained, 0u) << what;
    RecordProperty(what + " flipped", static_cast<int>(flipped));
    // Ld = L / (1 + V_m) from the L the display pass computes (the stored one, fp32; fp16
    // keeps the float L) and the stored V_m: L's 9 roundings and two more.
    const tonemap::Plane lw = tonemap::luminance(image);
    tonemap::Plane expected(lw.width, lw.height, 1);
    for (size_t p = 0; p < lw.pixels(); ++p) {
      const double l = params.key / frame.key_luminance * lw.data[p];
      expected.data[p] = l / (1 + frame.local.data[p]);
    }
    const auto worst = gpu_test::max_relative_error(expected, frame.display);
    EXPECT_LE(worst.relative, 11 * u) << what << " Ld, pixel " << worst.pixel;
  }
};

// L = key / L̄w * Lw from the GPU's key luminance: Lw (6 u), the scale (2 u), the product; in
// fp16 rounded to half once more.
TEST_P(GpuLocalOperator, ScaledLuminanceWithinItsRounding) {
  tonemap::ToneMapParams params;
  params.zones = 1;
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    for (Precision precision : {Precision::Fp32, Precision::Fp16}) {
      const LocalFrame frame = run(image, params, precision);
      const tonemap::Plane expected =
          tonemap::scale_luminance(tonemap::luminance(image), params.key, frame.key_luminance);
      const bool half = precision == Precision::Fp16;
      const auto worst =
          gpu_test::max_error_over_bound(expected, frame.scaled, 9 * u + (half ? kHalfRounding : 0),
                                         half ? gpu_test::kHalfSubnormalRounding : 0);
      EXPECT_LE(worst.relative, 1.0) << name << " pixel " << worst.pixel;
    }
  }
}

TEST_P(GpuLocalOperator, SelectionIsTheReferencesOnTheRealImages) {
  tonemap::ToneMapParams params;
  params.zones = 8;
  for (const char* name : gpu_test::kRealImages) {
    const tonemap::Image image = gpu_test::real_image(name);
    expect_selection(image, params, Precision::Fp32, std::string(name) + " fp32");
    expect_selection(image, params, Precision::Fp16, std::string(name) + " fp16");
  }
}

TEST_P(GpuLocalOperator, SelectionIsTheReferencesForEveryZoneCountAndParameters) {
  const tonemap::Image image = gpu_test::real_image("studio");
  for (int zones = 1; zones <= 8; ++zones) {
    tonemap::ToneMapParams params;
    params.zones = zones;
    expect_selection(image, params, Precision::Fp32, "zones " + std::to_string(zones));
  }
  tonemap::ToneMapParams params;
  params.zones = 8;
  params.phi = 2;
  params.epsilon = 0.01;
  params.key = 0.5;
  expect_selection(image, params, Precision::Fp32, "phi 2 epsilon 0.01 key 0.5");
}

TEST_P(GpuLocalOperator, SelectionOverTenOrdersOfMagnitude) {
  tonemap::ToneMapParams params;
  params.zones = 8;
  const tonemap::Image ramp = gpu_test::ten_orders_ramp(512, 64, false);
  expect_selection(ramp, params, Precision::Fp32, "ramp fp32");
  expect_selection(ramp, params, Precision::Fp16, "ramp fp16");
}

// Goodnight et al. 2003, Table 2: RMS % and mean % of their GPU against their CPU, the
// accuracy the paper reached; fp16 storage is the default here, and must do better.
TEST_P(GpuLocalOperator, Fp16FrameWithinGoodnightsTable2) {
  tonemap::ToneMapParams params;
  params.zones = 8;
  for (const char* name : gpu_test::kRealImages) {
    const auto errors =
        tonemap::gpu::stage_errors(*pipeline_, gpu_test::real_image(name), params, Precision::Fp16);
    ASSERT_EQ(errors.size(), 5u) << "L, two convolutions, V_m, the final image";
    EXPECT_LE(errors.back().error.rms_percent, 1.051) << name;
    EXPECT_LE(errors.back().error.mean_percent, 0.177) << name;
    EXPECT_LE(errors[3].error.rms_percent, 4.552) << name << " V_m";
    EXPECT_EQ(errors.back().error.skipped, 0u);
  }
}

// The fast blurs are approximations: the pyramid's large scales and the multiscale blur's
// every scale from zone 4 up at reduced resolution. The frame stays within 1 % RMS of the exact
// reference on the real images (the multiscale blur's worst, forest, 0.98 %).
TEST_P(GpuLocalOperator, FastBlursWithinOnePercentOfTheExactReference) {
  tonemap::ToneMapParams params;
  params.zones = 8;
  for (const BlurMethod method : {BlurMethod::Pyramid, BlurMethod::Multiscale}) {
    for (const char* name : gpu_test::kRealImages) {
      for (Precision precision : {Precision::Fp32, Precision::Fp16}) {
        const std::string what = std::string(name) + " " + tonemap::gpu::blur_method_name(method);
        const auto errors = tonemap::gpu::stage_errors(*pipeline_, gpu_test::real_image(name),
                                                       params, precision, method);
        ASSERT_EQ(errors.size(), 5u);
        EXPECT_LE(errors.back().error.rms_percent, 1.0) << what;
        EXPECT_EQ(errors.back().error.skipped, 0u);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuLocalOperator, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
