#include <cstdio>
#include <string>

#include "tonemap/io.hpp"

namespace tonemap {

namespace {

// Text from a file (channel names, header tokens, decoder messages) can hold newlines,
// terminal escapes and bytes of any encoding: the problem is escaped whole, so every error
// stays one plain ASCII line. The path is the user's own argument: only its control bytes.
std::string escaped(const std::string& text, bool keep_high_bytes) {
  std::string out;
  for (unsigned char c : text) {
    if ((c >= 0x20 && c < 0x7f) || (keep_high_bytes && c >= 0x80)) {
      out += static_cast<char>(c);
    } else {
      char code[8];
      std::snprintf(code, sizeof code, "\\x%02x", c);
      out += code;
    }
  }
  return out;
}

}  // namespace

IoError::IoError(const std::string& path, const std::string& problem)
    : std::runtime_error(escaped(path, true) + ": " + escaped(problem, false)),
      path_(path),
      problem_(problem) {}

void check_dimensions(const std::string& path, long long width, long long height) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width <= 0 || height <= 0) throw IoError(path, "invalid image size " + size);
  if (width > kMaxImageSide || height > kMaxImageSide) {
    throw IoError(path, "image size " + size + " exceeds the limit of " +
                            std::to_string(kMaxImageSide) + " pixels a side");
  }
  if (static_cast<unsigned long long>(width) * height > kMaxImagePixels) {
    throw IoError(path, "image size " + size + " exceeds the limit of " +
                            std::to_string(kMaxImagePixels) + " pixels");
  }
}

}  // namespace tonemap
