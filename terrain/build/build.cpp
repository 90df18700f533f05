// The whole build: options checked, the DEM scanned once, tiles built on every core (each tile
// reads only its own samples, so memory stays constant whatever the DEM's size) and written in
// order through a bounded reordering window.
#include "terrain/build.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>
#include <thread>

#include "dataset_writer.hpp"
#include "mapped_file.hpp"
#include "tile_mesh.hpp"

namespace terrain {
namespace {

using detail::DatasetWriter;

struct Plan {
  detail::SampleRule rule;
  int tiles_x, tiles_y;
  uint32_t first, count;
  double spacing_x, spacing_y, antialias_spacing;
  BuildReport report;
};

Plan plan_build(const DemSource& source, const BuildOptions& o) {
  if (!(o.height_scale > 0) || !(o.height_unit > 0))
    throw std::runtime_error("the height scale and height unit must be positive");
  if (o.levels < 1 || o.levels > kMaxLevels)
    throw std::runtime_error("levels must be 1.." + std::to_string(kMaxLevels));
  if (source.width() < 2 || source.height() < 2)
    throw DemError(source.description() + ": at least 2x2 samples are needed");
  if (o.textures && o.texture.image)
    check_colour_image(*o.texture.image, source.width(), source.height());
  Plan p;
  p.rule.scale = o.height_scale / o.height_unit;
  p.rule.nodata = source.nodata();
  if (source.needs_scan() || p.rule.nodata) {
    const DemSummary s = scan_dem(source);
    p.rule.fill = s.fill;
    p.report.fill = s.fill;
  }
  p.tiles_x = (source.width() - 2) / static_cast<int>(kTileCells) + 1;
  p.tiles_y = (source.height() - 2) / static_cast<int>(kTileCells) + 1;
  const uint32_t total = static_cast<uint32_t>(p.tiles_x) * p.tiles_y;
  if (o.first_tile >= total)
    throw std::runtime_error("tile range starts at " + std::to_string(o.first_tile) +
                             " but the DEM has " + std::to_string(total) + " tiles");
  p.first = o.first_tile;
  p.count = std::min<uint64_t>(o.tile_count, total - o.first_tile);
  p.spacing_x = o.spacing_x > 0 ? o.spacing_x : source.spacing_x() > 0 ? source.spacing_x() : 1;
  p.spacing_y = o.spacing_y > 0 ? o.spacing_y : source.spacing_y() > 0 ? source.spacing_y() : 1;
  p.antialias_spacing = o.antialias ? std::min(p.spacing_x, p.spacing_y) / o.height_unit : 0;
  p.report.tiles_x = p.tiles_x;
  p.report.tiles_y = p.tiles_y;
  p.report.first_tile = p.first;
  p.report.tile_count = p.count;
  p.report.levels.assign(o.levels, {});
  return p;
}

// Builds every tile of the plan on `threads` threads and hands the bytes to `sink` in order.
template <typename Sink>
void run_tiles(const DemSource& source, const BuildOptions& o, Plan& p, Sink&& sink) {
  const unsigned threads =
      o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  const uint32_t window = 4 * threads;  // tiles built ahead of the writer, at most
  std::mutex mutex;
  std::condition_variable ready, room;
  std::map<uint32_t, std::vector<std::byte>> done;
  uint32_t next_written = 0;
  std::atomic<uint32_t> next_tile{0};
  std::exception_ptr failure;
  auto worker = [&] {
    try {
      for (;;) {
        const uint32_t k = next_tile.fetch_add(1);
        if (k >= p.count) return;
        {
          std::unique_lock lock(mutex);
          room.wait(lock, [&] { return k < next_written + window || failure; });
          if (failure) return;
        }
        const uint32_t t = p.first + k;
        const auto started = std::chrono::steady_clock::now();
        const detail::TileSamples tile =
            detail::read_tile(source, p.rule, t % p.tiles_x, t / p.tiles_x);
        const detail::Hierarchy h = detail::build_hierarchy(tile, o.levels, p.antialias_spacing);
        const detail::TileMesh mesh = detail::emit_mesh(tile, h);
        const auto meshed = std::chrono::steady_clock::now();
        std::vector<uint8_t> texture;
        if (o.textures)
          texture = dxt1_mip_chain(
              prelit_level0(source, tile.tile_x, tile.tile_y, o.height_scale, p.rule.nodata,
                            p.rule.fill, p.spacing_x, p.spacing_y, o.texture),
              o.texture);
        const auto textured = std::chrono::steady_clock::now();
        std::vector<std::byte> bytes = detail::serialize_tile(tile, mesh, texture);
        std::lock_guard lock(mutex);
        BuildReport& r = p.report;
        r.samples += kTileSamples * kTileSamples;
        r.mesh_thread_seconds +=
            std::chrono::duration<double>(meshed - started).count() +
            std::chrono::duration<double>(std::chrono::steady_clock::now() - textured).count();
        r.texture_thread_seconds += std::chrono::duration<double>(textured - meshed).count();
        r.nodata_filled += tile.nodata_filled;
        r.max_quantisation_error =
            std::max<double>(r.max_quantisation_error, tile.max_quantisation_error);
        r.max_step = std::max(r.max_step, tile.step);
        for (int i = 0; i < o.levels; ++i) {
          r.levels[i].triangles += mesh.triangles[i];
          r.levels[i].vertices += mesh.block_end[i];
          r.levels[i].max_error = std::max<double>(r.levels[i].max_error, mesh.max_error[i]);
          r.levels[i].morph_shifted += mesh.morph_shift[i] > 0;
        }
        done.emplace(k, std::move(bytes));
        ready.notify_all();
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
      ready.notify_all();
      room.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 0; i < threads; ++i) pool.emplace_back(worker);
  try {
    for (uint32_t k = 0; k < p.count; ++k) {
      std::vector<std::byte> bytes;
      {
        std::unique_lock lock(mutex);
        ready.wait(lock, [&] { return done.count(k) || failure; });
        if (failure) break;
        bytes = std::move(done.at(k));
        done.erase(k);
        ++next_written;
        room.notify_all();
      }
      sink(bytes);
    }
  } catch (...) {
    std::lock_guard lock(mutex);
    if (!failure) failure = std::current_exception();
    room.notify_all();
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

DatasetHeader header_for(const DemSource& source, const BuildOptions& o, const Plan& p) {
  DatasetHeader h = detail::make_header(
      source.width(), source.height(), p.tiles_x, p.tiles_y, o.levels, p.first, p.count,
      p.spacing_x, p.spacing_y, o.height_unit, (o.antialias ? 1u : 0u) | (o.textures ? 2u : 0u));
  if (o.textures) {
    h.sun_azimuth = static_cast<float>(o.texture.sun_azimuth);
    h.sun_elevation = static_cast<float>(o.texture.sun_elevation);
    h.texture_size = kTextureSize;
    h.texture_levels = kTextureLevels;
  }
  return h;
}

}  // namespace

BuildReport build_dataset(const DemSource& source, const BuildOptions& options,
                          const std::string& path) {
  const auto start = std::chrono::steady_clock::now();
  Plan p = plan_build(source, options);
  DatasetWriter writer(path, header_for(source, options, p));
  run_tiles(source, options, p, [&](const std::vector<std::byte>& b) { writer.append(b); });
  writer.finish();
  p.report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return p.report;
}

BuildReport build_in_memory(const DemSource& source, const BuildOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Plan p = plan_build(source, options);
  run_tiles(source, options, p, [](const std::vector<std::byte>&) {});
  p.report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return p.report;
}

void merge_datasets(const std::vector<std::string>& parts, const std::string& path) {
  if (parts.empty()) throw std::runtime_error("merge: no part files");
  std::vector<Dataset> sets;
  for (const std::string& part : parts) sets.push_back(Dataset::open(part));
  std::sort(sets.begin(), sets.end(), [](const Dataset& a, const Dataset& b) {
    return a.header().first_tile < b.header().first_tile;
  });
  const DatasetHeader& h0 = sets.front().header();
  uint32_t expected = 0;
  for (const Dataset& d : sets) {
    DatasetHeader a = d.header(), b = h0;
    for (DatasetHeader* h : {&a, &b}) {
      h->first_tile = h->tile_count = 0;
      h->file_bytes = h->table_crc32 = h->header_crc32 = 0;
    }
    if (std::memcmp(&a, &b, sizeof a) != 0)
      throw std::runtime_error("merge: " + d.path() + " is not a part of the same data set as " +
                               sets.front().path() + " (DEM, tiling, levels or spacing differ)");
    if (d.header().first_tile != expected)
      throw std::runtime_error("merge: tiles " + std::to_string(expected) + ".." +
                               std::to_string(d.header().first_tile) + " are " +
                               (d.header().first_tile > expected ? "missing" : "in two parts") +
                               " (at " + d.path() + ")");
    expected += d.header().tile_count;
  }
  const uint32_t total = h0.tiles_x * h0.tiles_y;
  if (expected != total)
    throw std::runtime_error("merge: the parts hold tiles 0.." + std::to_string(expected) + " of " +
                             std::to_string(total));
  DatasetHeader h = h0;
  h.first_tile = 0;
  h.tile_count = total;
  DatasetWriter writer(path, h);
  for (const Dataset& d : sets)
    for (uint32_t i = 0; i < d.header().tile_count; ++i) {
      d.tile(i);  // checks the tile's checksum and sections before it is copied
      writer.append(d.tile_bytes(i));
    }
  writer.finish();
}

}  // namespace terrain
