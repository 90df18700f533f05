// Binary PGM (P5): the Jacksboro DEM's format. 16-bit samples are big-endian (maxval > 255).
#include <cctype>
#include <cstring>

#include "mapped_file.hpp"
#include "terrain/dem.hpp"

namespace terrain {
namespace {

class PgmDem final : public DemSource {
 public:
  PgmDem(MappedFile file, std::string path, int w, int h, int bytes, size_t offset)
      : file_(std::move(file)),
        path_(std::move(path)),
        w_(w),
        h_(h),
        bytes_(bytes),
        offset_(offset) {}
  int width() const override { return w_; }
  int height() const override { return h_; }
  bool needs_scan() const override { return false; }  // integers: no NaN, no nodata
  std::string description() const override {
    return path_ + " (PGM " + std::to_string(w_) + "x" + std::to_string(h_) + ", " +
           std::to_string(bytes_ * 8) + "-bit)";
  }
  void read(int x0, int y0, int w, int h, float* out) const override {
    const auto* p = reinterpret_cast<const unsigned char*>(file_.data()) + offset_;
    for (int y = 0; y < h; ++y) {
      const unsigned char* row = p + (static_cast<size_t>(y0 + y) * w_ + x0) * bytes_;
      for (int x = 0; x < w; ++x)
        out[static_cast<size_t>(y) * w + x] =
            bytes_ == 2 ? static_cast<float>(row[2 * x] << 8 | row[2 * x + 1]) : row[x];
    }
  }

 private:
  MappedFile file_;
  std::string path_;
  int w_, h_, bytes_;
  size_t offset_;
};

// The next header field: skips whitespace and # comments, reads a decimal number.
long header_number(const unsigned char* d, size_t size, size_t& pos, const std::string& path,
                   const char* what) {
  while (pos < size) {
    if (std::isspace(d[pos])) {
      ++pos;
    } else if (d[pos] == '#') {
      while (pos < size && d[pos] != '\n') ++pos;
    } else {
      break;
    }
  }
  long value = 0;
  size_t start = pos;
  while (pos < size && std::isdigit(d[pos]) && value < 1'000'000'000)
    value = value * 10 + (d[pos++] - '0');
  if (pos == start) throw DemError(path + ": PGM header: missing or bad " + what);
  return value;
}

}  // namespace

std::unique_ptr<DemSource> open_pgm(const std::string& path) {
  MappedFile file(path);
  const auto* d = reinterpret_cast<const unsigned char*>(file.data());
  const size_t size = file.size();
  if (size < 2 || d[0] != 'P' || d[1] != '5')
    throw DemError(path + ": not a binary PGM (no P5 magic)");
  size_t pos = 2;
  const long w = header_number(d, size, pos, path, "width");
  const long h = header_number(d, size, pos, path, "height");
  const long maxval = header_number(d, size, pos, path, "maxval");
  if (pos >= size || !std::isspace(d[pos])) throw DemError(path + ": PGM header: no sample data");
  ++pos;  // the single whitespace before the samples
  if (w < 1 || h < 1 || maxval < 1 || maxval > 65535)
    throw DemError(path + ": PGM header: bad width, height or maxval");
  const int bytes = maxval > 255 ? 2 : 1;
  const size_t need = static_cast<size_t>(w) * static_cast<size_t>(h) * bytes;
  if (size - pos < need)
    throw DemError(path + ": truncated: " + std::to_string(w) + "x" + std::to_string(h) +
                   " samples need " + std::to_string(need) + " bytes after the header, found " +
                   std::to_string(size - pos));
  if (w < 2 || h < 2)
    throw DemError(path + ": " + std::to_string(w) + "x" + std::to_string(h) +
                   " DEM: at least 2x2 samples are needed");
  return std::make_unique<PgmDem>(std::move(file), path, static_cast<int>(w), static_cast<int>(h),
                                  bytes, pos);
}

}  // namespace terrain
