// Headerless little-endian int16 or float32 samples of a size the user gives.
#include <bit>
#include <cstring>

#include "mapped_file.hpp"
#include "terrain/dem.hpp"

namespace terrain {
namespace {

class RawDem final : public DemSource {
 public:
  RawDem(MappedFile file, std::string path, int w, int h, RawType type)
      : file_(std::move(file)), path_(std::move(path)), w_(w), h_(h), type_(type) {}
  int width() const override { return w_; }
  int height() const override { return h_; }
  bool needs_scan() const override { return type_ == RawType::float32; }
  std::string description() const override {
    return path_ + " (raw " + std::to_string(w_) + "x" + std::to_string(h_) +
           (type_ == RawType::int16 ? " int16)" : " float32)");
  }
  void read(int x0, int y0, int w, int h, float* out) const override {
    const size_t bytes = type_ == RawType::int16 ? 2 : 4;
    for (int y = 0; y < h; ++y) {
      const std::byte* row = file_.data() + (static_cast<size_t>(y0 + y) * w_ + x0) * bytes;
      float* o = out + static_cast<size_t>(y) * w;
      if (type_ == RawType::float32) {
        std::memcpy(o, row, w * sizeof(float));  // little-endian host (static_assert below)
      } else {
        for (int x = 0; x < w; ++x) {
          int16_t v;
          std::memcpy(&v, row + 2 * x, 2);
          o[x] = v;
        }
      }
    }
  }

 private:
  MappedFile file_;
  std::string path_;
  int w_, h_;
  RawType type_;
};

static_assert(std::endian::native == std::endian::little, "raw and .hdrt are little-endian");

}  // namespace

std::unique_ptr<DemSource> open_raw(const std::string& path, int width, int height, RawType type) {
  if (width < 2 || height < 2)
    throw DemError(path + ": " + std::to_string(width) + "x" + std::to_string(height) +
                   " DEM: at least 2x2 samples are needed");
  MappedFile file(path);
  const size_t need = static_cast<size_t>(width) * height * (type == RawType::int16 ? 2 : 4);
  if (file.size() != need)
    throw DemError(path + ": " + (file.size() < need ? "truncated" : "wrong size") + ": " +
                   std::to_string(width) + "x" + std::to_string(height) +
                   (type == RawType::int16 ? " int16" : " float32") + " needs " +
                   std::to_string(need) + " bytes, the file has " + std::to_string(file.size()));
  return std::make_unique<RawDem>(std::move(file), path, width, height, type);
}

}  // namespace terrain
