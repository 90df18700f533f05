// What the subcommands share: writing results and reports.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "tonemap/params.hpp"
#include "tonemap/raster.hpp"

namespace hdrtm {

// Writes a linear result by the file's extension: .png is clamped, sRGB-encoded and 8-bit
// (optionally dithered); .exr, .pfm and .hdr keep linear floats.
void write_result(const std::string& path, const tonemap::ImageD& image, bool dither,
                  unsigned dither_seed = 0);

// Writes `report` to `path` (pretty-printed); non-finite numbers become null.
void write_json(const std::string& path, const nlohmann::json& report);

// A number for JSON: null when it is not finite.
nlohmann::json finite_or_null(double value);

// "zones" in JSON: the number, or "auto".
nlohmann::json zones_json(const tonemap::ToneMapParams& params);

}  // namespace hdrtm
