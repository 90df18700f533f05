// Outputs are written beside their destination and renamed into place, so a failed or
// interrupted write never leaves a half-written file over an existing one.
#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace tonemap::io {

// Calls write(temporary_path), then renames the temporary file to `path`. Any exception from
// `write` removes the temporary file and propagates; rename failures throw IoError.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string& temporary_path)>& write);

// An output file being written: each write throws IoError naming the destination on failure.
class OutputStream {
 public:
  OutputStream(std::FILE* file, const std::string& path) : file_(file), path_(path) {}
  void write(const void* data, size_t bytes);

 private:
  std::FILE* file_;
  const std::string& path_;
};

// Opens a temporary file beside `path`, lets `contents` write it, checks that everything
// reached the file (flush and close), then renames it to `path`; any failure throws IoError
// and leaves `path` as it was.
void write_stream_atomically(const std::string& path,
                             const std::function<void(OutputStream& out)>& contents);

// Writes `bytes` to `path` atomically.
void write_bytes_atomically(const std::string& path, const std::vector<unsigned char>& bytes);

// Reads a whole file; throws IoError when it cannot be opened or read.
std::vector<unsigned char> read_bytes(const std::string& path);

}  // namespace tonemap::io
