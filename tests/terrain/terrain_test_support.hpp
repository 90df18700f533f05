// What the terrain tests share: terrains with known features, and an evaluator of a built tile
// that knows nothing of how it was built (it reads the file's fans and rasterises them).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "terrain/build.hpp"
#include "terrain/dem.hpp"
#include "terrain/tile_format.hpp"

namespace terrain_test {

std::string jacksboro_path();
// A fresh directory under the test's temporary directory.
std::string temp_dir(const std::string& name);
std::vector<unsigned char> file_bytes(const std::string& path);
void write_bytes(const std::string& path, const void* data, size_t bytes);

// hdrterrain (HDRTERRAIN_PATH) run with `args` (a shell command line's words), its exit code
// (-1 if it did not exit) and its stdout and stderr together.
struct Result {
  int code;
  std::string output;
};
Result run(const std::string& args);

// The message of the `Error` that `f` throws, or "(no error)".
template <typename Error>
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// Generated terrains, metres, deterministic.
std::unique_ptr<terrain::DemSource> cliffs(int w, int h);    // 600 m steps along diagonals
std::unique_ptr<terrain::DemSource> spikes(int w, int h);    // flat, sparse ±900 m single samples
std::unique_ptr<terrain::DemSource> plateaus(int w, int h);  // terraced fBm
std::unique_ptr<terrain::DemSource> noise(int w, int h);     // uniform white noise ±3000 m
std::unique_ptr<terrain::DemSource> bathymetry(int w, int h);  // a trench from -5000 to +200 m

// The heights one tile of a DEM should hold: 257² samples, clamped beyond the DEM's edge (the
// padding rule), nodata replaced by `fill`, in height units (scale = metres per source unit /
// metres per height unit).
std::vector<double> expected_units(const terrain::DemSource& dem, uint32_t tile_x, uint32_t tile_y,
                                   double scale, float fill = 0);

struct LevelCheck {
  double max_error_quantised = 0;  // |mesh − quantised sample|, height units, over all 257²
  double max_error_source = 0;     // |mesh − source sample|
  uint64_t triangles = 0;
  std::vector<std::string> failures;  // G2's structural failures, first few
  std::vector<double> raster;         // the mesh's height at each sample, in steps
};

// Rasterises level `level` of tile `t` over every sample and checks the structure: indices in
// range and inside the level's blocks, every block vertex used, fans of at most 9 vertices,
// consistent orientation, full coverage by exactly 256² of area, every edge shared by two
// triangles or on the border, no vertex inside an edge (no T-vertices), packed vertices equal
// to the quantised samples.
LevelCheck check_level(const terrain::TileView& t, uint32_t level,
                       const std::vector<double>& units);

// Channel c of a --texture image at DEM cell (cx, cy) of cells_x x cells_y: docs/terrain.md's
// bilinear rule written out apart from the library's.
double image_rule(const terrain::ColourImage& image, int cells_x, int cells_y, int cx, int cy,
                  int c);

}  // namespace terrain_test
