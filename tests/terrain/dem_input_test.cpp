// DEM input: every reader on real and written files, and every bad-input class with its message.
#include <cpl_conv.h>
#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "terrain_test_support.hpp"

namespace {

using namespace terrain_test;

std::string error_of(const std::function<void()>& f) {
  return message_of<terrain::DemError>(f);
}

TEST(DemInput, JacksboroPgm) {
  const auto dem = terrain::open_pgm(jacksboro_path());
  EXPECT_EQ(dem->width(), 403);
  EXPECT_EQ(dem->height(), 344);
  // The README's range, and the first sample from the file's own bytes (big-endian after the
  // header's "P5\n403 344\n65535\n").
  const terrain::DemSummary s = terrain::scan_dem(*dem);
  EXPECT_EQ(s.min, 236);
  EXPECT_EQ(s.max, 1076);
  EXPECT_EQ(s.nodata_count, 0u);
  const std::vector<unsigned char> bytes = file_bytes(jacksboro_path());
  const size_t header = bytes.size() - 403 * 344 * 2;
  float first;
  dem->read(0, 0, 1, 1, &first);
  EXPECT_EQ(first, bytes[header] << 8 | bytes[header + 1]);
  EXPECT_EQ(terrain::open_dem(jacksboro_path())->width(), 403);  // PGM by its magic
}

TEST(DemInput, PgmBadInput) {
  const std::string dir = temp_dir("pgm");
  const std::string truncated = dir + "/truncated.pgm";
  std::vector<unsigned char> bytes = file_bytes(jacksboro_path());
  write_bytes(truncated, bytes.data(), bytes.size() - 10);
  EXPECT_NE(error_of([&] { terrain::open_pgm(truncated); }).find("truncated"), std::string::npos);
  const std::string tiny = dir + "/tiny.pgm";
  write_bytes(tiny, "P5\n1 1\n65535\n\0\1", 15);
  EXPECT_NE(error_of([&] { terrain::open_pgm(tiny); }).find("at least 2x2"), std::string::npos);
  const std::string bad = dir + "/bad.pgm";
  write_bytes(bad, "P5\nx 1\n255\n", 11);
  EXPECT_NE(error_of([&] { terrain::open_pgm(bad); }).find("width"), std::string::npos);
}

TEST(DemInput, RawInt16AndFloat32) {
  const std::string dir = temp_dir("raw");
  const int16_t i16[6] = {-300, 0, 7, 32767, -32768, 12};
  write_bytes(dir + "/a.raw", i16, sizeof i16);
  const auto a = terrain::open_raw(dir + "/a.raw", 3, 2, terrain::RawType::int16);
  std::vector<float> got(6);
  a->read(0, 0, 3, 2, got.data());
  for (int k = 0; k < 6; ++k) EXPECT_EQ(got[k], i16[k]);
  const float f32[4] = {-10.25f, 3.5f, 1e4f, -0.0f};
  write_bytes(dir + "/b.raw", f32, sizeof f32);
  const auto b = terrain::open_raw(dir + "/b.raw", 2, 2, terrain::RawType::float32);
  b->read(1, 0, 1, 2, got.data());
  EXPECT_EQ(got[0], 3.5f);
  EXPECT_EQ(got[1], -0.0f);
  EXPECT_NE(error_of([&] {
              terrain::open_raw(dir + "/a.raw", 4, 2, terrain::RawType::int16);
            }).find("truncated"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              terrain::open_raw(dir + "/a.raw", 2, 2, terrain::RawType::int16);
            }).find("wrong size"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              terrain::open_raw(dir + "/a.raw", 1, 1, terrain::RawType::int16);
            }).find("at least 2x2"),
            std::string::npos);
}

TEST(DemInput, NaNAllNodataAndFill) {
  EXPECT_NE(error_of([] {
              terrain::scan_dem(*terrain::memory_dem(2, 2, {1, NAN, 3, 4}));
            }).find("NaN at sample (1, 0)"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              terrain::scan_dem(*terrain::memory_dem(2, 2, {-9, -9, -9, -9}, -9.f));
            }).find("every sample is nodata"),
            std::string::npos);
  const terrain::DemSummary s = terrain::scan_dem(*terrain::memory_dem(2, 2, {NAN, 5, -2, 8}, NAN));
  EXPECT_EQ(s.nodata_count, 1u);
  EXPECT_EQ(s.fill, -2.f);  // the lowest valid sample
  EXPECT_NE(error_of([] { terrain::memory_dem(1, 1, {1}); }).find("at least 2x2"),
            std::string::npos);
}

// A nodata hole in a built tile is filled with the lowest valid sample, counted once, and the
// mesh meets its bounds over the filled field.
TEST(DemInput, NodataFilledInTheBuild) {
  std::vector<float> s(300 * 280);
  for (size_t k = 0; k < s.size(); ++k) s[k] = 50.f + static_cast<float>(k % 300) * 0.5f;
  for (int y = 100; y < 110; ++y)
    for (int x = 250; x < 270; ++x) s[y * 300 + x] = -32768.f;  // straddles tiles 0 and 1
  const auto dem = terrain::memory_dem(300, 280, s, -32768.f);
  const std::string path = temp_dir("nodata") + "/t.hdrt";
  const terrain::BuildReport r = terrain::build_dataset(*dem, {}, path);
  EXPECT_EQ(r.fill, 50.f);
  // Columns 250..256 are in both tiles (256 the overlap); each tile counts what it holds.
  EXPECT_EQ(r.nodata_filled, 10u * 7 + 10u * 14);
  const terrain::Dataset set = terrain::Dataset::open(path);
  EXPECT_EQ(set.tile(0).header->nodata_filled, 70u);
  const std::vector<double> units = expected_units(*dem, 0, 0, 1.0, 50.f);
  const LevelCheck c = check_level(set.tile(0), 3, units);
  EXPECT_TRUE(c.failures.empty());
  EXPECT_LE(c.max_error_quantised, 7.0);
}

TEST(DemInput, GdalGeoTiffWithNodataAndSpacing) {
  GDALAllRegister();
  const std::string path = temp_dir("gdal") + "/dem.tif";
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  GDALDatasetH ds = GDALCreate(driver, path.c_str(), 5, 4, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  double gt[6] = {500000, 30, 0, 4000000, 0, -30};  // 30 m, projected
  GDALSetGeoTransform(ds, gt);
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  GDALSetRasterNoDataValue(band, -9999);
  std::vector<float> v(20);
  for (int k = 0; k < 20; ++k) v[k] = -100.f + 10.f * k;
  v[7] = -9999;
  ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, 5, 4, v.data(), 5, 4, GDT_Float32, 0, 0), CE_None);
  GDALClose(ds);
  const auto dem = terrain::open_dem(path);
  EXPECT_EQ(dem->width(), 5);
  EXPECT_EQ(dem->height(), 4);
  EXPECT_DOUBLE_EQ(dem->spacing_x(), 30);
  EXPECT_DOUBLE_EQ(dem->spacing_y(), 30);
  ASSERT_TRUE(dem->nodata());
  EXPECT_EQ(*dem->nodata(), -9999.f);
  std::vector<float> got(20);
  dem->read(0, 0, 5, 4, got.data());
  EXPECT_EQ(got, v);
  const terrain::DemSummary s = terrain::scan_dem(*dem);
  EXPECT_EQ(s.nodata_count, 1u);
  EXPECT_EQ(s.fill, -100.f);  // negative heights (bathymetry) are kept
  const std::string not_raster = temp_dir("gdal") + "/x.txt";
  write_bytes(not_raster, "hello", 5);
  EXPECT_NE(error_of([&] { terrain::open_dem(not_raster); }).find("not a raster GDAL can read"),
            std::string::npos);
}

// int16 and uint16 rasters, and geographic coordinates: the Jacksboro DEM's own grid (3 arc
// seconds at 36.59° N) is about 74 m east-west and 92.6 m north-south (its README).
TEST(DemInput, GdalIntegerTypesAndDegrees) {
  GDALAllRegister();
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  for (GDALDataType type : {GDT_Int16, GDT_UInt16}) {
    const std::string path = temp_dir(GDALGetDataTypeName(type)) + "/dem.tif";
    GDALDatasetH ds = GDALCreate(driver, path.c_str(), 4, 3, 1, type, nullptr);
    ASSERT_NE(ds, nullptr);
    double gt[6] = {-84.41375, 1.0 / 1200, 0, 36.73292, 0, -1.0 / 1200};
    GDALSetGeoTransform(ds, gt);
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    ASSERT_EQ(OSRImportFromEPSG(srs, 4326), OGRERR_NONE);
    char* wkt = nullptr;
    OSRExportToWkt(srs, &wkt);
    GDALSetProjection(ds, wkt);
    CPLFree(wkt);
    OSRDestroySpatialReference(srs);
    std::vector<float> v(12);
    for (int k = 0; k < 12; ++k) v[k] = (type == GDT_Int16 ? -600.f : 0.f) + 1000.f * k;
    GDALRasterBandH band = GDALGetRasterBand(ds, 1);
    ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, 4, 3, v.data(), 4, 3, GDT_Float32, 0, 0), CE_None);
    GDALClose(ds);
    const auto dem = terrain::open_dem(path);
    std::vector<float> got(12);
    dem->read(0, 0, 4, 3, got.data());
    EXPECT_EQ(got, v) << GDALGetDataTypeName(type);
    EXPECT_NEAR(dem->spacing_x(), 74.4, 0.5);
    EXPECT_NEAR(dem->spacing_y(), 92.6, 0.5);
  }
}

TEST(DemInput, GeneratorSizesAndWindows) {
  EXPECT_NE(error_of([] { terrain::generate_fbm(1000, 1); }).find("2^k + 1"), std::string::npos);
  EXPECT_NE(error_of([] { terrain::generate_fbm(32769, 1); }).find("2^k + 1"), std::string::npos);
  const auto g = terrain::generate_fbm(513, 9);
  // A window equals the same samples read as part of a larger window: tiles are independent.
  std::vector<float> whole(513 * 40), part(7 * 5);
  g->read(0, 100, 513, 40, whole.data());
  g->read(300, 117, 7, 5, part.data());
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_EQ(part[y * 7 + x], whole[(17 + y) * 513 + 300 + x]);
  float a, b;
  terrain::generate_fbm(513, 9)->read(5, 5, 1, 1, &a);
  terrain::generate_fbm(513, 10)->read(5, 5, 1, 1, &b);
  EXPECT_NE(a, b);  // the seed matters
}

}  // namespace
