#include "tonemap/accuracy.hpp"

#include <stdexcept>

#include "tonemap/pipeline.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::gpu {

namespace {

// A plane as grey RGB, for compare().
ImageD as_rgb(const Plane& p) {
  ImageD out(p.width, p.height, 3);
  for (size_t i = 0; i < p.pixels(); ++i) {
    for (int c = 0; c < 3; ++c) out.pixel(i)[c] = p.data[i];
  }
  return out;
}

ErrorMetrics plane_error(const Plane& reference, const Plane& test) {
  CompareOptions options;
  options.luminance = true;  // grey: one sample per pixel
  return compare(as_rgb(reference), as_rgb(test), options);
}

std::string scale_name(int zone) {
  char text[48];
  std::snprintf(text, sizeof text, "convolution s=%.3g (zone %d)", zone_scale(zone), zone);
  return text;
}

}  // namespace

std::vector<StageError> stage_errors(Pipeline& pipeline, const Image& image,
                                     const ToneMapParams& params, Precision precision,
                                     BlurMethod blur) {
  if (params.zones < 1)
    throw std::invalid_argument("stage_errors: needs the local operator (zones > 0)");
  const Plane lw = luminance(image);
  const Plane scaled = scale_luminance(lw, params.key, log_average(lw, params.delta));
  const LocalOperatorResult local =
      local_operator(scaled, params.key, params.phi, params.epsilon, params.zones);
  const FrameResult reference = tone_map(image, params);

  std::vector<StageError> errors;
  // The smallest convolution: a one-zone frame leaves V_0 in the pipeline.
  ToneMapParams one_zone = params;
  one_zone.zones = 1;
  pipeline.set_parameters(one_zone, {}, precision, blur);
  pipeline.process_linear(image, 0.0, true);
  errors.push_back(
      {"scaled luminance", plane_error(scaled, pipeline.read_stage(Stage::ScaledLuminance))});
  errors.push_back({scale_name(0), plane_error(gaussian_blur(scaled, zone_scale(0)),
                                               pipeline.read_stage(Stage::LargestConvolution))});

  pipeline.set_parameters(params, {}, precision, blur);
  const ImageD final_image = pipeline.process_linear(image, 0.0, true);
  const int last = params.zones - 1;
  if (last > 0) {
    errors.push_back(
        {scale_name(last), plane_error(gaussian_blur(scaled, zone_scale(last)),
                                       pipeline.read_stage(Stage::LargestConvolution))});
  }
  errors.push_back(
      {"local area luminance V_m",
       plane_error(local.local_luminance, pipeline.read_stage(Stage::LocalLuminance))});
  errors.push_back({"final image", compare(reference.image, final_image, {})});
  return errors;
}

}  // namespace tonemap::gpu
