// Portable float map: "PF" (RGB) or "Pf" (grey), width, height, scale (negative = little
// endian), one whitespace byte, then float32 rows from the bottom up.
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io/atomic_file.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

namespace {

class HeaderParser {
 public:
  HeaderParser(const std::string& path, const std::vector<unsigned char>& bytes)
      : path_(path), bytes_(bytes) {}

  std::string token(const char* what) {
    while (pos_ < bytes_.size() && std::isspace(bytes_[pos_])) ++pos_;
    std::string t;
    while (pos_ < bytes_.size() && !std::isspace(bytes_[pos_]) && t.size() < 64)
      t += static_cast<char>(bytes_[pos_++]);
    if (t.empty()) throw IoError(path_, std::string("truncated PFM header (no ") + what + ")");
    return t;
  }

  long long integer(const char* what) {
    const std::string t = token(what);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (end != t.c_str() + t.size() || errno != 0) {
      throw IoError(path_,
                    std::string("corrupt PFM header: ") + what + " '" + t + "' is not an integer");
    }
    return v;
  }

  // The single whitespace byte that ends the header.
  size_t data_offset() {
    if (pos_ >= bytes_.size() || !std::isspace(bytes_[pos_])) {
      throw IoError(path_, "truncated PFM header (no pixel data)");
    }
    return pos_ + 1;
  }

 private:
  const std::string& path_;
  const std::vector<unsigned char>& bytes_;
  size_t pos_ = 0;
};

float read_float(const unsigned char* p, bool little_endian) {
  std::uint32_t bits;
  std::memcpy(&bits, p, 4);
  if (little_endian != (std::endian::native == std::endian::little)) bits = __builtin_bswap32(bits);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

}  // namespace

Image read_pfm(const std::string& path) {
  const std::vector<unsigned char> bytes = io::read_bytes(path);
  HeaderParser header(path, bytes);
  const std::string magic = header.token("signature");
  if (magic != "PF" && magic != "Pf") throw IoError(path, "not a PFM file (no PF or Pf signature)");
  const int file_channels = magic == "PF" ? 3 : 1;
  const long long width = header.integer("width");
  const long long height = header.integer("height");
  const std::string scale_text = header.token("scale");
  char* end = nullptr;
  const double scale = std::strtod(scale_text.c_str(), &end);
  if (end != scale_text.c_str() + scale_text.size() || !std::isfinite(scale) || scale == 0) {
    throw IoError(path, "corrupt PFM header: scale '" + scale_text + "' is not a non-zero number");
  }
  check_dimensions(path, width, height);
  const size_t offset = header.data_offset();
  const size_t needed = static_cast<size_t>(width) * height * file_channels * 4;
  if (bytes.size() < offset + needed) {
    throw IoError(path, "truncated PFM file: " +
                            std::to_string(bytes.size() - std::min(bytes.size(), offset)) +
                            " bytes of pixel data, " + std::to_string(needed) + " expected");
  }

  Image image(static_cast<int>(width), static_cast<int>(height), 3);
  const bool little_endian = scale < 0;
  for (int y = 0; y < image.height; ++y) {
    const unsigned char* row =
        bytes.data() + offset +
        static_cast<size_t>(image.height - 1 - y) * image.width * file_channels * 4;
    for (int x = 0; x < image.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        image.at(x, y, c) = read_float(
            row + (static_cast<size_t>(x) * file_channels + (file_channels == 3 ? c : 0)) * 4,
            little_endian);
      }
    }
  }
  return image;
}

void write_pfm(const std::string& path, const Image& image) {
  check_dimensions(path, image.width, image.height);
  const std::string header = "PF\n" + std::to_string(image.width) + " " +
                             std::to_string(image.height) + "\n" +
                             (std::endian::native == std::endian::little ? "-1.0" : "1.0") + "\n";
  std::vector<unsigned char> bytes(header.begin(), header.end());
  bytes.reserve(header.size() + image.pixels() * 12);
  for (int y = image.height - 1; y >= 0; --y) {
    for (int x = 0; x < image.width; ++x) {
      const unsigned char* p = reinterpret_cast<const unsigned char*>(&image.at(x, y));
      bytes.insert(bytes.end(), p, p + 12);
    }
  }
  io::write_bytes_atomically(path, bytes);
}

}  // namespace tonemap
