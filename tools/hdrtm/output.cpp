#include "output.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

void write_image(const std::string& path, const tonemap::Image& image, bool dither,
                 unsigned dither_seed) {
  using tonemap::FileFormat;
  switch (tonemap::format_from_extension(path)) {
    case FileFormat::Png: {
      tonemap::Image8 encoded(image.width, image.height, image.channels);
      std::vector<double> row(static_cast<size_t>(image.width) * image.channels);
      for (int y = 0; y < image.height; ++y) {
        std::copy(&image.at(0, y), &image.at(0, y) + row.size(), row.begin());
        tonemap::encode_srgb8_row(row.data(), image.width, image.channels, y, dither, dither_seed,
                                  &encoded.at(0, y));
      }
      return tonemap::write_png(path, encoded);
    }
    case FileFormat::OpenExr:
      return tonemap::write_exr(path, image);
    case FileFormat::Pfm:
      return tonemap::write_pfm(path, image);
    case FileFormat::RadianceHdr:
      return tonemap::write_radiance_hdr(path, image);
    case FileFormat::Tiff:
      break;
  }
  throw tonemap::IoError(path, "TIFF output is not supported (use .exr, .pfm, .hdr or .png)");
}

tonemap::FrameResult map_global(tonemap::Image& image, const tonemap::ToneMapParams& params,
                                const tonemap::KeyLuminance& key_luminance,
                                std::optional<tonemap::Image8>* encoded, bool dither,
                                unsigned dither_seed) {
  const int w = image.width, channels = image.channels;
  if (encoded) encoded->emplace(w, image.height, channels);
  return tonemap::tone_map_global_rows(image, params, key_luminance, [&](int y, const double* row) {
    if (encoded) {
      tonemap::encode_srgb8_row(row, w, channels, y, dither, dither_seed, &(**encoded).at(0, y));
    } else {
      std::copy(row, row + static_cast<size_t>(w) * channels, &image.at(0, y));
    }
  });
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
