// Portable float map: "PF" (RGB) or "Pf" (grey), width, height, scale (negative = little
// endian), one whitespace byte, then float32 rows from the bottom up. Read and written a row
// at a time: the image is the only copy in memory.
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/byte_reader.hpp"
#include "tonemap/io.hpp"

namespace tonemap {

namespace {

class HeaderParser {
 public:
  explicit HeaderParser(io::ByteReader& in) : in_(in) {}

  std::string token(const char* what) {
    while (in_.peek() >= 0 && std::isspace(in_.peek())) in_.get();
    std::string t;
    while (in_.peek() >= 0 && !std::isspace(in_.peek()) && t.size() < 64)
      t += static_cast<char>(in_.get());
    if (t.empty()) throw IoError(in_.path(), std::string("truncated PFM header (no ") + what + ")");
    return t;
  }

  long long integer(const char* what) {
    const std::string t = token(what);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (end != t.c_str() + t.size() || errno != 0) {
      throw IoError(in_.path(),
                    std::string("corrupt PFM header: ") + what + " '" + t + "' is not an integer");
    }
    return v;
  }

  // The single whitespace byte that ends the header.
  void end_of_header() {
    const int c = in_.get();
    if (c < 0 || !std::isspace(c))
      throw IoError(in_.path(), "truncated PFM header (no pixel data)");
  }

 private:
  io::ByteReader& in_;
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
  io::ByteReader in(path);
  HeaderParser header(in);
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
  header.end_of_header();
  // The data is uncompressed: a short file is found from its size, before any allocation.
  const size_t row_bytes = static_cast<size_t>(width) * file_channels * 4;
  const size_t needed = row_bytes * height;
  const size_t available = in.size() - std::min(in.size(), in.offset());
  if (available < needed) {
    throw IoError(path, "truncated PFM file: " + std::to_string(available) +
                            " bytes of pixel data, " + std::to_string(needed) + " expected");
  }

  Image image(static_cast<int>(width), static_cast<int>(height), 3);
  const bool little_endian = scale < 0;
  std::vector<unsigned char> row(row_bytes);
  for (int y = image.height - 1; y >= 0; --y) {
    if (!in.read(row.data(), row.size())) throw IoError(path, "truncated PFM file");
    for (int x = 0; x < image.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        image.at(x, y, c) = read_float(
            &row[(static_cast<size_t>(x) * file_channels + (file_channels == 3 ? c : 0)) * 4],
            little_endian);
      }
    }
  }
  return image;
}

void write_pfm(const std::string& path, const Image& image) {
  check_dimensions(path, image.width, image.height);
  if (image.channels < 3) throw IoError(path, "PFM output needs an RGB image");
  io::write_stream_atomically(path, [&](io::OutputStream& out) {
    const std::string header = "PF\n" + std::to_string(image.width) + " " +
                               std::to_string(image.height) + "\n" +
                               (std::endian::native == std::endian::little ? "-1.0" : "1.0") + "\n";
    out.write(header.data(), header.size());
    std::vector<float> row(3 * static_cast<size_t>(image.width));
    for (int y = image.height - 1; y >= 0; --y) {
      for (int x = 0; x < image.width; ++x) std::memcpy(&row[3 * x], &image.at(x, y), 12);
      out.write(row.data(), row.size() * sizeof(float));
    }
  });
}

}  // namespace tonemap
