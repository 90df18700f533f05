// Sources in memory and crops, the PGM-or-GDAL choice, and the scan every file source gets.
#include <cmath>
#include <cstring>
#include <fstream>

#include "terrain/dem.hpp"

namespace terrain {
namespace {

class MemoryDem final : public DemSource {
 public:
  MemoryDem(int w, int h, std::vector<float> s, std::optional<float> nd)
      : w_(w), h_(h), s_(std::move(s)), nodata_(nd) {}
  int width() const override { return w_; }
  int height() const override { return h_; }
  std::optional<float> nodata() const override { return nodata_; }
  std::string description() const override {
    return "in memory " + std::to_string(w_) + "x" + std::to_string(h_);
  }
  void read(int x0, int y0, int w, int h, float* out) const override {
    for (int y = 0; y < h; ++y)
      std::memcpy(out + static_cast<size_t>(y) * w, &s_[static_cast<size_t>(y0 + y) * w_ + x0],
                  w * sizeof(float));
  }

 private:
  int w_, h_;
  std::vector<float> s_;
  std::optional<float> nodata_;
};

class CropDem final : public DemSource {
 public:
  CropDem(std::shared_ptr<const DemSource> s, int x0, int y0, int w, int h)
      : s_(std::move(s)), x0_(x0), y0_(y0), w_(w), h_(h) {}
  int width() const override { return w_; }
  int height() const override { return h_; }
  std::optional<float> nodata() const override { return s_->nodata(); }
  double spacing_x() const override { return s_->spacing_x(); }
  double spacing_y() const override { return s_->spacing_y(); }
  bool needs_scan() const override { return s_->needs_scan(); }
  std::string description() const override {
    return s_->description() + " cropped to " + std::to_string(w_) + "x" + std::to_string(h_) +
           " at (" + std::to_string(x0_) + "," + std::to_string(y0_) + ")";
  }
  void read(int x0, int y0, int w, int h, float* out) const override {
    s_->read(x0_ + x0, y0_ + y0, w, h, out);
  }

 private:
  std::shared_ptr<const DemSource> s_;
  int x0_, y0_, w_, h_;
};

class NodataDem final : public DemSource {
 public:
  NodataDem(std::shared_ptr<const DemSource> s, float nd) : s_(std::move(s)), nd_(nd) {}
  int width() const override { return s_->width(); }
  int height() const override { return s_->height(); }
  std::optional<float> nodata() const override { return nd_; }
  double spacing_x() const override { return s_->spacing_x(); }
  double spacing_y() const override { return s_->spacing_y(); }
  std::string description() const override { return s_->description(); }
  void read(int x0, int y0, int w, int h, float* out) const override {
    s_->read(x0, y0, w, h, out);
  }

 private:
  std::shared_ptr<const DemSource> s_;
  float nd_;
};

}  // namespace

std::unique_ptr<DemSource> with_nodata(std::shared_ptr<const DemSource> source, float nodata) {
  return std::make_unique<NodataDem>(std::move(source), nodata);
}

std::unique_ptr<DemSource> memory_dem(int width, int height, std::vector<float> samples,
                                      std::optional<float> nodata) {
  if (width < 2 || height < 2)
    throw DemError(std::to_string(width) + "x" + std::to_string(height) +
                   " DEM: at least 2x2 samples are needed");
  if (samples.size() != static_cast<size_t>(width) * height)
    throw DemError("in-memory DEM: " + std::to_string(samples.size()) + " samples for " +
                   std::to_string(width) + "x" + std::to_string(height));
  return std::make_unique<MemoryDem>(width, height, std::move(samples), nodata);
}

std::unique_ptr<DemSource> crop_dem(std::shared_ptr<const DemSource> source, int x0, int y0,
                                    int width, int height) {
  if (x0 < 0 || y0 < 0 || width < 2 || height < 2 || x0 + width > source->width() ||
      y0 + height > source->height())
    throw DemError("crop " + std::to_string(width) + "x" + std::to_string(height) + " at (" +
                   std::to_string(x0) + "," + std::to_string(y0) + ") is not inside " +
                   source->description());
  return std::make_unique<CropDem>(std::move(source), x0, y0, width, height);
}

std::unique_ptr<DemSource> open_dem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DemError(path + ": cannot open");
  char magic[2] = {};
  in.read(magic, 2);
  if (in.gcount() == 2 && magic[0] == 'P' && magic[1] == '5') return open_pgm(path);
  return open_gdal(path);
}

DemSummary scan_dem(const DemSource& source) {
  const int w = source.width(), h = source.height();
  if (w < 2 || h < 2) throw DemError(source.description() + ": at least 2x2 samples are needed");
  const std::optional<float> nd = source.nodata();
  const bool nan_is_nodata = nd && std::isnan(*nd);
  DemSummary s;
  s.min = INFINITY;
  s.max = -INFINITY;
  const int strip = std::max(1, (1 << 20) / w);
  std::vector<float> buf(static_cast<size_t>(strip) * w);
  for (int y0 = 0; y0 < h; y0 += strip) {
    const int rows = std::min(strip, h - y0);
    source.read(0, y0, w, rows, buf.data());
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < w; ++x) {
        const float v = buf[static_cast<size_t>(y) * w + x];
        if (std::isnan(v)) {
          if (nan_is_nodata) {
            ++s.nodata_count;
            continue;
          }
          throw DemError(source.description() + ": NaN at sample (" + std::to_string(x) + ", " +
                         std::to_string(y0 + y) + ") and NaN is not the nodata value");
        }
        if (nd && v == *nd) {
          ++s.nodata_count;
          continue;
        }
        if (std::isinf(v))
          throw DemError(source.description() + ": infinite height at sample (" +
                         std::to_string(x) + ", " + std::to_string(y0 + y) + ")");
        s.min = std::min<double>(s.min, v);
        s.max = std::max<double>(s.max, v);
      }
  }
  if (s.nodata_count == static_cast<uint64_t>(w) * h)
    throw DemError(source.description() + ": every sample is nodata");
  s.fill = static_cast<float>(s.min);
  return s;
}

}  // namespace terrain
