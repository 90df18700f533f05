#include <string>

#include "tonemap/io.hpp"

namespace tonemap {

IoError::IoError(const std::string& path, const std::string& problem)
    : std::runtime_error(path + ": " + problem), path_(path), problem_(problem) {}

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
