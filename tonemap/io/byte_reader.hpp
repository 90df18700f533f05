// Buffered reading of a file byte by byte, for the formats decoded by hand: only a buffer's
// worth of the file is in memory at a time, so a decoder can fill its image as it reads.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace tonemap::io {

class ByteReader {
 public:
  // Opens `path`; throws IoError when it cannot.
  explicit ByteReader(const std::string& path);

  // The next byte, or -1 at the end of the file. A read error throws IoError.
  int get() {
    if (pos_ == end_ && !refill()) return -1;
    ++offset_;
    return buffer_[pos_++];
  }
  // The next byte without consuming it, or -1 at the end of the file.
  int peek() {
    if (pos_ == end_ && !refill()) return -1;
    return buffer_[pos_];
  }
  // Reads `n` bytes; false (with what was read in `out`) when the file ends first.
  bool read(unsigned char* out, size_t n);
  // Bytes consumed so far.
  size_t offset() const { return offset_; }
  const std::string& path() const { return path_; }
  // The file's size in bytes (fstat); throws IoError when it cannot be had.
  size_t size() const;

 private:
  bool refill();

  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::vector<unsigned char> buffer_;
  size_t pos_ = 0, end_ = 0, offset_ = 0;
};

}  // namespace tonemap::io
