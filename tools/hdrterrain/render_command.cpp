#include "render_command.hpp"

// glad first: OSMesa's header brings GL/gl.h, which glad replaces.
#include <glad/gl.h>
// clang-format off
#include <GL/osmesa.h>
#include <GL/glx.h>
// clang-format on
#include <X11/Xlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "render/camera_path.hpp"
#include "render/mesh_set.hpp"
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
  c->add_option("--path", a.path, "camera path: flyover, grazing, zoom, yaw or sunward")
      ->check(CLI::IsMember({"flyover", "grazing", "zoom", "yaw", "sunward"}))
      ->capture_default_str();
  c->add_option("--frames", a.frames, "frames, 1/60 s apart")
      ->check(CLI::Range(1, 1000000))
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
  c->add_option("--sun-radiance", a.sun_radiance, "flat: radiance of a sunlit texel of 1.0")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--sky-radiance", a.sky_radiance, "flat: the background's radiance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  return c;
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// An OSMesa context drawing into memory the program owns: its default framebuffer, which the
// shim (if it runs under it) tone-maps at every glFinish.
struct OsMesaWindow {
  OSMesaContext context = nullptr;
  std::vector<uint8_t> pixels;
  OsMesaWindow(int w, int h) : pixels(size_t(w) * h * 4) {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context || !OSMesaMakeCurrent(context, pixels.data(), GL_UNSIGNED_BYTE, w, h)) {
      throw std::runtime_error("cannot make an OSMesa OpenGL 3.3 core context current");
    }
  }
  ~OsMesaWindow() { OSMesaDestroyContext(context); }
};

// A GLX window of the picture's size, OpenGL 3.3 core, double-buffered: a frame ends at the
// swap.
struct GlxWindow {
  Display* display = nullptr;
  Window window = 0;
  GLXContext context = nullptr;
  GlxWindow(int w, int h) {
    display = XOpenDisplay(nullptr);
    if (!display) throw std::runtime_error("--window: cannot open the X display (DISPLAY)");
    const int config_attributes[] = {GLX_RENDER_TYPE,
                                     GLX_RGBA_BIT,
                                     GLX_DRAWABLE_TYPE,
                                     GLX_WINDOW_BIT,
                                     GLX_DOUBLEBUFFER,
                                     True,
                                     GLX_RED_SIZE,
                                     8,
                                     GLX_GREEN_SIZE,
                                     8,
                                     GLX_BLUE_SIZE,
                                     8,
                                     GLX_DEPTH_SIZE,
                                     24,
                                     None};
    int count = 0;
    GLXFBConfig* configs =
        glXChooseFBConfig(display, DefaultScreen(display), config_attributes, &count);
    if (!configs || count == 0) throw std::runtime_error("--window: no GLX RGBA8 + depth config");
    const GLXFBConfig config = configs[0];
    XFree(configs);
    XVisualInfo* visual = glXGetVisualFromFBConfig(display, config);
    XSetWindowAttributes wa{};
    wa.colormap =
        XCreateColormap(display, RootWindow(display, visual->screen), visual->visual, AllocNone);
    wa.event_mask = StructureNotifyMask;
    window =
        XCreateWindow(display, RootWindow(display, visual->screen), 0, 0, unsigned(w), unsigned(h),
                      0, visual->depth, InputOutput, visual->visual, CWColormap | CWEventMask, &wa);
    XFree(visual);
    XStoreName(display, window, "hdrterrain");
    XMapWindow(display, window);
    using Create = GLXContext (*)(Display*, GLXFBConfig, GLXContext, Bool, const int*);
    const auto create = reinterpret_cast<Create>(
        glXGetProcAddress(reinterpret_cast<const GLubyte*>("glXCreateContextAttribsARB")));
    const int context_attributes[] = {GLX_CONTEXT_MAJOR_VERSION_ARB,
                                      3,
                                      GLX_CONTEXT_MINOR_VERSION_ARB,
                                      3,
                                      GLX_CONTEXT_PROFILE_MASK_ARB,
                                      GLX_CONTEXT_CORE_PROFILE_BIT_ARB,
                                      None};
    context = create ? create(display, config, nullptr, True, context_attributes) : nullptr;
    if (!context || !glXMakeCurrent(display, window, context)) {
      throw std::runtime_error("--window: cannot make a GLX OpenGL 3.3 core context current");
    }
  }
  ~GlxWindow() {
    glXMakeCurrent(display, None, nullptr);
    if (context) glXDestroyContext(display, context);
    XDestroyWindow(display, window);
    XCloseDisplay(display);
  }
};

GLADapiproc glx_proc(const char* name) {
  return reinterpret_cast<GLADapiproc>(glXGetProcAddress(reinterpret_cast<const GLubyte*>(name)));
}

GLADapiproc osmesa_proc(const char* name) {
  return reinterpret_cast<GLADapiproc>(OSMesaGetProcAddress(name));
}

// A private RGBA8 + depth framebuffer for the crack check, so that the program's own frames
// (and the shim's view of them) are untouched.
struct CrackTarget {
  const GladGLContext& gl;
  GLuint fbo = 0, colour = 0, depth = 0;
  CrackTarget(const GladGLContext& g, int w, int h) : gl(g) {
    gl.GenFramebuffers(1, &fbo);
    gl.GenRenderbuffers(1, &colour);
    gl.GenRenderbuffers(1, &depth);
    gl.BindRenderbuffer(GL_RENDERBUFFER, colour);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depth);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  ~CrackTarget() {
    gl.DeleteFramebuffers(1, &fbo);
    gl.DeleteRenderbuffers(1, &colour);
    gl.DeleteRenderbuffers(1, &depth);
  }
};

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

}  // namespace

int run_render(const RenderArgs& a) {
  const terrain::Dataset dataset = terrain::Dataset::open(dataset_path(a.data));
  const MeshSet meshes(dataset, a.mode == "nested" ? Hierarchy::nested : Hierarchy::grid);
  const PathKind kind = *path_named(a.path);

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
  // What the program's buffer holds after a frame: OSMesa's memory, or the window read back.
  std::vector<uint8_t> window_pixels;
  auto frame_pixels = [&]() -> std::vector<uint8_t> {
    std::vector<uint8_t> out(size_t(a.width) * a.height * 4);
    gl.ReadBuffer(GL_BACK);
    gl.ReadPixels(0, 0, a.width, a.height, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
    return out;
  };
  auto shown = [&]() -> const std::vector<uint8_t>& {
    return headless ? headless->pixels : window_pixels;
  };
  // The sky's values are linear radiance: the shim (HDRSHIM_INPUT=auto) reads the sRGB-encode
  // flag as saying so (an sRGB-capable window then encodes them; OSMesa's buffer does not).
  // --lighting flat keeps the earlier output, which the shim reads as display values.
  if (a.lighting == "sky") gl.Enable(GL_FRAMEBUFFER_SRGB);
  ResidentTileStore store(gl, meshes);
  Renderer renderer(gl, meshes, store);
  std::unique_ptr<CrackTarget> crack_target;
  if (a.crack_every > 0) crack_target = std::make_unique<CrackTarget>(gl, a.width, a.height);

  std::ofstream csv;
  if (!a.csv.empty()) {
    csv.open(a.csv);
    if (!csv) throw std::runtime_error(a.csv + ": cannot open for writing");
    csv << "frame,time_s,tiles";
    for (uint32_t l = 0; l < meshes.levels(); ++l) csv << ",tiles_L" << l;
    csv << ",triangles,stitch_triangles,resident_vertices,upload_bytes,pool_used_bytes,"
           "pool_free_bytes,largest_free_bytes,evictions,prefetch_hits,prefetch_misses,"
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
  for (int i = 0; i < a.frames; ++i) {
    const int frame = a.start_frame + i;
    const double seconds = frame * kFrameSeconds;
    const Camera camera = camera_on_path(kind, meshes, seconds, a.width, a.height, sun_azimuth);
    const auto t_select = std::chrono::steady_clock::now();
    Selection s = select_tiles(meshes, camera, a.tau);
    if (a.mode == "full") {
      for (TileChoice& c : s.tiles) c.level = 0;
    }
    if (a.no_geomorph || a.mode == "full") s = without_geomorph(std::move(s));
    const double select_ms = ms_since(t_select);
    const auto t_stitch = std::chrono::steady_clock::now();
    const std::vector<StitchVertex> stitches =
        a.no_stitch ? std::vector<StitchVertex>{} : stitch(meshes, s);
    const double stitch_ms = ms_since(t_stitch);
    const auto t_paging = std::chrono::steady_clock::now();
    store.begin_frame(s);
    const double paging_ms = ms_since(t_paging);

    long long crack = -1;
    if (crack_target && frame % a.crack_every == 0) {
      gl.BindFramebuffer(GL_FRAMEBUFFER, crack_target->fbo);
      renderer.draw(s, stitches, camera, key);
      std::vector<uint8_t> rgba(size_t(a.width) * a.height * 4);
      gl.ReadPixels(0, 0, a.width, a.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
      gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
      crack = (long long)crack_pixels(rgba, a.width, a.height, key_rgb);
      crack_rgba = std::move(rgba);
      cracks += uint64_t(crack);
      ++crack_frames;
    }
    const auto t_draw = std::chrono::steady_clock::now();
    const DrawCounts counts = renderer.draw(s, stitches, camera, lighting);
    gl.Finish();  // the frame is done: the buffer holds what a viewer sees
    if (glx) {    // the back buffer read before the swap (what the program drew)
      if ((!a.png.empty() && i + 1 == a.frames) || (!a.sheet.empty() && i % a.sheet_every == 0)) {
        window_pixels = frame_pixels();
      }
      glXSwapBuffers(glx->display, glx->window);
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
      const tonemap::Image8 p = picture(shown(), a.width, a.height);
      const int k = i / a.sheet_every, ox = (k % sheet_columns) * a.width,
                oy = (k / sheet_columns) * a.height;
      for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
          for (int c = 0; c < 3; ++c) sheet.at(ox + x, oy + y, c) = p.at(x, y, c);
        }
      }
    }
    if (csv.is_open()) {
      const StoreCounters st = store.counters();
      csv << frame << ',' << seconds << ',' << s.tiles.size();
      for (uint32_t n : counts.tiles_per_level) csv << ',' << n;
      csv << ',' << counts.triangles << ',' << counts.stitch_triangles << ','
          << st.resident_vertices << ',' << (frame == a.start_frame ? st.upload_bytes : 0) << ','
          << st.pool_used << ',' << st.pool_free << ',' << st.largest_free << ',' << st.evictions
          << ',' << st.prefetch_hits << ',' << st.prefetch_misses << ',' << counts.missing_levels
          << ',';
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
  if (!a.png.empty()) tonemap::write_png(a.png, picture(shown(), a.width, a.height));
  if (!a.sheet.empty()) tonemap::write_png(a.sheet, sheet);
  if (!a.crack_png.empty() && !crack_rgba.empty()) {
    // The crack pixels in yellow, so that a reader finds them.
    std::vector<uint8_t> marked = crack_rgba;
    for (const size_t i : crack_pixel_indices(crack_rgba, a.width, a.height, key_rgb)) {
      marked[i * 4 + 0] = 255, marked[i * 4 + 1] = 255, marked[i * 4 + 2] = 0;
    }
    tonemap::write_png(a.crack_png, picture(marked, a.width, a.height));
  }
  std::sort(frame_ms.begin(), frame_ms.end());
  const double median = frame_ms[frame_ms.size() / 2];
  std::printf(
      "%s %s, tau %g px, %dx%d, %d frames: median %.1f ms a frame (%.1f fps), "
      "%.0f triangles a frame\n",
      a.mode.c_str(), a.path.c_str(), a.tau, a.width, a.height, a.frames, median, 1000.0 / median,
      triangles / a.frames);
  if (a.measure_every > 0) {
    std::printf("largest screen-space error %.4f px, largest popping %.4f px\n", worst_sse,
                std::max(0.0, worst_pop));
  }
  if (crack_frames > 0) {
    std::printf("crack pixels %llu over %llu checked frames\n", (unsigned long long)cracks,
                (unsigned long long)crack_frames);
  }
  return 0;
}

}  // namespace hdrterrain
