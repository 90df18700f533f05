// hdrterrain render: the terrain renderer's command (docs/terrain.md "hdrterrain render").
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace hdrterrain {

struct RenderArgs {
  std::string data;
  int width = 1024, height = 768;
  double tau = 1.0;
  std::string path = "flyover", mode = "nested", csv, png, sheet, crack_png;
  int frames = 600, start_frame = 0, measure_every = 1, crack_every = 0, sheet_every = 60;
  bool no_geomorph = false, no_stitch = false, window = false;
  bool frames_given = false;           // --frames on the command line (interactive: a cap)
  double speed = 0.05, flight_dt = 0;  // --path interactive
  // Where the tiles live: "resident" (all uploaded at the start) or "paged" (the memory
  // manager); empty: paged when a paging option is given, resident otherwise.
  std::string store;
  double pool_mb = 0, upload_cap_kb = 0;  // 0: not given (64 MB, 1024 KB when paged)
  int texture_layers = 0;                 // 0: not given (256)
  bool no_prefetch = false;
  std::string lighting = "sky";
  double sun_radiance = 5000, sky_radiance = 8000;  // --lighting flat
  double sun_azimuth = NAN, sun_elevation = NAN;    // NaN: the data set's texture's sun
  double turbidity = 3;
  double altitude = 0;  // metres above sea level of the data set's height zero
};

CLI::App* add_render_command(CLI::App& app, RenderArgs& args);
// Throws std::invalid_argument for a bad command line (exit 2), anything else for failures.
int run_render(const RenderArgs& args);

}  // namespace hdrterrain
