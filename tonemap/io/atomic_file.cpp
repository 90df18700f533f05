#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>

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
  // O_EXCL with mode 0666 lets the kernel apply the process umask, as a plain create would;
  // mkstemp's 0600 would need a umask() round trip, which races with other threads.
  static std::atomic<unsigned> counter{0};
  TemporaryFile temporary;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string candidate =
        path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      temporary.path = candidate;
      break;
    }
    if (errno != EEXIST) throw IoError(path, "cannot create the output file: " + errno_text());
  }
  if (temporary.path.empty()) throw IoError(path, "cannot create a temporary output file");
  write(temporary.path);
  if (std::rename(temporary.path.c_str(), path.c_str()) != 0) {
    throw IoError(path, "cannot replace the output file: " + errno_text());
  }
  temporary.keep = true;
}

void OutputStream::write(const void* data, size_t bytes) {
  if (std::fwrite(data, 1, bytes, file_) != bytes)
    throw IoError(path_, "cannot write the output file: " + errno_text());
}

void write_stream_atomically(const std::string& path,
                             const std::function<void(OutputStream& out)>& contents) {
  write_atomically(path, [&](const std::string& temporary) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(temporary.c_str(), "wb"),
                                                         std::fclose);
    if (!file) throw IoError(path, "cannot write the output file: " + errno_text());
    OutputStream out(file.get(), path);
    contents(out);
    if (std::fflush(file.get()) != 0 || std::fclose(file.release()) != 0)
      throw IoError(path, "cannot write the output file: " + errno_text());
  });
}

void write_bytes_atomically(const std::string& path, const std::vector<unsigned char>& bytes) {
  write_stream_atomically(path, [&](OutputStream& out) { out.write(bytes.data(), bytes.size()); });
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
