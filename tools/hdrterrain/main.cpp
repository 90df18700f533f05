// hdrterrain: the terrain pre-processor's and renderer's command (build, merge, info, bench,
// render, render-bench).
#include <malloc.h>
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "command_line.hpp"
#include "render_bench.hpp"
#include "render_command.hpp"
#include "terrain/build.hpp"
#include "terrain/dem.hpp"
#include "terrain/tile_format.hpp"
#include "texture_image.hpp"

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DemArgs {
  std::string path;
  int generate = 0;
  uint32_t seed = 1;
  std::string raw_size, raw_type = "int16", spacing;
  double nodata = NAN;
  bool has_nodata = false;
  std::string texture, texture_lighting = "off";
};

void add_dem_options(CLI::App& c, DemArgs& a, terrain::BuildOptions& o) {
  c.add_option("--generate", a.generate, "generate a seeded fBm DEM of SIZE x SIZE (2^k+1)");
  c.add_option("--seed", a.seed, "the generator's seed")->capture_default_str();
  c.add_option("--raw-size", a.raw_size, "read DEM as headerless little-endian samples, WxH");
  c.add_option("--raw-type", a.raw_type, "int16 or float32 (with --raw-size)")
      ->check(CLI::IsMember({"int16", "float32"}))
      ->capture_default_str();
  c.add_option("--nodata", a.nodata, "the sample value that means no data");
  c.add_option("--height-scale", o.height_scale, "metres per DEM unit")->capture_default_str();
  c.add_option("--height-unit", o.height_unit, "metres per height unit (the unit of e_i)")
      ->capture_default_str();
  c.add_option("--spacing", a.spacing,
               "sample spacing in metres, X or X,Y (default: the file's, else 1)");
  c.add_option("--levels", o.levels, "levels M_0..M_{n-1}, e_i = 2^i - 1")
      ->check(CLI::Range(1, terrain::kMaxLevels))
      ->capture_default_str();
  c.add_flag("--antialias", o.antialias, "the paper's spacing rule: no refinement below e_i");
  c.add_option("--threads", o.threads, "threads over tiles (0: every core)")->capture_default_str();
  c.add_flag(
      "--no-texture", [&o](int64_t) { o.textures = false; }, "no pre-lit textures");
  c.add_option("--sun-azimuth", o.texture.sun_azimuth, "degrees clockwise from north")
      ->check(CLI::Range(0.0, 360.0))
      ->capture_default_str();
  c.add_option("--sun-elevation", o.texture.sun_elevation, "degrees above the horizon")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  c.add_option("--texture", a.texture,
               "colour image draped over the whole DEM instead of the computed colours");
  c.add_option("--texture-lighting", a.texture_lighting,
               "light the --texture image by the sun and the DEM's normals")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  c.add_flag("--cluster-fit", o.texture.cluster_fit,
             "libsquish's cluster fit (slower, better DXT1)");
}

std::shared_ptr<terrain::DemSource> open_source(const DemArgs& a, terrain::BuildOptions& o,
                                                bool has_nodata) {
  std::shared_ptr<terrain::DemSource> s;
  if (a.generate != 0) {
    if (!a.path.empty()) throw UsageError("give a DEM file or --generate, not both");
    s = terrain::generate_fbm(a.generate, a.seed);
  } else if (a.path.empty()) {
    throw UsageError("no DEM: give a file or --generate SIZE");
  } else if (!a.raw_size.empty()) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(a.raw_size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x')
      throw UsageError("--raw-size " + a.raw_size + ": expected WxH, e.g. 4097x4097");
    s = terrain::open_raw(
        a.path, w, h, a.raw_type == "int16" ? terrain::RawType::int16 : terrain::RawType::float32);
  } else {
    s = terrain::open_dem(a.path);
  }
  if (has_nodata) s = terrain::with_nodata(s, static_cast<float>(a.nodata));
  if (!a.spacing.empty()) {
    double sx = 0, sy = 0;
    char comma = 0, extra = 0;
    const int n = std::sscanf(a.spacing.c_str(), "%lf%c%lf%c", &sx, &comma, &sy, &extra);
    if (n == 1)
      sy = sx;
    else if (n != 3 || comma != ',')
      throw UsageError("--spacing " + a.spacing + ": expected X or X,Y");
    if (!(sx > 0) || !(sy > 0)) throw UsageError("--spacing must be positive");
    o.spacing_x = sx;
    o.spacing_y = sy;
  }
  return s;
}

void print_report(const terrain::BuildReport& r, const terrain::DemSource& s) {
  std::printf("%s: %d x %d tiles, built %u from tile %u\n", s.description().c_str(), r.tiles_x,
              r.tiles_y, r.tile_count, r.first_tile);
  if (r.nodata_filled)
    std::printf("nodata: %llu samples filled with %g (the lowest valid sample)\n",
                static_cast<unsigned long long>(r.nodata_filled), r.fill);
  std::printf("quantisation: largest step %u units, largest error %.3g units\n", r.max_step,
              r.max_quantisation_error);
  std::printf("level  e_i  triangles  vertices  max_error  morph_shifted_tiles\n");
  for (size_t i = 0; i < r.levels.size(); ++i)
    std::printf("%5zu %4d %10llu %9llu %10.3f %6u\n", i, (1 << i) - 1,
                static_cast<unsigned long long>(r.levels[i].triangles),
                static_cast<unsigned long long>(r.levels[i].vertices), r.levels[i].max_error,
                r.levels[i].morph_shifted);
  std::printf("%.3f s, %.2f M tile samples/s; thread seconds: mesh %.3f, textures %.3f\n",
              r.seconds, r.samples / r.seconds / 1e6, r.mesh_thread_seconds,
              r.texture_thread_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  // A tile's buffers are a few MB; glibc would map and unmap each, and on a VM the page faults
  // of fresh mappings cost more than building the tile. Freed memory is kept for the next tile.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  CLI::App app{"hdrterrain: terrain pre-processing after Schneider & Westermann 2006"};
  app.require_subcommand(1);

  DemArgs dem;
  terrain::BuildOptions options;
  std::string out_dir, tiles;
  CLI::App* build = app.add_subcommand("build", "build a tile data set from a DEM");
  build->add_option("DEM", dem.path, "PGM, raster GDAL reads, or raw samples (--raw-size)");
  build->add_option("-o,--output", out_dir, "output directory")->required();
  build->add_option("--tiles", tiles, "build only row-major tiles A..B-1 (A:B) into a part file");
  add_dem_options(*build, dem, options);

  std::vector<std::string> parts;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("merge", "join part files of one data set");
  merge->add_option("PARTS", parts, "part files (terrain.tiles-A-B.hdrt)")->required();
  merge->add_option("-o,--output", merge_out, "output directory")->required();

  std::string info_path;
  CLI::App* info = app.add_subcommand("info", "validate a data set and print its levels");
  info->add_option("FILE", info_path, "a .hdrt file")->required();

  int bench_size = 4097;
  uint32_t bench_seed = 1;
  int bench_threads = 0;
  CLI::App* bench = app.add_subcommand("bench", "time the mesh hierarchy of a generated DEM");
  bench->add_option("--size", bench_size, "the DEM's size (2^k+1)")->capture_default_str();
  bench->add_option("--seed", bench_seed, "the generator's seed")->capture_default_str();
  bench->add_option("--threads", bench_threads, "threads over tiles (0: every core)")
      ->capture_default_str();

  hdrterrain::RenderArgs render_args;
  CLI::App* render = hdrterrain::add_render_command(app, render_args);
  hdrterrain::RenderBenchArgs render_bench_args;
  CLI::App* render_bench = hdrterrain::add_render_bench_command(app, render_bench_args);

  if (const auto exit_code = hdrtm::parse_command_line(app, argc, argv, "hdrterrain"))
    return *exit_code;
  try {
    if (build->parsed()) {
      dem.has_nodata = build->count("--nodata") > 0;
      if (!tiles.empty()) {
        unsigned a = 0, b = 0;
        char colon = 0, extra = 0;
        if (std::sscanf(tiles.c_str(), "%u%c%u%c", &a, &colon, &b, &extra) != 3 || colon != ':' ||
            b <= a)
          throw UsageError("--tiles " + tiles + ": expected A:B with A < B");
        options.first_tile = a;
        options.tile_count = b - a;
      }
      if (!dem.texture.empty() && !options.textures)
        throw UsageError("--texture and --no-texture together");
      if (build->count("--texture-lighting") && dem.texture.empty())
        throw UsageError("--texture-lighting without --texture");
      const auto source = open_source(dem, options, dem.has_nodata);
      if (!dem.texture.empty()) {
        options.texture.image =
            std::make_shared<terrain::ColourImage>(hdrterrain::read_colour_image(dem.texture));
        options.texture.image_lighting = dem.texture_lighting == "on";
      }
      std::filesystem::create_directories(out_dir);
      const std::string name =
          tiles.empty() ? "terrain.hdrt"
                        : "terrain.tiles-" + std::to_string(options.first_tile) + "-" +
                              std::to_string(options.first_tile + options.tile_count) + ".hdrt";
      const std::string path = (std::filesystem::path(out_dir) / name).string();
      const terrain::BuildReport r = terrain::build_dataset(*source, options, path);
      print_report(r, *source);
      std::printf("wrote %s\n", path.c_str());
      return 0;
    }
    if (merge->parsed()) {
      std::filesystem::create_directories(merge_out);
      const std::string path = (std::filesystem::path(merge_out) / "terrain.hdrt").string();
      terrain::merge_datasets(parts, path);
      std::printf("wrote %s\n", path.c_str());
      return 0;
    }
    if (info->parsed()) {
      const terrain::Dataset d = terrain::Dataset::open(info_path);
      const terrain::DatasetHeader& h = d.header();
      std::printf("%s: format %u, DEM %u x %u, %u x %u tiles (this file: %u from %u), %u levels\n",
                  info_path.c_str(), h.version, h.dem_width, h.dem_height, h.tiles_x, h.tiles_y,
                  h.tile_count, h.first_tile, h.levels);
      std::printf("spacing %g x %g m, height unit %g m%s\n", h.spacing_x, h.spacing_y,
                  h.height_unit, h.flags & 1 ? ", antialias spacing rule" : "");
      if (h.flags & 2)
        std::printf("textures: %u² DXT1, %u mip levels, sun at azimuth %g, elevation %g\n",
                    h.texture_size, h.texture_levels, h.sun_azimuth, h.sun_elevation);
      std::vector<unsigned long long> tris(h.levels), verts(h.levels);
      std::vector<double> err(h.levels);
      for (uint32_t i = 0; i < h.tile_count; ++i) {
        const terrain::TileView t = d.tile(i);
        for (uint32_t l = 0; l < h.levels; ++l) {
          tris[l] += t.levels[l].triangle_count;
          verts[l] += t.levels[l].block_end;
          err[l] = std::max<double>(err[l], t.levels[l].max_error);
        }
      }
      std::printf("every tile's checksum and sections valid\n");
      std::printf("level  e_i  triangles  vertices  max_error\n");
      for (uint32_t l = 0; l < h.levels; ++l)
        std::printf("%5u %4d %10llu %9llu %10.3f\n", l, (1 << l) - 1, tris[l], verts[l], err[l]);
      return 0;
    }
    if (render->parsed()) return hdrterrain::run_render(render_args);
    if (render_bench->parsed()) return hdrterrain::run_render_bench(render_bench_args);
    if (bench->parsed()) {
      // The DEM is generated into memory first, so the figure is the mesh hierarchy's alone.
      const auto t0 = std::chrono::steady_clock::now();
      const auto gen = terrain::generate_fbm(bench_size, bench_seed);
      std::vector<float> samples(static_cast<size_t>(bench_size) * bench_size);
      {
        const int threads =
            bench_threads > 0 ? bench_threads : std::max(1u, std::thread::hardware_concurrency());
        std::vector<std::thread> pool;
        for (int k = 0; k < threads; ++k)
          pool.emplace_back([&, k] {
            for (int y = k * 64; y < bench_size; y += threads * 64) {
              const int rows = std::min(64, bench_size - y);
              gen->read(0, y, bench_size, rows, &samples[static_cast<size_t>(y) * bench_size]);
            }
          });
        for (auto& t : pool) t.join();
      }
      const double gen_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto mem = terrain::memory_dem(bench_size, bench_size, std::move(samples));
      terrain::BuildOptions o;
      o.threads = bench_threads;
      o.textures = false;
      const terrain::BuildReport r = terrain::build_in_memory(*mem, o);
      o.textures = true;
      const terrain::BuildReport rt = terrain::build_in_memory(*mem, o);
      const double dem_samples = static_cast<double>(bench_size) * bench_size;
      std::printf("generated fBm %dx%d seed %u in %.3f s\n", bench_size, bench_size, bench_seed,
                  gen_s);
      std::printf("mesh hierarchy: %u tiles, %d levels, %.3f s on %d threads\n", r.tile_count,
                  o.levels, r.seconds,
                  bench_threads > 0 ? bench_threads
                                    : static_cast<int>(std::thread::hardware_concurrency()));
      std::printf("%.2f M samples/s (DEM samples; %.2f M tile samples/s with the overlap)\n",
                  dem_samples / r.seconds / 1e6, r.samples / r.seconds / 1e6);
      std::printf(
          "with textures: %.3f s, %.2f M samples/s; thread seconds: mesh %.3f, "
          "textures %.3f (textures alone %.2f M samples/s per thread)\n",
          rt.seconds, dem_samples / rt.seconds / 1e6, rt.mesh_thread_seconds,
          rt.texture_thread_seconds, dem_samples / rt.texture_thread_seconds / 1e6);
      return 0;
    }
  } catch (const UsageError& e) {
    return hdrtm::usage_error("hdrterrain", e.what());
  } catch (const std::invalid_argument& e) {  // render's checks across options
    return hdrtm::usage_error("hdrterrain", e.what());
  } catch (const std::exception& e) {
    std::cerr << "hdrterrain: error: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
