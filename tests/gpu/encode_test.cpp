// The encode stage on the GPU (shaders/encode.glsl in the display pass) against
// reference/encode.cpp. Where the display pass encodes the linear colour (saturation 0 or 1,
// a gamut other than clip), the 8-bit sRGB codes of the GPU's own linear output equal the
// reference's, except where the reference's value lies within the float sRGB curve's
// rounding of a rounding tie. Where colour recovery and the encoding run in the log domain
// (any other saturation with clip: display.frag, LOG_DOMAIN), the codes are compared with the
// reference's encoding of the reference's colour recovery of the GPU's own Ld, within that
// path's own rounding of a tie. Dither is the reference's noise.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "gpu_test_support.hpp"
#include "tonemap/encode.hpp"
#include "tonemap/reference.hpp"

namespace {

using gpu_test::kFloatRounding;
using gpu_test::kLogAbsolute;

// GLSL's log2 of x, off by 2^-21 absolute on [0.5, 2] and 3 ULP elsewhere.
double log2_error(double x) {
  return x >= 0.5 && x <= 2.0 ? kLogAbsolute : 6 * kFloatRounding * std::abs(std::log2(x));
}

// How far the GPU's 255 * sRGB(v) (plus noise) may be from the reference's: pow(v, 1/2.4)
// as exp2(log2(v) / 2.4) with log2's error (2^-21 absolute on [0.5, 1], 3 ULP below), exp2's
// few ULP, the affine 1.055 x - 0.055, the scale to 255 and the two noise additions.
double code_error(double v) {
  if (v <= 0.0031308) return 255 * 12.92 * v * 2 * kFloatRounding + 255 * 2 * kFloatRounding;
  const double log2_v = std::log2(v);
  const double y = log2_v / 2.4;
  const double pow_relative =
      std::log(2.0) * (log2_error(v) / 2.4 + 2 * kFloatRounding * std::abs(y)) +
      (6 + 4 * std::abs(y)) * kFloatRounding;
  return 255 * (1.055 * std::pow(v, 1 / 2.4) * pow_relative + 4 * kFloatRounding) +
         2 * 255 * kFloatRounding;
}

// The same for the log-domain path at saturation s, from a = log2 C - log2 Lw (the channel
// and the reference's Lw), a's error on the GPU (its two log2 and what C and Lw were off by)
// and the GPU's Ld: d = log2 C_d = s a + log2 Ld, with log2 Ld's error, Ld off by 2 roundings
// (the program that writes the codes and the one that wrote Ld for this test are compiled
// apart), the difference, the product with float(s) and the sum each rounded once. Then exp2
// of d / 2.4 (two more roundings) with exp2's (3 + 2|y|) ULP, or of d itself on the curve's
// toe, and the encode as above. Where d is within its error of log2(0.0031308) the toe may be
// taken on either side, which the curve's step there (2.9e-8) adds to.
double log_domain_code_error(double a, double a_error, double ld, double s) {
  const double d = s * a + std::log2(ld);
  if (d >= 0) return 2 * 255 * kFloatRounding;  // clamped to 1 on both sides
  const double d_error = s * a_error + log2_error(ld) + 2 * kFloatRounding / std::log(2.0) +
                         kFloatRounding * (std::abs(a) * (1 + s) + std::abs(s * a) + std::abs(d));
  constexpr double kToe = -8.319252934672928;  // log2(0.0031308)
  const double step = std::abs(d - kToe) <= d_error ? 255 * 2.9e-8 : 0;
  const double v = std::exp2(d);
  if (d <= kToe) {
    const double relative = std::log(2.0) * d_error + (6 + 4 * std::abs(d)) * kFloatRounding;
    return 255 * 12.92 * v * (relative + 2 * kFloatRounding) + 2 * 255 * kFloatRounding + step;
  }
  const double y = d / 2.4;
  const double relative = std::log(2.0) * (d_error / 2.4 + 2 * kFloatRounding * std::abs(y)) +
                          (6 + 4 * std::abs(y)) * kFloatRounding;
  return 255 * (1.055 * std::pow(v, 1 / 2.4) * relative + 4 * kFloatRounding) +
         2 * 255 * kFloatRounding + step;
}

// Linear input: log2 C of the channel itself, log2 Lw of the float dot product (6 roundings).
double linear_input_a_error(double c, double lw) {
  return log2_error(c) + log2_error(lw) + 6 * kFloatRounding / std::log(2.0);
}

// The sRGB curve, extended past 1 as the GPU extends it (IEC 61966-2-1's formula).
double srgb_decode_extended(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

// sRGB-encoded input e: log2 C is the decode's own log2 (luminance.glsl, srgb_decoded_log2).
// On the toe log2 e less log2(12.92) (a float constant: 4 roundings of it), and C = e / 12.92
// (2 roundings); on the curve 2.4 log2((e + 0.055) / 1.055) (x off by 4 roundings, the product
// by 2) and C = exp2 of it, which exp2's error and log2 C's carry into C. Lw, the float dot
// product of those channels, is off by their largest relative error and 6 roundings.
struct DecodedErrors {
  double log_c = 0, relative_c = 0;
};
DecodedErrors decoded_errors(double e) {
  const double c = srgb_decode_extended(e);
  if (e <= 0.04045)
    return {log2_error(e) + (4 * 3.7 + std::abs(std::log2(c))) * kFloatRounding,
            2 * kFloatRounding};
  const double x = (e + 0.055) / 1.055;
  const double log_c = 2.4 * (log2_error(x) + 4 * kFloatRounding / std::log(2.0)) +
                       2 * kFloatRounding * std::abs(std::log2(c));
  return {log_c, std::log(2.0) * log_c + (6 + 4 * std::abs(std::log2(c))) * kFloatRounding};
}

// Whether the display pass runs colour recovery and the encoding in the log domain for
// `params` (tonemap/gpu/display.cpp).
bool log_domain(const tonemap::ToneMapParams& params) {
  return params.saturation != 0 && params.saturation != 1 && params.gamut == tonemap::Gamut::Clip;
}

class GpuEncode : public gpu_test::PipelineTest {
 protected:
  // `srgb`: the image holds sRGB-encoded display values (Pipeline::set_input_encoding).
  void expect_codes(const tonemap::Image& image, const tonemap::ToneMapParams& params, bool dither,
                    unsigned seed, const std::string& what, bool srgb = false) {
    pipeline_->set_parameters(params);
    pipeline_->set_input_encoding(srgb);
    const tonemap::Image8 gpu = pipeline_->process_srgb8(image, 0.0, true, dither, seed);
    // The linear values the reference encodes, and each sample's window around a tie.
    tonemap::ImageD linear;
    std::function<double(size_t, int)> window;
    if (log_domain(params)) {
      // The reference's colour recovery, in double, of the reference's C and Lw and the
      // GPU's Ld; and each sample's window.
      const tonemap::Plane ld = pipeline_->read_stage(tonemap::gpu::Stage::DisplayLuminance);
      linear = tonemap::ImageD(image.width, image.height, 3);
      std::vector<double> windows(image.pixels() * 3);
      for (size_t i = 0; i < image.pixels(); ++i) {
        double c[3], lw_relative = 6 * kFloatRounding;
        DecodedErrors errors[3];
        for (int k = 0; k < 3; ++k) {
          const double e = tonemap::sanitize_sample(image.pixel(i)[k]);
          c[k] = srgb ? srgb_decode_extended(e) : e;
          if (srgb) errors[k] = decoded_errors(e);
          if (c[k] > 0)
            lw_relative = std::max(lw_relative, errors[k].relative_c + 6 * kFloatRounding);
        }
        const double lw = tonemap::rec709_luminance(c[0], c[1], c[2]);
        for (int k = 0; k < 3; ++k) {
          const bool black = c[k] == 0 || lw == 0 || ld.data[i] == 0;
          linear.pixel(i)[k] = black ? 0 : std::pow(c[k] / lw, params.saturation) * ld.data[i];
          const double a = black ? 0 : std::log2(c[k]) - std::log2(lw);
          const double a_error =
              srgb ? errors[k].log_c + log2_error(lw) + lw_relative / std::log(2.0)
                   : linear_input_a_error(c[k], lw);
          windows[i * 3 + k] =
              black ? 2 * 255 * kFloatRounding
                    : log_domain_code_error(a, a_error, ld.data[i], params.saturation);
        }
      }
      window = [windows](size_t i, int c) { return windows[i * 3 + c]; };
    } else {
      linear = pipeline_->process_linear(image, 0.0, true);
      window = [&](size_t i, int c) {
        return code_error(std::clamp(linear.pixel(i)[c], 0.0, 1.0));
      };
    }
    const tonemap::Image8 reference = tonemap::encode_srgb8(linear, dither, seed);
    size_t ties = 0, wrong = 0;
    for (size_t i = 0; i < linear.pixels(); ++i) {
      const int x = static_cast<int>(i % linear.width), y = static_cast<int>(i / linear.width);
      for (int c = 0; c < 3; ++c) {
        const int got = gpu.pixel(i)[c], want = reference.pixel(i)[c];
        if (got == want) continue;
        // The reference's value before rounding, and its distance from the tie between the
        // two codes.
        const double v = std::clamp(linear.pixel(i)[c], 0.0, 1.0);
        const double e =
            255 * tonemap::srgb_encode(v) + (dither ? tonemap::dither_noise(x, y, c, seed) : 0);
        const double to_tie = std::abs(e - std::floor(e) - 0.5);
        if (std::abs(got - want) == 1 && to_tie <= window(i, c)) {
          ++ties;
        } else if (++wrong <= 3) {
          ADD_FAILURE() << what << ": pixel " << i << " channel " << c << ": " << got << " for "
                        << want << " (v = " << v << ", " << to_tie << " from a tie, bound "
                        << window(i, c) << ")";
        }
      }
    }
    EXPECT_EQ(wrong, 0u) << what;
    // A value within e of a tie is a chance of 2 e per sample: a handful in a million.
    EXPECT_LE(ties, 1 + linear.pixels() * 3 / 10000) << what;
  }
};

// Saturation 0.6 (the default) runs in the log domain, 1 and a scaled gamut through the
// linear colour.
tonemap::ToneMapParams with(double saturation, tonemap::Gamut gamut) {
  tonemap::ToneMapParams params;
  params.saturation = saturation;
  params.gamut = gamut;
  return params;
}
const tonemap::ToneMapParams kPaths[] = {with(0.6, tonemap::Gamut::Clip),
                                         with(1.0, tonemap::Gamut::Clip),
                                         with(0.6, tonemap::Gamut::Scale)};

std::string path_name(const tonemap::ToneMapParams& params) {
  return " saturation " + std::to_string(params.saturation) +
         (params.gamut == tonemap::Gamut::Clip ? "" : " gamut scale");
}

TEST_P(GpuEncode, CodesAreTheReferencesOnTheRealImages) {
  for (const char* name : gpu_test::kRealImages) {
    for (const tonemap::ToneMapParams& params : kPaths) {
      const std::string what = name + path_name(params);
      expect_codes(gpu_test::real_image(name), params, false, 0, what);
      expect_codes(gpu_test::real_image(name), params, true, 5, what + " dithered");
    }
  }
}

// Every code: a ramp through [0, 1] and past it (clamped), at 4096 steps a code.
TEST_P(GpuEncode, EveryCodeOfARamp) {
  tonemap::Image image(4096, 64, 3);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 4096; ++x) {
      const float v = static_cast<float>((y * 4096 + x) / (4096.0 * 60));  // 0 .. 1.07
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = v;
    }
  }
  for (const tonemap::ToneMapParams& params : kPaths)
    expect_codes(image, params, false, 0, "ramp" + path_name(params));
}

// sRGB-encoded input (a program's 8-bit display values in the shim's float buffer): in the
// log domain the decode gives log2 C without a pow. A coloured ramp and the real images read
// as encoded values, the curve's extension past 1 included.
TEST_P(GpuEncode, CodesOfSrgbEncodedInput) {
  tonemap::Image ramp(1024, 16, 3);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 1024; ++x) {
      const float v = static_cast<float>((y * 1024 + x) / (1024.0 * 15));  // 0 .. 1.07
      const float rgb[3] = {v, 0.5f * v, 1.0f - v / 2};
      for (int c = 0; c < 3; ++c) ramp.at(x, y, c) = rgb[c];
    }
  }
  for (const tonemap::ToneMapParams& params : kPaths) {
    expect_codes(ramp, params, false, 0, "sRGB ramp" + path_name(params), true);
    for (const char* name : gpu_test::kRealImages)
      expect_codes(gpu_test::real_image(name), params, true, 5,
                   std::string("sRGB ") + name + path_name(params), true);
  }
}

// The same seed gives the same noise, another seed other noise.
TEST_P(GpuEncode, DitherIsReproducible) {
  const tonemap::Image image = gpu_test::real_image("studio");
  pipeline_->set_parameters({});
  const tonemap::Image8 a = pipeline_->process_srgb8(image, 0.0, true, true, 5);
  EXPECT_EQ(a.data, pipeline_->process_srgb8(image, 0.0, true, true, 5).data);
  EXPECT_NE(a.data, pipeline_->process_srgb8(image, 0.0, true, true, 6).data);
  EXPECT_NE(a.data, pipeline_->process_srgb8(image, 0.0, true, false).data);
}

INSTANTIATE_TEST_SUITE_P(Contexts, GpuEncode, ::testing::ValuesIn(gpu_test::kBackends),
                         gpu_test::backend_name);

}  // namespace
