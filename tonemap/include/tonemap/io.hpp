// Reading and writing image files. Every failure is an IoError whose message names the file
// and the problem; nothing is ever left half-written over an existing output.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include "tonemap/raster.hpp"

namespace tonemap {

// Documented limits: no side above 32768 pixels, no image above 2^28 pixels.
inline constexpr int kMaxImageSide = 32768;
inline constexpr size_t kMaxImagePixels = size_t{1} << 28;

class IoError : public std::runtime_error {
 public:
  IoError(const std::string& path, const std::string& problem);
  const std::string& path() const { return path_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string path_;
  std::string problem_;
};

enum class FileFormat { OpenExr, RadianceHdr, Pfm, Png, Tiff };

// tonemap_files (which adds libtiff): detection, read_image and read_tiff. The rest is
// tonemap_io's, which the shim links alone.

// Detects the format from the file's first bytes (never from its name).
FileFormat detect_format(const std::string& path);
// The output format for a file name: .exr, .hdr, .pfm or .png (case-insensitive); TIFF is
// read only.
FileFormat format_from_extension(const std::string& path);

// Reads any supported file: OpenEXR (RGB, RGBA, Y, YA; half or float; scanline or tiled; any
// compression), Radiance .hdr, PFM (colour or grey), 32-bit float TIFF (what Luminance HDR
// writes), 8-bit PNG (decoded from sRGB to linear).
Image read_image(const std::string& path);
Image read_exr(const std::string& path);
Image read_radiance_hdr(const std::string& path);
Image read_pfm(const std::string& path);
Image read_png(const std::string& path);
Image read_tiff(const std::string& path);

// Linear float outputs.
void write_exr(const std::string& path, const Image& image);
void write_pfm(const std::string& path, const Image& image);
void write_radiance_hdr(const std::string& path, const Image& image);
// 8-bit output of an already encoded image.
void write_png(const std::string& path, const Image8& image);

// Writes a text file (JSON reports, ...) through a temporary file and a rename.
void write_text_file(const std::string& path, const std::string& contents);

// Throws IoError when a size is zero, negative or above the documented limits.
void check_dimensions(const std::string& path, long long width, long long height);

}  // namespace tonemap
