#include "io/byte_reader.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "tonemap/io.hpp"

namespace tonemap::io {

ByteReader::ByteReader(const std::string& path)
    : path_(path), file_(std::fopen(path.c_str(), "rb"), std::fclose), buffer_(1 << 16) {
  if (!file_) throw IoError(path, std::string("cannot open the file: ") + std::strerror(errno));
}

bool ByteReader::refill() {
  pos_ = 0;
  end_ = std::fread(buffer_.data(), 1, buffer_.size(), file_.get());
  if (end_ == 0 && std::ferror(file_.get()))
    throw IoError(path_, std::string("cannot read the file: ") + std::strerror(errno));
  return end_ > 0;
}

size_t ByteReader::size() const {
  struct stat st;
  if (::fstat(::fileno(file_.get()), &st) != 0)
    throw IoError(path_, std::string("cannot read the file: ") + std::strerror(errno));
  return static_cast<size_t>(st.st_size);
}

bool ByteReader::read(unsigned char* out, size_t n) {
  while (n > 0) {
    if (pos_ == end_ && !refill()) return false;
    const size_t chunk = std::min(n, end_ - pos_);
    std::memcpy(out, buffer_.data() + pos_, chunk);
    pos_ += chunk;
    offset_ += chunk;
    out += chunk;
    n -= chunk;
  }
  return true;
}

}  // namespace tonemap::io
