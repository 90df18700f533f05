// The --texture image: any file tonemap/io reads (OpenEXR, Radiance .hdr, PFM, PNG, float TIFF)
// or a JPEG (stb_image), as the display-referred colours the terrain texture holds.
#pragma once

#include <string>

#include "terrain/texture.hpp"

namespace hdrterrain {

// Linear float files are clamped to [0, 1] and sRGB-encoded; 8-bit files keep their values
// (PNG is decoded to linear by tonemap/io and encoded back). Grey images become grey RGB, alpha
// is dropped. Throws std::runtime_error (tonemap::IoError included) naming the file.
terrain::ColourImage read_colour_image(const std::string& path);

}  // namespace hdrterrain
