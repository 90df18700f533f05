// Writes a data set file as a stream: header and tile table reserved, tiles appended in order,
// then the table and header filled in. A whole build, a range and a merge all write through it,
// so equal tiles give equal bytes.
#pragma once

#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "terrain/tile_format.hpp"

namespace terrain::detail {

class DatasetWriter {
 public:
  // `header`'s offsets, sizes and checksums are filled in by finish(). Writes to path + ".tmp".
  DatasetWriter(const std::string& path, const DatasetHeader& header);
  DatasetWriter(const DatasetWriter&) = delete;
  ~DatasetWriter();  // without finish(): removes the temporary file
  void append(std::span<const std::byte> tile);
  // Writes the table and header and renames the file into place.
  void finish();

 private:
  void write(const void* data, size_t bytes);
  std::string path_, temporary_;
  std::FILE* file_ = nullptr;
  DatasetHeader header_;
  std::vector<TileTableEntry> table_;
  uint64_t offset_ = 0;
};

DatasetHeader make_header(uint32_t dem_width, uint32_t dem_height, uint32_t tiles_x,
                          uint32_t tiles_y, uint32_t levels, uint32_t first_tile,
                          uint32_t tile_count, double spacing_x, double spacing_y,
                          double height_unit, uint32_t flags);

}  // namespace terrain::detail
