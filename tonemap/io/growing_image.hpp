// Readers append rows as they decode them, so that a short file that claims a huge size fails
// at its first missing rows instead of after allocating the whole image.
#pragma once

#include <cstddef>

#include "tonemap/raster.hpp"

namespace tonemap::io {

// Appends `rows` rows to `image`, which will have `final_height` rows. Past a first band the
// whole image is reserved at once: a vector grown row by row doubles its capacity and copies,
// up to three times the image's size at once near the end.
inline void append_rows(Image& image, int rows, int final_height) {
  constexpr int kFirstBand = 256;
  const size_t row = static_cast<size_t>(image.width) * image.channels;
  if (image.height + rows > kFirstBand) image.data.reserve(row * final_height);
  image.data.resize(image.data.size() + row * rows);
  image.height += rows;
}

}  // namespace tonemap::io
