// Digital elevation models as the pre-processor reads them: a source of height samples read by
// window, so that a tile needs only its own 257² samples whatever the DEM's size.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace terrain {

// Bad input (unreadable, truncated, wrong size, too small, NaN, nothing but nodata).
struct DemError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class DemSource {
 public:
  virtual ~DemSource() = default;
  virtual int width() const = 0;
  virtual int height() const = 0;
  // Samples [x0, x0+w) × [y0, y0+h), row-major with stride w, in the source's own height units
  // (metres times nothing: the caller applies its height scale). Row 0 is the first stored row.
  virtual void read(int x0, int y0, int w, int h, float* out) const = 0;
  // The value that marks a missing sample, if the source has one (NaN means NaN samples).
  virtual std::optional<float> nodata() const { return std::nullopt; }
  // Sample spacing in metres the source itself knows (GDAL's geotransform); 0 when unknown.
  virtual double spacing_x() const { return 0; }
  virtual double spacing_y() const { return 0; }
  // False for sources that cannot hold NaN or nodata (the generator): no scan is needed.
  virtual bool needs_scan() const { return true; }
  virtual std::string description() const = 0;
};

enum class RawType { int16, float32 };

// 16-bit (or 8-bit) binary PGM, P5, big-endian samples; memory-mapped.
std::unique_ptr<DemSource> open_pgm(const std::string& path);
// Headerless little-endian samples, exactly width × height of them; memory-mapped.
std::unique_ptr<DemSource> open_raw(const std::string& path, int width, int height, RawType type);
// Any raster GDAL reads (GeoTIFF, ...): band 1, its nodata, its geotransform's spacing.
std::unique_ptr<DemSource> open_gdal(const std::string& path);
// A PGM by its "P5" magic, otherwise GDAL.
std::unique_ptr<DemSource> open_dem(const std::string& path);
// Seeded fBm (value noise, 2 × size ... 1-sample octaves), size 2^k + 1 with 1 <= k <= 14;
// every sample is a function of (seed, x, y) alone, so tiles generate independently.
std::unique_ptr<DemSource> generate_fbm(int size, uint32_t seed);
// Samples held in memory (tests, callers with their own reader).
std::unique_ptr<DemSource> memory_dem(int width, int height, std::vector<float> samples,
                                      std::optional<float> nodata = std::nullopt);
// A window of another source (crops for tests and comparisons).
std::unique_ptr<DemSource> crop_dem(std::shared_ptr<const DemSource> source, int x0, int y0,
                                    int width, int height);

// Another source with `nodata` as its nodata value (raw files, overriding a file's own).
std::unique_ptr<DemSource> with_nodata(std::shared_ptr<const DemSource> source, float nodata);

// One pass over every sample: the valid range, the nodata count and the fill value. Throws
// DemError for a DEM smaller than 2×2, a NaN that is not nodata, or nothing but nodata.
struct DemSummary {
  double min = 0, max = 0;  // valid samples, source units
  uint64_t nodata_count = 0;
  float fill = 0;  // what nodata samples become: the lowest valid sample
};
DemSummary scan_dem(const DemSource& source);

}  // namespace terrain
