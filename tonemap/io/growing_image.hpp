// Readers append rows as they decode them, so that a short file that claims a huge size fails
// at its first missing rows instead of after allocating the whole image.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>

#include "tonemap/raster.hpp"

namespace tonemap::io {

// Asks the kernel for 2 MB pages over the whole 2 MB pages of [data, data + bytes): fresh
// memory costs a page fault every 4 KB when first touched, 11 us each on the 2-core VM of
// docs/hdrtm.md's timings, a fifth of a 1024x512 `hdrtm map`; a 2 MB page is one fault for
// 512 of them. A hint: where the kernel offers none (THP off) nothing changes.
inline void advise_huge_pages(void* data, size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  const auto address = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (address + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t end = (address + bytes) & ~(kHugePage - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

// Appends `rows` rows to `image`, which will have `final_height` rows. An image of up to
// kReserveAtOnce bytes is reserved whole at the first band (address space only: what the
// kernel backs is what the rows touch, so a short file still costs only its rows); a larger
// one past a first band: a vector grown row by row doubles its capacity and copies, up to
// three times the image's size at once near the end, and the first band's copy into the
// whole image touched its pages twice.
inline void append_rows(Image& image, int rows, int final_height) {
  constexpr int kFirstBand = 256;
  constexpr size_t kReserveAtOnce = size_t{256} << 20;
  const size_t row = static_cast<size_t>(image.width) * image.channels;
  const size_t size = image.data.size() + row * rows;
  if (size > image.data.capacity()) {
    const size_t whole = row * final_height;
    const bool at_once =
        whole * sizeof(float) <= kReserveAtOnce || image.height + rows > kFirstBand;
    image.data.reserve(at_once ? whole : size);
    advise_huge_pages(image.data.data(), image.data.capacity() * sizeof(float));
  }
  image.data.resize(size);
  image.height += rows;
}

}  // namespace tonemap::io
