// Planes are not cleared (every stage writes a sample before it reads it), and a large one is
// mapped on its own with the kernel asked for 2 MB pages: touching fresh memory costs a page
// fault every 4 KB (11 us each on the 2-core VM of docs/hdrtm.md's timings, more than the
// blurs of the page cost), and a 2 MB page is one fault for 512 of them. Where the kernel
// offers none (THP off), madvise is a hint and the plane is an ordinary mapping.
#include <sys/mman.h>

#include <cstdint>
#include <new>
#include <utility>

#include "tonemap/cpu.hpp"

namespace tonemap::cpu {

namespace {

constexpr size_t kHugePage = size_t{2} << 20;

// Whole cache lines (16 floats), an odd number of them.
size_t padded_stride(int width) {
  const size_t lines = (static_cast<size_t>(width) + 15) / 16;
  return 16 * (lines % 2 ? lines : lines + 1);
}

}  // namespace

FloatPlane::FloatPlane(int width, int height)
    : width_(width), height_(height), stride_(padded_stride(width)) {
  const size_t floats = stride_ * height;
  const size_t bytes = floats * sizeof(float);
  if (bytes < kHugePage) {
    data_ = new float[floats];
    return;
  }
  // Over-allocate by a page so that the plane can start on a 2 MB boundary; the slack is
  // never touched, so it costs address space only.
  bytes_ = bytes + kHugePage;
  void* mapping = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapping == MAP_FAILED) throw std::bad_alloc();
  const auto address = reinterpret_cast<std::uintptr_t>(mapping);
  const std::uintptr_t aligned = (address + kHugePage - 1) & ~(kHugePage - 1);
#ifdef MADV_HUGEPAGE
  madvise(reinterpret_cast<void*>(aligned), bytes_ - (aligned - address), MADV_HUGEPAGE);
#endif
  mapping_ = mapping;
  data_ = reinterpret_cast<float*>(aligned);
}

FloatPlane::~FloatPlane() {
  if (mapping_) {
    munmap(mapping_, bytes_);
  } else {
    delete[] data_;
  }
}

FloatPlane::FloatPlane(FloatPlane&& other) noexcept
    : width_(std::exchange(other.width_, 0)),
      height_(std::exchange(other.height_, 0)),
      stride_(std::exchange(other.stride_, 0)),
      data_(std::exchange(other.data_, nullptr)),
      mapping_(std::exchange(other.mapping_, nullptr)),
      bytes_(std::exchange(other.bytes_, 0)) {}

FloatPlane& FloatPlane::operator=(FloatPlane&& other) noexcept {
  if (this != &other) {
    FloatPlane gone(std::move(*this));
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    stride_ = std::exchange(other.stride_, 0);
    data_ = std::exchange(other.data_, nullptr);
    mapping_ = std::exchange(other.mapping_, nullptr);
    bytes_ = std::exchange(other.bytes_, 0);
  }
  return *this;
}

}  // namespace tonemap::cpu
