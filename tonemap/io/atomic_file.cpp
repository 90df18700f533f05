#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "tonemap/io.hpp"

namespace tonemap::io {

namespace {

std::string errno_text() {
  return std::strerror(errno);
}

// Removes the temporary file unless released.
struct TemporaryFile {
  std::string path;
  bool keep = false;
  ~TemporaryFile() {
    if (!keep && !path.empty()) ::unlink(path.c_str());
  }
};

}  // namespace

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  TemporaryFile temporary{path + ".tmp-XXXXXX"};
  const int fd = ::mkstemp(temporary.path.data());
  if (fd < 0) {
    const std::string reason = errno_text();
    temporary.path.clear();
    throw IoError(path, "cannot create the output file: " + reason);
  }
  ::close(fd);
  write(temporary.path);
  // mkstemp creates mode 0600; give the output the mode a plain create would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(temporary.path.c_str(), 0666 & ~mask);
  if (std::rename(temporary.path.c_str(), path.c_str()) != 0) {
    throw IoError(path, "cannot replace the output file: " + errno_text());
  }
  temporary.keep = true;
}

void write_bytes_atomically(const std::string& path, const std::vector<unsigned char>& bytes) {
  write_atomically(path, [&](const std::string& temporary) {
    std::FILE* f = std::fopen(temporary.c_str(), "wb");
    if (!f) throw IoError(path, "cannot write the output file: " + errno_text());
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) throw IoError(path, "cannot write the output file: " + errno_text());
  });
}

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw IoError(path, "cannot open the file: " + errno_text());
  std::vector<unsigned char> bytes;
  unsigned char buffer[1 << 16];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0)
    bytes.insert(bytes.end(), buffer, buffer + n);
  const bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) throw IoError(path, "cannot read the file: " + errno_text());
  return bytes;
}

}  // namespace tonemap::io

namespace tonemap {

void write_text_file(const std::string& path, const std::string& contents) {
  io::write_bytes_atomically(path, std::vector<unsigned char>(contents.begin(), contents.end()));
}

}  // namespace tonemap
