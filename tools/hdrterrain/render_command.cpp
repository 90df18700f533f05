#include "render_command.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "flight_window.hpp"
#include "frame_selection.hpp"
#include "gl_context.hpp"
#include "render/camera_path.hpp"
#include "render/mesh_set.hpp"
#include "render/offscreen_target.hpp"
#include "render/paged_tile_store.hpp"
#include "render/renderer.hpp"
#include "render/selection.hpp"
#include "render/stitching.hpp"
#include "render/surface_error.hpp"
#include "render/tile_store.hpp"
#include "terrain/sky.hpp"
#include "tonemap/io.hpp"

namespace hdrterrain {

using namespace terrain::render;

CLI::App* add_render_command(CLI::App& app, RenderArgs& a) {
  CLI::App* c = app.add_subcommand("render", "render a data set along a camera path");
  c->add_option("DATA", a.data, "a .hdrt file, or a directory holding terrain.hdrt")->required();
  c->add_option("--width", a.width, "pixels")->check(CLI::Range(16, 8192))->capture_default_str();
  c->add_option("--height", a.height, "pixels")->check(CLI::Range(16, 8192))->capture_default_str();
  c->add_option("--tau", a.tau, "the screen-space error bound, pixels")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  c->add_option("--path", a.path,
                "camera path: flyover, grazing, zoom, yaw or sunward; interactive: keys and "
                "mouse fly (with --window)")
      ->check(CLI::IsMember({"flyover", "grazing", "zoom", "yaw", "sunward", "interactive"}))
      ->capture_default_str();
  c->add_option("--frames", a.frames, "frames, 1/60 s apart (interactive: until Esc, or N)")
      ->check(CLI::Range(1, 1000000))
      ->each([&a](const std::string&) { a.frames_given = true; })
      ->capture_default_str();
  c->add_option("--speed", a.speed, "interactive flight's speed, extents a second")
      ->check(CLI::Range(1e-5, 10.0))
      ->capture_default_str();
  c->add_option("--flight-dt", a.flight_dt,
                "interactive flight's seconds a frame (0: the wall clock's)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("--start-frame", a.start_frame, "the path's first frame")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--mode", a.mode,
                "nested (the paper's), grid (uniform grids, the same rule), full (brute force)")
      ->check(CLI::IsMember({"nested", "grid", "full"}))
      ->capture_default_str();
  c->add_option("--csv", a.csv, "per-frame statistics (docs/terrain.md lists the columns)");
  c->add_option("--measure-every", a.measure_every,
                "measure the screen-space error and popping on every Nth frame (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--crack-every", a.crack_every, "count crack pixels on every Nth frame (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--crack-png", a.crack_png,
                "write the last crack check's picture (terrain over magenta, cracks marked)");
  c->add_option("--png", a.png, "write the last frame's picture (what the buffer holds)");
  c->add_option("--sheet", a.sheet, "write a contact sheet of every --sheet-every'th frame");
  c->add_option("--sheet-every", a.sheet_every, "frames between the sheet's pictures")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_flag("--window", a.window, "draw into a GLX window (DISPLAY) instead of OSMesa");
  c->add_flag("--no-geomorph", a.no_geomorph, "every vertex at its tile's level (pops)");
  c->add_flag("--no-stitch", a.no_stitch, "leave out the stitch triangles (cracks)");
  c->add_option("--lighting", a.lighting,
                "sky (Preetham's sky and sun, cd/m2) or flat (--sun-radiance, --sky-radiance)")
      ->check(CLI::IsMember({"sky", "flat"}))
      ->capture_default_str();
  c->add_option("--sun-azimuth", a.sun_azimuth,
                "the sun, degrees clockwise from north (default: the texture's)")
      ->check(CLI::Range(0.0, 360.0));
  c->add_option("--sun-elevation", a.sun_elevation,
                "the sun, degrees above the horizon (default: the texture's)")
      ->check(CLI::Range(0.0, 90.0));
  c->add_option("--turbidity", a.turbidity, "the sky's haze, Preetham's T")
      ->check(CLI::Range(1.7, 10.0))
      ->capture_default_str();
  c->add_option("--altitude", a.altitude,
                "metres above sea level of the data set's height zero (aerial perspective's air)")
      ->check(CLI::Range(-1.0e4, 1.0e5))
      ->capture_default_str();
  c->add_option("--sun-radiance", a.sun_radiance, "flat: radiance of a sunlit texel of 1.0")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--sky-radiance", a.sky_radiance, "flat: the background's radiance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--store", a.store,
                "resident (every tile uploaded at the start) or paged (the memory manager); "
                "default: paged when --pool, --upload-cap or --texture-layers is given")
      ->check(CLI::IsMember({"resident", "paged"}));
  c->add_option("--pool", a.pool_mb, "paged: the vertex and index pool, MB (default 64)")
      ->check(CLI::Range(0.03125, 65536.0));
  c->add_option("--upload-cap", a.upload_cap_kb,
                "paged: bytes uploaded a frame, vertices, indices and textures, KB (default 1024)")
      ->check(CLI::Range(1.0, 4194304.0));
  c->add_option("--texture-layers", a.texture_layers,
                "paged: tile textures cached on the GPU (default 256)")
      ->check(CLI::Range(1, 65536));
  c->add_flag("--no-prefetch", a.no_prefetch, "paged: no prefetch along the camera's path");
  return c;
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// A private RGBA8 + depth framebuffer for the crack check, so that the program's own frames
// (and the shim's view of them) are untouched.
std::string dataset_path(const std::string& data) {
  namespace fs = std::filesystem;
  return fs::is_directory(data) ? (fs::path(data) / "terrain.hdrt").string() : data;
}

// Towards the sun at an azimuth (clockwise from north) and elevation in degrees: x east, y
// north, z up, as the pre-processor's texture takes them.
glm::dvec3 sun_direction(double azimuth_deg, double elevation_deg) {
  const double az = glm::radians(azimuth_deg), el = glm::radians(elevation_deg);
  return {std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
}

// The image in the program's buffer, top row first.
tonemap::Image8 picture(const std::vector<uint8_t>& rgba, int w, int h) {
  tonemap::Image8 out(w, h, 3, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = rgba[(size_t(h - 1 - y) * w + x) * 4 + c];
    }
  }
  return out;
}

// The paged store's run in one line: what docs/terrain_runtime.md's table lists.
struct StoreTotals {
  uint64_t upload = 0, largest_upload = 0, evictions = 0, texture_evictions = 0, high_water = 0;
  uint64_t missing_frames = 0, hits = 0, misses = 0, texture_hits = 0, texture_misses = 0;
  uint64_t fallback_frames = 0;
  long long last_missing = -1;
  void add(int frame, const StoreCounters& c, uint32_t missing) {
    upload += c.upload_bytes;
    largest_upload = std::max(largest_upload, c.upload_bytes);
    evictions += c.evictions;
    texture_evictions += c.texture_evictions;
    high_water = std::max(high_water, c.high_water);
    hits += c.prefetch_hits;
    misses += c.prefetch_misses;
    texture_hits += c.texture_hits;
    texture_misses += c.texture_misses;
    fallback_frames += c.texture_fallbacks > 0;
    if (missing > 0) ++missing_frames, last_missing = frame;
  }
  void print(double pool_mb, double cap_kb) const {
    std::printf(
        "paged store, pool %g MB, upload cap %g KB: %llu frames with missing levels (the last "
        "%lld), %llu + %llu texture evictions, %.2f MB uploaded (at most %llu bytes a frame), "
        "pool high water %llu bytes, prefetch hits %llu, misses %llu; texture hits %llu, misses "
        "%llu, %llu frames with fallback textures\n",
        pool_mb > 0 ? pool_mb : 64.0, cap_kb > 0 ? cap_kb : 1024.0,
        (unsigned long long)missing_frames, last_missing, (unsigned long long)evictions,
        (unsigned long long)texture_evictions, double(upload) / (1 << 20),
        (unsigned long long)largest_upload, (unsigned long long)high_water,
        (unsigned long long)hits, (unsigned long long)misses, (unsigned long long)texture_hits,
        (unsigned long long)texture_misses, (unsigned long long)fallback_frames);
  }
};

}  // namespace

int run_render(const RenderArgs& a) {
  const terrain::Dataset dataset = terrain::Dataset::open(dataset_path(a.data));
  const MeshSet meshes(dataset, a.mode == "nested" ? Hierarchy::nested : Hierarchy::grid);
  const bool interactive = a.path == "interactive";
  if (interactive && !a.window) throw std::invalid_argument("--path interactive needs --window");
  if (interactive && !a.sheet.empty() && !a.frames_given) {
    throw std::invalid_argument("--sheet with --path interactive needs --frames");
  }
  const PathKind kind = interactive ? PathKind::flyover : *path_named(a.path);
  const bool paging_options = a.pool_mb > 0 || a.upload_cap_kb > 0 || a.texture_layers > 0;
  const bool paged = a.store.empty() ? paging_options : a.store == "paged";
  if (!paged && paging_options) {
    throw std::invalid_argument("--pool, --upload-cap and --texture-layers need --store paged");
  }
  if (paged && a.mode != "nested") {
    throw std::invalid_argument("--store paged pages the data set's own (nested) meshes; --mode " +
                                a.mode + " builds its meshes in memory");
  }

  std::unique_ptr<OsMesaWindow> headless;
  std::unique_ptr<GlxWindow> glx;
  if (a.window) {
    glx = std::make_unique<GlxWindow>(a.width, a.height);
  } else {
    headless = std::make_unique<OsMesaWindow>(a.width, a.height);
  }
  GladGLContext gl{};
  if (!gladLoadGLContext(&gl, a.window ? glx_proc : osmesa_proc)) {
    throw std::runtime_error("cannot load OpenGL");
  }
  // The frame's size: the options', or an interactive window's as the user resized it.
  int width = a.width, height = a.height;
  // What the program's buffer holds after a frame: OSMesa's memory, or the window read back.
  std::vector<uint8_t> window_pixels;
  auto frame_pixels = [&]() -> std::vector<uint8_t> {
    std::vector<uint8_t> out(size_t(width) * height * 4);
    gl.ReadBuffer(GL_BACK);
    gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
    return out;
  };
  auto shown = [&]() -> const std::vector<uint8_t>& {
    return headless ? headless->pixels : window_pixels;
  };
  // The frame is linear radiance, sky or flat: the shim (HDRSHIM_INPUT=auto) reads the
  // sRGB-encode flag as saying so, where it would take a frame without it for 8-bit display
  // values (an sRGB-capable window then encodes them; OSMesa's buffer does not).
  gl.Enable(GL_FRAMEBUFFER_SRGB);
  std::unique_ptr<FlightWindow> flight;
  if (interactive) {  // from the flyover's camera at the start frame
    const Camera start =
        camera_on_path(kind, meshes, a.start_frame * kFrameSeconds, a.width, a.height);
    flight = std::make_unique<FlightWindow>(glx->display, glx->window,
                                            Flight(meshes, start, a.speed), a.flight_dt);
    print_flight_controls();
  }
  std::unique_ptr<TileStore> store_owner;
  if (paged) {
    PagedStoreOptions o;
    if (a.pool_mb > 0) o.pool_bytes = uint64_t(a.pool_mb * (1 << 20));
    if (a.upload_cap_kb > 0) o.upload_cap = uint64_t(a.upload_cap_kb * 1024);
    if (a.texture_layers > 0) o.texture_layers = uint32_t(a.texture_layers);
    o.tau = a.tau;
    o.prefetch = !a.no_prefetch;
    store_owner = std::make_unique<PagedTileStore>(gl, dataset, meshes, o);
  } else {
    store_owner = std::make_unique<ResidentTileStore>(gl, meshes);
  }
  TileStore& store = *store_owner;
  Renderer renderer(gl, meshes, store);
  std::unique_ptr<OffscreenTarget> crack_target;  // the crack check's frames, key-coloured
  if (a.crack_every > 0)
    crack_target = std::make_unique<OffscreenTarget>(gl, a.width, a.height, GL_RGBA8);

  std::ofstream csv;
  if (!a.csv.empty()) {
    csv.open(a.csv);
    if (!csv) throw std::runtime_error(a.csv + ": cannot open for writing");
    csv << "frame,time_s,tiles";
    for (uint32_t l = 0; l < meshes.levels(); ++l) csv << ",tiles_L" << l;
    csv << ",triangles,stitch_triangles,resident_vertices,upload_bytes,pool_used_bytes,"
           "pool_free_bytes,largest_free_bytes,pool_high_water_bytes,evictions,"
           "texture_evictions,prefetch_hits,prefetch_misses,texture_hits,texture_misses,"
           "texture_fallbacks,"
           "missing_levels,sse_max_px,sse_p99_px,sse_mean_px,sse_bound_px,pop_px,crack_pixels,"
           "cpu_select_ms,cpu_stitch_ms,cpu_paging_ms,cpu_measure_ms,draw_ms\n";
  }
  const int sheet_columns = 4;
  const int sheet_count = (a.frames + a.sheet_every - 1) / a.sheet_every;
  tonemap::Image8 sheet;
  if (!a.sheet.empty()) {
    sheet = tonemap::Image8(sheet_columns * a.width,
                            ((sheet_count + sheet_columns - 1) / sheet_columns) * a.height, 3, 0);
  }

  // The texture's sun (the data set's header; the build's defaults without textures), and the
  // sky's: that one unless given.
  const terrain::DatasetHeader& header = dataset.header();
  const bool textured = header.texture_size > 0;
  const double texture_azimuth = textured ? header.sun_azimuth : 315;
  const double texture_elevation = textured ? header.sun_elevation : 45;
  const double sun_azimuth = std::isnan(a.sun_azimuth) ? texture_azimuth : a.sun_azimuth;
  const double sun_elevation = std::isnan(a.sun_elevation) ? texture_elevation : a.sun_elevation;
  terrain::SkyParams sky_params;
  sky_params.turbidity = a.turbidity;
  sky_params.altitude = a.altitude;
  sky_params.sun_direction = sun_direction(sun_azimuth, sun_elevation);
  const terrain::Sky sky(sky_params);
  Lighting lighting;
  lighting.sun_radiance = glm::vec3(float(a.sun_radiance));
  lighting.background = glm::vec3(float(a.sky_radiance));
  lighting.texture_sun = sun_direction(texture_azimuth, texture_elevation);
  if (a.lighting == "sky") lighting.sky = &sky;
  Lighting key = lighting;  // plain reflectance over magenta, which no texel is
  key.sky = nullptr;
  key.sun_radiance = glm::vec3(1.0f);
  key.background = glm::vec3(1.0f, 0.0f, 1.0f);
  const uint8_t key_rgb[3] = {255, 0, 255};

  Selection previous;
  bool have_previous = false;
  double worst_sse = 0, worst_pop = 0, triangles = 0;
  uint64_t cracks = 0, crack_frames = 0;
  std::vector<double> frame_ms;
  std::vector<uint8_t> crack_rgba;
  int crack_width = 0, crack_height = 0;
  int frames = 0;
  StoreTotals paging;
  for (int i = 0; i < a.frames || (flight && !a.frames_given); ++i) {
    const int frame = a.start_frame + i;
    const double seconds = frame * kFrameSeconds;
    const std::optional<Camera> next =
        flight ? flight->next()
               : camera_on_path(kind, meshes, seconds, a.width, a.height, sun_azimuth);
    if (!next) break;
    const Camera& camera = *next;
    ++frames;
    if (camera.width != width || camera.height != height) {  // the window was resized
      width = camera.width, height = camera.height;
      if (crack_target)
        crack_target = std::make_unique<OffscreenTarget>(gl, width, height, GL_RGBA8);
    }
    const auto t_select = std::chrono::steady_clock::now();
    Selection s = select_for_mode(meshes, camera, a.tau, a.mode, !a.no_geomorph);
    const double select_ms = ms_since(t_select);
    const auto t_paging = std::chrono::steady_clock::now();
    store.begin_frame(s, camera, seconds);
    const uint32_t missing_levels = clamp_to_resident(s, store);  // what is drawn, from here on
    const double paging_ms = ms_since(t_paging);
    paging.add(frame, store.counters(), missing_levels);
    const auto t_stitch = std::chrono::steady_clock::now();
    const std::vector<StitchVertex> stitches =
        a.no_stitch ? std::vector<StitchVertex>{} : stitch(meshes, s);
    const double stitch_ms = ms_since(t_stitch);

    long long crack = -1;
    if (crack_target && frame % a.crack_every == 0) {
      gl.BindFramebuffer(GL_FRAMEBUFFER, crack_target->framebuffer());
      renderer.draw(s, stitches, camera, key);
      std::vector<uint8_t> rgba(size_t(width) * height * 4);
      gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
      gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
      crack = (long long)crack_pixels(rgba, width, height, key_rgb);
      crack_rgba = std::move(rgba);
      crack_width = width, crack_height = height;
      cracks += uint64_t(crack);
      ++crack_frames;
    }
    const auto t_draw = std::chrono::steady_clock::now();
    const DrawCounts counts = renderer.draw(s, stitches, camera, lighting);
    gl.Finish();  // the frame is done: the buffer holds what a viewer sees
    if (glx) {    // the back buffer read before the swap (what the program drew)
      if ((!a.png.empty() && (flight || i + 1 == a.frames)) ||
          (!a.sheet.empty() && i % a.sheet_every == 0)) {
        window_pixels = frame_pixels();
      }
      glx->swap();
    }
    const double draw_ms = ms_since(t_draw);
    frame_ms.push_back(draw_ms + select_ms + stitch_ms);
    triangles += double(counts.triangles + counts.stitch_triangles);

    const auto t_measure = std::chrono::steady_clock::now();
    const bool measure = a.measure_every > 0 && frame % a.measure_every == 0;
    ErrorStats sse;
    double pop = -1;
    if (measure) {
      sse = screen_space_error(meshes, s, camera);
      if (have_previous) pop = popping(meshes, previous, s, camera);
      worst_sse = std::max(worst_sse, sse.max_px);
      worst_pop = std::max(worst_pop, pop);
    }
    const double measure_ms = ms_since(t_measure);
    previous = s;
    have_previous = true;

    if (!a.sheet.empty() && i % a.sheet_every == 0) {
      // Cells of the first size: a resized window's frame cropped or padded to it.
      const tonemap::Image8 p = picture(shown(), width, height);
      const int k = i / a.sheet_every, ox = (k % sheet_columns) * a.width,
                oy = (k / sheet_columns) * a.height;
      for (int y = 0; y < std::min(a.height, height); ++y) {
        for (int x = 0; x < std::min(a.width, width); ++x) {
          for (int c = 0; c < 3; ++c) sheet.at(ox + x, oy + y, c) = p.at(x, y, c);
        }
      }
    }
    if (csv.is_open()) {
      const StoreCounters st = store.counters();
      csv << frame << ',' << seconds << ',' << s.tiles.size();
      for (uint32_t n : counts.tiles_per_level) csv << ',' << n;
      csv << ',' << counts.triangles << ',' << counts.stitch_triangles << ','
          << st.resident_vertices << ',' << st.upload_bytes << ',' << st.pool_used << ','
          << st.pool_free << ',' << st.largest_free << ',' << st.high_water << ',' << st.evictions
          << ',' << st.texture_evictions << ',' << st.prefetch_hits << ',' << st.prefetch_misses
          << ',' << st.texture_hits << ',' << st.texture_misses << ',' << st.texture_fallbacks
          << ',' << missing_levels << ',';
      if (measure) {
        csv << sse.max_px << ',' << sse.p99_px << ',' << sse.mean_px << ',' << s.predicted_px;
      } else {
        csv << ",,,";
      }
      csv << ',';
      if (pop >= 0) csv << pop;
      csv << ',';
      if (crack >= 0) csv << crack;
      csv << ',' << select_ms << ',' << stitch_ms << ',' << paging_ms << ',' << measure_ms << ','
          << draw_ms << '\n';
    }
  }
  if (frames == 0) {  // the flight ended before its first frame
    std::printf("no frames drawn\n");
    return 0;
  }
  if (!a.png.empty()) tonemap::write_png(a.png, picture(shown(), width, height));
  if (!a.sheet.empty()) tonemap::write_png(a.sheet, sheet);
  if (!a.crack_png.empty() && !crack_rgba.empty()) {
    // The crack pixels in yellow, so that a reader finds them.
    std::vector<uint8_t> marked = crack_rgba;
    for (const size_t i : crack_pixel_indices(crack_rgba, crack_width, crack_height, key_rgb)) {
      marked[i * 4 + 0] = 255, marked[i * 4 + 1] = 255, marked[i * 4 + 2] = 0;
    }
    tonemap::write_png(a.crack_png, picture(marked, crack_width, crack_height));
  }
  std::sort(frame_ms.begin(), frame_ms.end());
  const double median = frame_ms[frame_ms.size() / 2];
  std::printf(
      "%s %s, tau %g px, %dx%d, %d frames: median %.1f ms a frame (%.1f fps), "
      "%.0f triangles a frame\n",
      a.mode.c_str(), a.path.c_str(), a.tau, width, height, frames, median, 1000.0 / median,
      triangles / frames);
  if (a.measure_every > 0) {
    std::printf("largest screen-space error %.4f px, largest popping %.4f px\n", worst_sse,
                std::max(0.0, worst_pop));
  }
  if (paged) paging.print(a.pool_mb, a.upload_cap_kb);
  if (crack_frames > 0) {
    std::printf("crack pixels %llu over %llu checked frames\n", (unsigned long long)cracks,
                (unsigned long long)crack_frames);
  }
  return 0;
}

}  // namespace hdrterrain
