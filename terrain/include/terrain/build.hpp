// hdrterrain build as a library call: a DEM in, a tile data set file out.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "terrain/dem.hpp"
#include "terrain/texture.hpp"

namespace terrain {

struct BuildOptions {
  double height_scale = 1.0;            // metres per source unit
  double height_unit = 1.0;             // metres per height unit (the unit of e_i = 2^i - 1)
  double spacing_x = 0, spacing_y = 0;  // metres; 0 takes the source's, else 1
  int levels = 9;                       // M_0 .. M_{levels-1}
  bool antialias = false;               // the paper's spacing rule: no refinement below spacing e_i
  bool textures = true;                 // the pre-lit DXT1 texture of every tile
  TextureOptions texture;
  int threads = 0;                                   // 0: every core
  uint32_t first_tile = 0, tile_count = UINT32_MAX;  // a range of row-major tiles
};

struct LevelTotals {
  uint64_t triangles = 0, vertices = 0;
  double max_error = 0;        // the builder's bound, height units
  uint32_t morph_shifted = 0;  // tiles whose offsets to this level needed a coarser unit
};

struct BuildReport {
  int tiles_x = 0, tiles_y = 0;
  uint32_t first_tile = 0, tile_count = 0;
  uint64_t samples = 0;  // tile samples meshed (257² per tile)
  uint64_t nodata_filled = 0;
  float fill = 0;
  double max_quantisation_error = 0;  // height units
  uint32_t max_step = 1;              // largest per-tile quantisation step
  std::vector<LevelTotals> levels;
  double seconds = 0;
  double mesh_thread_seconds = 0, texture_thread_seconds = 0;  // summed over threads
};

// Builds tiles [first_tile, first_tile + tile_count) of `source` into `path` (written atomically).
// Throws DemError for bad input and std::runtime_error for bad options or I/O failures.
BuildReport build_dataset(const DemSource& source, const BuildOptions& options,
                          const std::string& path);

// Every tile in memory and thrown away, for the benchmark: the same work as build_dataset less
// the file.
BuildReport build_in_memory(const DemSource& source, const BuildOptions& options);

// Joins part files (each a range of one data set's tiles) into one, byte for byte the file a
// single build writes.
void merge_datasets(const std::vector<std::string>& parts, const std::string& path);

}  // namespace terrain
