#include "render_bench.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "frame_selection.hpp"
#include "gl_context.hpp"
#include "render/camera_path.hpp"
#include "render/renderer.hpp"
#include "render/stitching.hpp"
#include "render/tile_store.hpp"

namespace hdrterrain {

using namespace terrain::render;

CLI::App* add_render_bench_command(CLI::App& app, RenderBenchArgs& a) {
  CLI::App* c = app.add_subcommand(
      "render-bench", "time the renderer's modes along paths P1-P4 at 1024x768 and 512x384");
  c->add_option("DATA", a.data, "a .hdrt file, or a directory holding terrain.hdrt")->required();
  c->add_option("--frames", a.frames, "frames of each path, spread evenly over its 600")
      ->check(CLI::Range(1, 600))
      ->capture_default_str();
  c->add_option("--tau", a.tau, "the screen-space error bound, pixels")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  c->add_option("--sizes", a.sizes, "the pictures, WxH,WxH...")->capture_default_str();
  c->add_option("--json", a.json, "every frame's time and triangles");
  return c;
}

namespace {

constexpr const char* kModes[] = {"nested", "grid", "full"};
constexpr PathKind kPaths[] = {PathKind::flyover, PathKind::grazing, PathKind::zoom, PathKind::yaw};
struct Size {
  int width, height;
};

std::vector<Size> parse_sizes(const std::string& text) {
  std::vector<Size> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    Size s{0, 0};
    char x = 0, extra = 0;
    if (std::sscanf(item.c_str(), "%d%c%d%c", &s.width, &x, &s.height, &extra) != 3 || x != 'x' ||
        s.width < 16 || s.height < 16 || s.width > 8192 || s.height > 8192) {
      throw std::invalid_argument("--sizes: " + item + " is not WxH (16 ... 8192 each)");
    }
    out.push_back(s);
  }
  if (out.empty()) throw std::invalid_argument("--sizes: no size");
  return out;
}

struct Sample {
  double ms, draw_ms, triangles;  // the frame; its draw calls and glFinish
};

// The value below which a share q of `v` lies (nearest rank).
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

double load_average() {
  double l[1] = {0};
  return getloadavg(l, 1) == 1 ? l[0] : -1;
}

const char* gl_string(const GladGLContext& gl, GLenum name) {
  const GLubyte* s = gl.GetString(name);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

std::string size_name(Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

int run_render_bench(const RenderBenchArgs& a) {
  namespace fs = std::filesystem;
  const std::string path =
      fs::is_directory(a.data) ? (fs::path(a.data) / "terrain.hdrt").string() : a.data;
  const std::vector<Size> sizes = parse_sizes(a.sizes);
  const terrain::Dataset dataset = terrain::Dataset::open(path);
  const MeshSet nested(dataset, Hierarchy::nested), grid(dataset, Hierarchy::grid);
  OsMesaWindow window(sizes[0].width, sizes[0].height);
  GladGLContext gl{};
  if (!gladLoadGLContext(&gl, osmesa_proc)) throw std::runtime_error("cannot load OpenGL");
  ResidentTileStore nested_store(gl, nested), grid_store(gl, grid);
  Renderer nested_renderer(gl, nested, nested_store), grid_renderer(gl, grid, grid_store);
  const Lighting lighting;
  const double load_start = load_average();

  // One frame of `mode` at path `kind`'s `frame`: selection to glFinish, by the wall clock.
  auto frame = [&](const std::string& mode, PathKind kind, int frame, Size size) {
    const MeshSet& m = mode == "nested" ? nested : grid;
    TileStore& store = mode == "nested" ? static_cast<TileStore&>(nested_store) : grid_store;
    Renderer& renderer = mode == "nested" ? nested_renderer : grid_renderer;
    const Camera camera = camera_on_path(kind, m, frame * kFrameSeconds, size.width, size.height);
    const auto t0 = std::chrono::steady_clock::now();
    const Selection s = select_for_mode(m, camera, a.tau, mode, true);
    const std::vector<StitchVertex> stitches = stitch(m, s);
    store.begin_frame(s, camera, frame * kFrameSeconds);  // resident: nothing to do
    const auto t_draw = std::chrono::steady_clock::now();
    const DrawCounts counts = renderer.draw(s, stitches, camera, lighting);
    gl.Finish();
    const auto t1 = std::chrono::steady_clock::now();
    return Sample{std::chrono::duration<double, std::milli>(t1 - t0).count(),
                  std::chrono::duration<double, std::milli>(t1 - t_draw).count(),
                  double(counts.triangles + counts.stitch_triangles)};
  };

  // samples[size][mode][path]; the modes interleaved a frame at a time, so that a change of load
  // falls on all of them alike.
  std::map<std::string, std::map<std::string, std::map<PathKind, std::vector<Sample>>>> samples;
  for (const Size size : sizes) {
    window.resize(size.width, size.height);
    gl.Viewport(0, 0, size.width, size.height);
    for (const char* mode : kModes) frame(mode, PathKind::flyover, 0, size);  // warm up
    for (const PathKind kind : kPaths) {
      for (int i = 0; i < a.frames; ++i) {
        const int f = i * 600 / a.frames;
        for (const char* mode : kModes) {
          samples[size_name(size)][mode][kind].push_back(frame(mode, kind, f, size));
        }
      }
    }
  }
  const double load_end = load_average();

  const char* threads = std::getenv("LP_NUM_THREADS");
  std::printf("hdrterrain render-bench %s: %u x %u tiles, tau %g px, %d frames a path (P1-P4)\n",
              path.c_str(), nested.tiles_x(), nested.tiles_y(), a.tau, a.frames);
  std::printf("GL_RENDERER %s; GL_VERSION %s\n", gl_string(gl, GL_RENDERER),
              gl_string(gl, GL_VERSION));
  std::printf("LP_NUM_THREADS %s; %u CPUs; load average %.2f at the start, %.2f at the end\n\n",
              threads ? threads : "unset", std::thread::hardware_concurrency(), load_start,
              load_end);
  std::printf(
      "| size | mode | frames | fps (median) | ms (median) | ms (p95) | triangles a frame "
      "(median) | M tri/s (median) | M tri/s (p5) | M tri/s drawing (median) |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  nlohmann::json json = nlohmann::json::object();
  for (const Size size : sizes) {
    for (const char* mode : kModes) {
      std::vector<double> ms, tris, rate, draw_rate;
      for (const PathKind kind : kPaths) {
        for (const Sample& s : samples[size_name(size)][mode][kind]) {
          ms.push_back(s.ms), tris.push_back(s.triangles);
          rate.push_back(s.triangles / s.ms / 1e3);
          draw_rate.push_back(s.triangles / s.draw_ms / 1e3);
          json[size_name(size)][mode][path_name(kind)].push_back(
              {{"ms", s.ms}, {"draw_ms", s.draw_ms}, {"triangles", s.triangles}});
        }
      }
      const double median_ms = quantile(ms, 0.5);
      std::printf("| %d × %d | %s | %zu | %.2f | %.1f | %.1f | %.0f | %.2f | %.2f | %.2f |\n",
                  size.width, size.height, mode, ms.size(), 1000.0 / median_ms, median_ms,
                  quantile(ms, 0.95), quantile(tris, 0.5), quantile(rate, 0.5),
                  quantile(rate, 0.05), quantile(draw_rate, 0.5));
    }
  }
  std::printf(
      "\nfps (median) a path:\n\n| size | mode | P1 flyover | P2 grazing | P3 zoom | "
      "P4 yaw |\n| --- | --- | --- | --- | --- | --- |\n");
  for (const Size size : sizes) {
    for (const char* mode : kModes) {
      std::printf("| %d × %d | %s |", size.width, size.height, mode);
      for (const PathKind kind : kPaths) {
        std::vector<double> ms;
        for (const Sample& s : samples[size_name(size)][mode][kind]) ms.push_back(s.ms);
        std::printf(" %.2f |", 1000.0 / quantile(ms, 0.5));
      }
      std::printf("\n");
    }
  }
  if (!a.json.empty()) {
    json["gl_renderer"] = gl_string(gl, GL_RENDERER);
    json["gl_version"] = gl_string(gl, GL_VERSION);
    json["lp_num_threads"] = threads ? threads : "";
    json["load_average"] = {load_start, load_end};
    std::ofstream out(a.json);
    out << json.dump(1) << '\n';
    if (!out) throw std::runtime_error(a.json + ": cannot write");
  }
  return 0;
}

}  // namespace hdrterrain
