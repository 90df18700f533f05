// Format detection and dispatch.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "io/atomic_file.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

FileFormat detect_format(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw IoError(path, std::string("cannot open the file: ") + std::strerror(errno));
  unsigned char head[8] = {};
  const size_t n = std::fread(head, 1, sizeof head, f);
  const int read_error = std::ferror(f) ? errno : 0;
  std::fclose(f);
  if (read_error)
    throw IoError(path, std::string("cannot read the file: ") + std::strerror(read_error));
  if (n >= 4 && head[0] == 0x76 && head[1] == 0x2f && head[2] == 0x31 && head[3] == 0x01)
    return FileFormat::OpenExr;
  if (n >= 2 && head[0] == '#' && head[1] == '?') return FileFormat::RadianceHdr;
  if (n >= 3 && head[0] == 'P' && (head[1] == 'F' || head[1] == 'f') && std::isspace(head[2]))
    return FileFormat::Pfm;
  if (n >= 8 && std::memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0) return FileFormat::Png;
  if (n >= 4 && (std::memcmp(head, "II*\0", 4) == 0 || std::memcmp(head, "MM\0*", 4) == 0))
    return FileFormat::Tiff;
  if (n == 0) throw IoError(path, "the file is empty");
  throw IoError(path,
                "unrecognised image format (expected OpenEXR, Radiance .hdr, PFM, TIFF or PNG)");
}

FileFormat format_from_extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash)
                        ? ""
                        : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == "exr") return FileFormat::OpenExr;
  if (ext == "hdr" || ext == "pic") return FileFormat::RadianceHdr;
  if (ext == "pfm") return FileFormat::Pfm;
  if (ext == "png") return FileFormat::Png;
  if (ext == "tif" || ext == "tiff") return FileFormat::Tiff;
  throw IoError(path, "unknown output format '." + ext + "' (use .exr, .hdr, .pfm or .png)");
}

Image read_image(const std::string& path) {
  switch (detect_format(path)) {
    case FileFormat::OpenExr:
      return read_exr(path);
    case FileFormat::RadianceHdr:
      return read_radiance_hdr(path);
    case FileFormat::Pfm:
      return read_pfm(path);
    case FileFormat::Png:
      return read_png(path);
    case FileFormat::Tiff:
      return read_tiff(path);
  }
  throw IoError(path, "unrecognised image format");
}

}  // namespace tonemap
