// A read-only memory mapping of a whole file, closed with the object.
#pragma once

#include <cstddef>
#include <string>

namespace terrain {

class MappedFile {
 public:
  // Throws std::runtime_error naming the path when it cannot be opened or mapped.
  explicit MappedFile(const std::string& path);
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  MappedFile(MappedFile&& other) noexcept;
  ~MappedFile();
  const std::byte* data() const { return data_; }
  size_t size() const { return size_; }
  // Gives the mapping away (the caller munmaps it).
  const std::byte* release();

 private:
  const std::byte* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace terrain
