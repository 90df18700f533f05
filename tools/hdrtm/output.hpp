// What the subcommands share: writing results and reports.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "tonemap/params.hpp"
#include "tonemap/pipeline.hpp"
#include "tonemap/raster.hpp"

namespace hdrtm {

// Writes a linear result by the file's extension: .png is clamped, sRGB-encoded and 8-bit
// (optionally dithered); .exr, .pfm and .hdr keep linear floats.
void write_result(const std::string& path, const tonemap::ImageD& image, bool dither,
                  unsigned dither_seed = 0);

// write_result for a float image, without a copy in doubles: .png rows are encoded one at a
// time (from the same double values, so the bytes are write_result's).
void write_image(const std::string& path, const tonemap::Image& image, bool dither,
                 unsigned dither_seed = 0);

// The global operator streamed (tonemap::tone_map_global_rows), with no plane of doubles:
// with `encoded`, rows are sRGB-encoded into it (as write_result's .png), otherwise they are
// written over `image` as floats, as write_result's linear formats would store them.
tonemap::FrameResult map_global(tonemap::Image& image, const tonemap::ToneMapParams& params,
                                const tonemap::KeyLuminance& key_luminance,
                                std::optional<tonemap::Image8>* encoded, bool dither,
                                unsigned dither_seed);

// Writes `report` to `path` (pretty-printed); non-finite numbers become null.
void write_json(const std::string& path, const nlohmann::json& report);

// A number for JSON: null when it is not finite.
nlohmann::json finite_or_null(double value);

// "zones" in JSON: the number, or "auto".
nlohmann::json zones_json(const tonemap::ToneMapParams& params);

}  // namespace hdrtm
