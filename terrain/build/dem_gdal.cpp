// Rasters through GDAL: band 1, its nodata value, the sample spacing from the geotransform
// (degrees converted to metres at the raster's central latitude for geographic coordinates).
#include <cpl_error.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <mutex>

#include "terrain/dem.hpp"

namespace terrain {
namespace {

std::string gdal_message() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? std::string(": ") + m : std::string();
}

class GdalDem final : public DemSource {
 public:
  GdalDem(GDALDatasetH ds, std::string path) : ds_(ds), path_(std::move(path)) {
    band_ = GDALGetRasterBand(ds_, 1);
    w_ = GDALGetRasterXSize(ds_);
    h_ = GDALGetRasterYSize(ds_);
    int has = 0;
    const double nd = GDALGetRasterNoDataValue(band_, &has);
    if (has) nodata_ = static_cast<float>(nd);
    double gt[6];
    if (GDALGetGeoTransform(ds_, gt) == CE_None) {
      sx_ = std::hypot(gt[1], gt[4]);
      sy_ = std::hypot(gt[2], gt[5]);
      OGRSpatialReferenceH srs = OSRNewSpatialReference(GDALGetProjectionRef(ds_));
      if (srs && OSRIsGeographic(srs)) {
        // Degrees: metres per degree on the WGS84 ellipsoid at the central latitude.
        const double lat = (gt[3] + gt[5] * h_ / 2) * M_PI / 180;
        sx_ *= 111412.84 * std::cos(lat) - 93.5 * std::cos(3 * lat);
        sy_ *= 111132.92 - 559.82 * std::cos(2 * lat) + 1.175 * std::cos(4 * lat);
      }
      if (srs) OSRDestroySpatialReference(srs);
    }
  }
  ~GdalDem() override { GDALClose(ds_); }
  int width() const override { return w_; }
  int height() const override { return h_; }
  std::optional<float> nodata() const override { return nodata_; }
  double spacing_x() const override { return sx_; }
  double spacing_y() const override { return sy_; }
  std::string description() const override {
    return path_ + " (GDAL " + GDALGetDriverShortName(GDALGetDatasetDriver(ds_)) + " " +
           std::to_string(w_) + "x" + std::to_string(h_) + " " +
           GDALGetDataTypeName(GDALGetRasterDataType(band_)) + ")";
  }
  void read(int x0, int y0, int w, int h, float* out) const override {
    // A GDAL data set handle is not safe for concurrent reads; tiles read one at a time.
    std::lock_guard lock(mutex_);
    if (GDALRasterIO(band_, GF_Read, x0, y0, w, h, out, w, h, GDT_Float32, 0, 0) != CE_None)
      throw DemError(path_ + ": cannot read samples" + gdal_message());
  }

 private:
  GDALDatasetH ds_;
  GDALRasterBandH band_;
  std::string path_;
  int w_ = 0, h_ = 0;
  std::optional<float> nodata_;
  double sx_ = 0, sy_ = 0;
  mutable std::mutex mutex_;
};

}  // namespace

std::unique_ptr<DemSource> open_gdal(const std::string& path) {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);  // messages go into our errors instead
  });
  CPLErrorReset();
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) throw DemError(path + ": not a raster GDAL can read" + gdal_message());
  if (GDALGetRasterCount(ds) < 1) {
    GDALClose(ds);
    throw DemError(path + ": the raster has no bands");
  }
  const int w = GDALGetRasterXSize(ds), h = GDALGetRasterYSize(ds);
  if (w < 2 || h < 2) {
    GDALClose(ds);
    throw DemError(path + ": " + std::to_string(w) + "x" + std::to_string(h) +
                   " DEM: at least 2x2 samples are needed");
  }
  return std::make_unique<GdalDem>(ds, path);
}

}  // namespace terrain
