#include "output.hpp"

#include <cmath>

#include "tonemap/encode.hpp"
#include "tonemap/io.hpp"

namespace hdrtm {

void write_result(const std::string& path, const tonemap::ImageD& image, bool dither,
                  unsigned dither_seed) {
  using tonemap::FileFormat;
  switch (tonemap::format_from_extension(path)) {
    case FileFormat::Png:
      tonemap::write_png(path, tonemap::encode_srgb8(image, dither, dither_seed));
      return;
    case FileFormat::OpenExr:
      tonemap::write_exr(path, tonemap::convert_raster<float>(image));
      return;
    case FileFormat::Pfm:
      tonemap::write_pfm(path, tonemap::convert_raster<float>(image));
      return;
    case FileFormat::RadianceHdr:
      tonemap::write_radiance_hdr(path, tonemap::convert_raster<float>(image));
      return;
    case FileFormat::Tiff:
      break;
  }
  throw tonemap::IoError(path, "TIFF output is not supported (use .exr, .pfm, .hdr or .png)");
}

void write_json(const std::string& path, const nlohmann::json& report) {
  tonemap::write_text_file(path, report.dump(2) + "\n");
}

nlohmann::json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json zones_json(const tonemap::ToneMapParams& params) {
  return params.auto_zones ? nlohmann::json("auto") : nlohmann::json(params.zones);
}

}  // namespace hdrtm
