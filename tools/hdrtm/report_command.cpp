// hdrtm report: error against run time. Every pipeline configuration (zones 0..8, exact,
// pyramid and multiscale blurs, fp16 and fp32, statistics from every pixel or sampled) and
// every configuration of the fast CPU path (its direct and recursive blurs, polynomial and libm
// math) on real images at several sizes: milliseconds (GPU: the frame by the wall clock, with
// copies; CPU: wall clock of cpu::tone_map; the median of a few frames) and the error of the
// final image against the double-precision reference with 8 zones (the best the operator does;
// "own" is against the reference with the same zones, the configuration's own approximation
// error). Writes report.csv, report.json, report.md with each image's Pareto front, and gnuplot
// PNGs of error against time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "gpu_choices.hpp"
#include "output.hpp"
#include "report_operators.hpp"
#include "timing.hpp"
#include "tonemap/cpu.hpp"
#include "tonemap/io.hpp"
#include "tonemap/metrics.hpp"
#include "tonemap/pipeline.hpp"
#include "validators.hpp"

namespace hdrtm {

namespace {

struct ReportArgs {
  std::vector<std::string> images;
  std::string out;
  // Every approximation beside the exact choice: the fast blurs, and the sampled statistics.
  Sweep sweep = [] {
    Sweep s{{"512x256", "1024x512"}};
    s.statistics = {"all", "1"};
    return s;
  }();
  bool plots = true;
  bool operators = false;  // the sampled operators' report instead (report_operators.hpp)
};

struct Row {
  std::string image;
  int width = 0, height = 0;
  std::string zones;  // 0..8 or auto
  int zones_run = 0;
  double display_match = 0;  // fraction of pixels within one 8-bit code of the 8-zone reference
  std::string backend;       // "gpu" or "cpu" (the fast CPU path)
  std::string blur, precision, math;
  std::string statistics = "all";  // the log-average's pixels of each 8x8 block
  // A frame's time: GPU rows by the wall clock (tonemap/frame_bench.hpp), in full-screen copies
  // measured with it too; the fast CPU path's by the wall clock (no copies: 0).
  double ms = 0;
  double copies = 0;
  tonemap::ErrorMetrics error;  // against the 8-zone reference
  double own_rms_percent = 0;   // against the reference with the same zones
  bool pareto = false;
  std::string label() const {
    if (backend == "cpu") {
      return "cpu " +
             (zones == "0"      ? std::string("global")
              : zones == "auto" ? "auto"
                                : zones + "z") +
             (blur == "recursive" ? " rec" : "") + (math == "libm" ? " libm" : "");
    }
    const std::string sampled = statistics == "all" ? "" : " s" + statistics;
    if (zones == "0") return "global" + sampled;
    return (zones == "auto" ? std::string("auto ") : zones + "z ") +
           (blur == "pyramid"      ? "pyr "
            : blur == "multiscale" ? "ms "
                                   : "") +
           precision + sampled;
  }
};

struct CpuTimes {
  double ms = 0;  // the median over the frames
  tonemap::ImageD last;
  int zones_run = 0;
};

// `frames` timed frames of `image` through the fast CPU path (after one warm-up, which starts
// its threads), each on a fresh copy made outside the timed part: it maps in place.
CpuTimes time_cpu_frames(const tonemap::Image& image, const tonemap::ToneMapParams& params,
                         const tonemap::cpu::Options& options, int frames) {
  CpuTimes t;
  std::vector<double> ms;
  for (int f = 0; f <= frames; ++f) {
    tonemap::Image frame = image;
    const auto start = std::chrono::steady_clock::now();
    const tonemap::FrameResult r = tonemap::cpu::tone_map(frame, params, {}, options);
    const double elapsed =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (f == 0) continue;
    ms.push_back(elapsed);
    if (f == frames) {
      t.last = tonemap::convert_raster<double>(frame);
      t.zones_run = r.zones_run;
    }
  }
  std::sort(ms.begin(), ms.end());
  t.ms = ms[ms.size() / 2];
  return t;
}

// The fast path's configurations at `zones`: the default (direct blurs, polynomial math), the
// recursive blurs where they run (from zone kFirstRecursiveZone on), the C library's math.
std::vector<tonemap::cpu::Options> cpu_configurations(const tonemap::ToneMapParams& params) {
  using tonemap::cpu::Blur;
  using tonemap::cpu::Math;
  std::vector<tonemap::cpu::Options> out(1);
  if (params.zones > tonemap::cpu::kFirstRecursiveZone)
    out.push_back({Blur::Recursive, Math::Polynomial});
  out.push_back({Blur::Direct, Math::Libm});
  return out;
}

// Marks the rows of one image and size that no other row of the same back end beats in both
// time and error: the GPU's front is the shim's choice, whatever the CPU path does.
void mark_pareto(std::vector<Row>& rows, size_t first, size_t last) {
  for (size_t i = first; i < last; ++i) {
    bool dominated = false;
    for (size_t j = first; j < last && !dominated; ++j) {
      const Row& a = rows[j];
      const Row& b = rows[i];
      dominated = j != i && a.backend == b.backend && a.ms <= b.ms &&
                  a.error.rms_percent <= b.error.rms_percent &&
                  (a.ms < b.ms || a.error.rms_percent < b.error.rms_percent);
    }
    rows[i].pareto = !dominated;
  }
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "inf";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

void write_plots(const std::vector<Row>& rows, const ReportArgs& args) {
  namespace fs = std::filesystem;
  std::ostringstream script;
  script << "set terminal pngcairo size 960,600 font 'sans,10'\n"
            "set logscale xy\nset format y '%g'\nset grid\nset key outside right top\n"
            "set xlabel 'time per frame (ms; GPU: llvmpipe; cpu: the fast CPU path)'\n"
            "set ylabel 'RMS error against the 8-zone reference (%)'\n";
  for (const std::string& size : args.sweep.sizes) {
    // Names relative to the output folder, where gnuplot runs: the folder can move.
    const std::string data = "error_vs_time_" + size + ".dat";
    const std::string fronts = "error_vs_time_" + size + "_fronts.dat";
    FILE* f = std::fopen((fs::path(args.out) / data).c_str(), "w");
    FILE* g = std::fopen((fs::path(args.out) / fronts).c_str(), "w");
    if (!f || !g) {
      if (f) std::fclose(f);
      if (g) std::fclose(g);
      throw std::runtime_error("cannot write " + data + " or " + fronts);
    }
    std::vector<std::string> images;
    for (const Row& r : rows) {
      if (std::to_string(r.width) + "x" + std::to_string(r.height) != size) continue;
      if (images.empty() || images.back() != r.image) {
        if (!images.empty()) std::fprintf(f, "\n\n");
        images.push_back(r.image);
      }
      // The global operator against the 8-zone reference is not exactly 0 even at best.
      std::fprintf(f, "%.6g %.6g \"%s\" %d\n", r.ms, std::max(r.error.rms_percent, 1e-6),
                   r.label().c_str(), r.pareto ? 1 : 0);
    }
    // The fronts: per image (a gnuplot index) one block per back end (a blank line apart, so
    // that the lines do not join them), in order of time.
    for (const std::string& image : images) {
      for (const char* backend : {"gpu", "cpu"}) {
        std::vector<const Row*> front;
        for (const Row& r : rows) {
          if (r.image == image && r.pareto && r.backend == backend &&
              std::to_string(r.width) + "x" + std::to_string(r.height) == size)
            front.push_back(&r);
        }
        std::sort(front.begin(), front.end(),
                  [](const Row* a, const Row* b) { return a->ms < b->ms; });
        for (const Row* r : front)
          std::fprintf(g, "%.6g %.6g\n", r->ms, std::max(r->error.rms_percent, 1e-6));
        std::fprintf(g, "\n");
      }
      std::fprintf(g, "\n");
    }
    std::fclose(f);
    std::fclose(g);
    script << "set output 'error_vs_time_" << size
           << ".png'\nset title 'hdrshim: error against run time, " << size
           << " (lines: Pareto fronts of the GPU and of the fast CPU path)'\nplot ";
    for (size_t i = 0; i < images.size(); ++i) {
      script << (i ? ", " : "") << "'" << data << "' index " << i << " using 1:2 with points pt "
             << 7 + i % 5 << " lc " << i + 1 << " title '" << images[i] << "', '" << fronts
             << "' index " << i << " using 1:2 with lines lc " << i + 1 << " notitle";
    }
    script << "\n";
  }
  tonemap::write_text_file((fs::path(args.out) / "error_vs_time.gnuplot").string(), script.str());
  std::string folder = "'";
  for (char c : args.out) folder += c == '\'' ? std::string("'\\''") : std::string(1, c);
  if (std::system(("cd " + folder + "' && gnuplot error_vs_time.gnuplot 2>&1").c_str()) != 0)
    throw std::runtime_error(
        "gnuplot failed on " + args.out +
        "/error_vs_time.gnuplot (is it installed? --no-plots skips the plots)");
}

// A row's image, size and errors: against the 8-zone reference (`truth`) and the reference
// with the row's zones (`own`).
Row measured_row(const std::string& image, int width, int height, const std::string& zones,
                 int zones_run, const tonemap::ImageD& truth, const tonemap::ImageD& own,
                 const tonemap::ImageD& result) {
  Row r;
  r.image = image;
  r.width = width;
  r.height = height;
  r.zones = zones;
  r.zones_run = zones_run;
  r.display_match = display_match(truth, result);
  r.error = tonemap::compare(truth, result, {});
  r.own_rms_percent = tonemap::compare(own, result, {}).rms_percent;
  return r;
}

void log_row(const Row& r, const std::string& size) {
  std::cerr << r.image << " " << size << " " << r.label() << ": " << fixed(r.ms, 2) << " ms, RMS "
            << fixed(r.error.rms_percent, 4) << " %\n";
}

int run_report(const ReportArgs& args) {
  namespace fs = std::filesystem;
  fs::create_directories(args.out);
  auto context = tonemap::gpu::HeadlessContext::create();
  auto pipeline = tonemap::gpu::Pipeline::create(context->loader());
  if (args.operators) {
    const size_t n = write_operator_report(
        {args.images, args.sweep.sizes, args.sweep.frames, args.out, args.plots}, *context,
        *pipeline);
    std::cout << "report: " << n << " sampled-operator configurations in " << args.out << "\n";
    return 0;
  }
  std::vector<Row> rows;
  for (const std::string& path : args.images) {
    const tonemap::Image original = tonemap::read_image(path);
    const std::string name = fs::path(path).stem().string();
    for (const std::string& size : args.sweep.sizes) {
      const auto [w, h] = parse_size(size);
      const tonemap::Image image = resample(original, w, h);
      tonemap::gpu::FrameBench bench(context->loader(), image);
      tonemap::ToneMapParams best;
      best.zones = 8;
      const tonemap::ImageD truth = tonemap::tone_map(image, best).image;
      const size_t first = rows.size();
      for (const std::string& zones_text : args.sweep.zones) {
        tonemap::ToneMapParams params;
        params.set_zones(zones_text);
        const int zones = params.zones;
        const tonemap::ImageD own =
            zones == 8 && !params.auto_zones ? truth : tonemap::tone_map(image, params).image;
        for (const std::string& blur : args.sweep.blurs) {
          for (const std::string& precision : args.sweep.precisions) {
            for (const std::string& statistics : args.sweep.statistics) {
              // No blur and no intermediate storage in the global one.
              if (zones == 0 &&
                  (blur != args.sweep.blurs.front() || precision != args.sweep.precisions.front()))
                continue;
              pipeline->set_parameters(params, {}, precision_named(precision), blur_named(blur));
              pipeline->set_statistics_sampling(
                  tonemap::gpu::statistics_sampling_named(statistics));
              const FrameTiming t = time_frames(*pipeline, bench, args.sweep.frames);
              const tonemap::ImageD result = pipeline->process_linear(image, 0.0, true);
              Row r = measured_row(name, w, h, zones_text, t.zones_run, truth, own, result);
              r.backend = "gpu";
              r.blur = zones == 0 ? "-" : blur;
              r.precision = zones == 0 ? "-" : precision;
              r.statistics = statistics;
              r.math = "-";
              r.ms = t.frame_ms;
              r.copies = t.copies();
              rows.push_back(r);
              log_row(r, size);
            }
          }
        }
        for (const tonemap::cpu::Options& options : cpu_configurations(params)) {
          const CpuTimes t = time_cpu_frames(image, params, options, args.sweep.frames);
          Row r = measured_row(name, w, h, zones_text, t.zones_run, truth, own, t.last);
          r.backend = "cpu";
          r.blur = zones == 0 ? "-" : tonemap::cpu::blur_name(options.blur);
          r.precision = "fp32";
          r.math = tonemap::cpu::math_name(options.math);
          r.ms = t.ms;
          rows.push_back(r);
          log_row(r, size);
        }
      }
      mark_pareto(rows, first, rows.size());
    }
  }

  std::ostringstream csv, md;
  csv << "image,width,height,zones,backend,blur,precision,math,statistics,ms,copies,rms_percent,"
         "mean_percent,max_abs,psnr_db,own_rms_percent,pareto,zones_run,display_match_percent\n";
  nlohmann::json json = nlohmann::json::array();
  for (const Row& r : rows) {
    csv << r.image << ',' << r.width << ',' << r.height << ',' << r.zones << ',' << r.backend << ','
        << r.blur << ',' << r.precision << ',' << r.math << ',' << r.statistics << ',' << r.ms
        << ',' << r.copies << ',' << r.error.rms_percent << ',' << r.error.mean_percent << ','
        << r.error.max_abs << ',' << r.error.psnr_db << ',' << r.own_rms_percent << ','
        << (r.pareto ? 1 : 0) << ',' << r.zones_run << ',' << 100 * r.display_match << '\n';
    json.push_back(
        {{"image", r.image},
         {"width", r.width},
         {"height", r.height},
         {"zones", r.zones == "auto" ? nlohmann::json("auto") : nlohmann::json(std::stoi(r.zones))},
         {"backend", r.backend},
         {"blur", r.blur},
         {"precision", r.precision},
         {"math", r.math},
         {"statistics", r.statistics},
         {"ms", r.ms},
         {"copies", r.copies},
         {"rms_percent", r.error.rms_percent},
         {"mean_percent", r.error.mean_percent},
         {"max_abs", r.error.max_abs},
         {"psnr_db", finite_or_null(r.error.psnr_db)},
         {"own_rms_percent", r.own_rms_percent},
         {"pareto", r.pareto},
         {"zones_run", r.zones_run},
         {"display_match_percent", 100 * r.display_match}});
  }
  md << "# Error against run time\n\nGenerated by `hdrtm report`. Errors are of the final "
        "linear image against the double-precision reference with 8 zones (RMS and mean: Eq. 7 "
        "and 8; PSNR of the 8-bit encodings); *own* is against the reference with the same "
        "zones (the configuration's own approximation error). GPU rows: the whole frame from an "
        "RGBA16F texture into an RGBA8 framebuffer by the wall clock, each frame bounded by a "
        "glFinish, median of "
     << args.sweep.frames
     << " frames interleaved with as many full-screen copies (*copies*: the frame in those), of "
        "whatever GL implementation ran it (docs/report: llvmpipe, 2 CPU cores); *ms*: multiscale "
        "blurs, *s1*: statistics from 1 pixel of each 8x8 block. *cpu* rows (the fast CPU path, "
        "hdrtm map's default; *rec*: recursive blurs from zone 5 on, *libm*: the C library's pow "
        "and log): the wall clock of the tone mapping alone, on the same 2 cores. "
        "★: on the image's Pareto front for its back end (no configuration of the same back end "
        "both "
        "faster and more accurate). "
        "*run*: the scales computed (auto: as many as some pixel needed). *≤1 code*: pixels "
        "whose 8-bit display is within one code (1/255) of the reference's in every channel.\n";
  std::string current;
  for (const Row& r : rows) {
    const std::string key =
        r.image + " " + std::to_string(r.width) + "x" + std::to_string(r.height);
    if (key != current) {
      current = key;
      md << "\n## " << key
         << "\n\n| configuration | run | ms | copies | RMS % | mean % | max abs | PSNR dB | "
            "own RMS % | ≤1 code % | |\n"
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
    }
    md << "| " << r.label() << " | " << r.zones_run << " | " << fixed(r.ms, 2) << " | "
       << (r.backend == "cpu" ? std::string("") : fixed(r.copies, 1)) << " | "
       << fixed(r.error.rms_percent, 4) << " | " << fixed(r.error.mean_percent, 4) << " | "
       << fixed(r.error.max_abs, 4) << " | " << fixed(r.error.psnr_db, 1) << " | "
       << fixed(r.own_rms_percent, 4) << " | " << fixed(100 * r.display_match, 3) << " | "
       << (r.pareto ? "★" : "") << " |\n";
  }
  tonemap::write_text_file((fs::path(args.out) / "report.csv").string(), csv.str());
  tonemap::write_text_file((fs::path(args.out) / "report.md").string(), md.str());
  write_json((fs::path(args.out) / "report.json").string(), json);
  if (args.plots) write_plots(rows, args);
  std::cout << "report: " << rows.size() << " configurations in " << args.out << "\n";
  return 0;
}

}  // namespace

tonemap::Image resample(const tonemap::Image& in, int width, int height) {
  if (in.width == width && in.height == height) return in;
  tonemap::Image out(width, height, 3);
  for (int y = 0; y < height; ++y) {
    const int y0 = static_cast<int>(static_cast<long long>(y) * in.height / height);
    const int y1 =
        std::max(y0 + 1, static_cast<int>(static_cast<long long>(y + 1) * in.height / height));
    for (int x = 0; x < width; ++x) {
      const int x0 = static_cast<int>(static_cast<long long>(x) * in.width / width);
      const int x1 =
          std::max(x0 + 1, static_cast<int>(static_cast<long long>(x + 1) * in.width / width));
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int v = y0; v < y1; ++v) {
          for (int u = x0; u < x1; ++u) sum += tonemap::sanitize_sample(in.at(u, v, c));
        }
        out.at(x, y, c) = static_cast<float>(sum / ((x1 - x0) * (y1 - y0)));
      }
    }
  }
  return out;
}

Action add_report_command(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Error against GPU run time for every configuration, with Pareto fronts and plots");
  cmd->add_option("images", args->images, "HDR images (EXR, HDR, PFM, TIFF)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Folder for report.csv/.json/.md and the plots")
      ->required()
      ->check(non_empty_path());
  add_sweep_options(*cmd, args->sweep, "Sizes WxH the images are resampled to (repeatable)");
  cmd->add_flag("!--no-plots", args->plots, "Skip the gnuplot PNGs");
  cmd->add_flag("--operators", args->operators,
                "Instead: the sampled global operators against their exact versions, over "
                "strategies, sample and segment counts (operators.md/.csv/.json and plots)");
  return [args] { return run_report(*args); };
}

}  // namespace hdrtm
