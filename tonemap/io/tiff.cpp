// Floating-point TIFF through libtiff (what Luminance HDR writes as its linear output).
#include <tiffio.h>

#include <cstdarg>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "io/growing_image.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

namespace {

// libtiff reports through global handlers; the last message is kept for the IoError.
thread_local std::string last_tiff_message;

void capture(const char* module, const char* format, va_list args) {
  char text[512];
  std::vsnprintf(text, sizeof text, format, args);
  last_tiff_message = module ? std::string(module) + ": " + text : std::string(text);
}

void install_handlers() {
  TIFFSetErrorHandler(capture);
  TIFFSetWarningHandler(nullptr);
}

std::string tiff_problem(const std::string& what) {
  return last_tiff_message.empty() ? what : what + " (" + last_tiff_message + ")";
}

}  // namespace

Image read_tiff(const std::string& path) {
  install_handlers();
  last_tiff_message.clear();
  std::unique_ptr<TIFF, void (*)(TIFF*)> tif(TIFFOpen(path.c_str(), "r"), TIFFClose);
  if (!tif) throw IoError(path, tiff_problem("cannot read TIFF file"));
  uint32_t width = 0, height = 0;
  uint16_t samples = 1, bits = 1, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
  TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &width);
  TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &height);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_PLANARCONFIG, &planar);
  check_dimensions(path, width, height);
  if (format != SAMPLEFORMAT_IEEEFP || bits != 32) {
    throw IoError(path, "only 32-bit floating-point TIFF is supported (this file has " +
                            std::to_string(bits) + "-bit " +
                            (format == SAMPLEFORMAT_IEEEFP ? "float" : "integer") + " samples)");
  }
  if (samples < 1 || samples > 4 || planar != PLANARCONFIG_CONTIG || TIFFIsTiled(tif.get())) {
    throw IoError(path,
                  "unsupported TIFF layout (" + std::to_string(samples) +
                      " samples per pixel; only interleaved strips of 1 to 4 samples are read)");
  }
  const bool grey = samples <= 2;
  const bool alpha = samples == 2 || samples == 4;
  // Rows are appended as they are read (growing_image.hpp).
  Image image(static_cast<int>(width), 0, alpha ? 4 : 3);
  std::vector<float> row(static_cast<size_t>(width) * samples);
  if (TIFFScanlineSize(tif.get()) != static_cast<tmsize_t>(row.size() * sizeof(float))) {
    throw IoError(path, "unexpected TIFF scanline size");
  }
  for (uint32_t y = 0; y < height; ++y) {
    if (TIFFReadScanline(tif.get(), row.data(), y) < 0) {
      throw IoError(path,
                    tiff_problem("corrupt or truncated TIFF data at row " + std::to_string(y)));
    }
    io::append_rows(image, 1, static_cast<int>(height));
    for (uint32_t x = 0; x < width; ++x) {
      const float* src = &row[static_cast<size_t>(x) * samples];
      float* dst = &image.at(static_cast<int>(x), static_cast<int>(y));
      for (int c = 0; c < 3; ++c) dst[c] = grey ? src[0] : src[c];
      if (alpha) dst[3] = src[samples - 1];
    }
  }
  return image;
}

}  // namespace tonemap
