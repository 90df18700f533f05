#include "report_operators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "output.hpp"
#include "timing.hpp"
#include "tonemap/frame_bench.hpp"
#include "tonemap/io.hpp"
#include "tonemap/operator_frame.hpp"
#include "tonemap/operators.hpp"

namespace hdrtm {

namespace {

namespace ops = tonemap::operators;
namespace sp = tonemap::sampling;

constexpr sp::Strategy kStrategies[] = {sp::Strategy::Halton, sp::Strategy::Downsample,
                                        sp::Strategy::Random};
// The sweep: sample counts at the default segments, segment counts at the default samples.
constexpr int kSampleCounts[] = {1024, 4096, 16384, 65536};
constexpr int kSegmentCounts[] = {4, 8, 16, 64};

struct OperatorRow {
  std::string image, op, sampling;
  int width = 0, height = 0, samples = 0, segments = 0;
  double ms = 0, copies = 0;
  tonemap::DisplayError error;
  bool pareto = false;
};

// The rows of one image, size and operator that no other of them beats in time and RMS error.
void mark_fronts(std::vector<OperatorRow>& rows, size_t first) {
  for (size_t i = first; i < rows.size(); ++i) {
    bool dominated = false;
    for (size_t j = first; j < rows.size() && !dominated; ++j) {
      const OperatorRow &a = rows[j], &b = rows[i];
      dominated = j != i && a.op == b.op && a.ms <= b.ms &&
                  a.error.rms_percent <= b.error.rms_percent &&
                  (a.ms < b.ms || a.error.rms_percent < b.error.rms_percent);
    }
    rows[i].pareto = !dominated;
  }
}

std::string size_of(const OperatorRow& r) {
  return std::to_string(r.width) + "x" + std::to_string(r.height);
}

void write_plots(const std::vector<OperatorRow>& rows, const OperatorReport& report) {
  namespace fs = std::filesystem;
  std::ostringstream script;
  script << "set terminal pngcairo size 960,600 font 'sans,10'\n"
            "set logscale xy\nset format y '%g'\nset grid\nset key outside right top\n"
            "set xlabel 'time per frame (ms, GPU: llvmpipe)'\n"
            "set ylabel 'RMS error of display values against the exact operator (%)'\n";
  for (const std::string& size : report.sizes) {
    for (const ops::OperatorInfo& info : ops::operator_list()) {
      const std::string name(info.name);
      const std::string data = "operators_" + name + "_" + size + ".dat";
      FILE* f = std::fopen((fs::path(report.out) / data).c_str(), "w");
      if (!f) throw std::runtime_error("cannot write " + data);
      // Per image two gnuplot blocks: every row, then the front in order of time.
      std::vector<std::string> images;
      for (const OperatorRow& r : rows) {
        if (r.op != name || size_of(r) != size) continue;
        if (std::find(images.begin(), images.end(), r.image) == images.end())
          images.push_back(r.image);
      }
      for (const std::string& image : images) {
        std::vector<const OperatorRow*> front;
        for (const OperatorRow& r : rows) {
          if (r.op != name || size_of(r) != size || r.image != image) continue;
          std::fprintf(f, "%.6g %.6g\n", r.ms, std::max(r.error.rms_percent, 1e-6));
          if (r.pareto) front.push_back(&r);
        }
        std::sort(front.begin(), front.end(),
                  [](const OperatorRow* a, const OperatorRow* b) { return a->ms < b->ms; });
        std::fprintf(f, "\n\n");
        for (const OperatorRow* r : front)
          std::fprintf(f, "%.6g %.6g\n", r->ms, std::max(r->error.rms_percent, 1e-6));
        std::fprintf(f, "\n\n");
      }
      std::fclose(f);
      script << "set output 'operators_" << name << "_" << size << ".png'\nset title '" << name
             << ", sampled path against exact, " << size
             << " (strategies x samples x segments; lines: Pareto fronts)'\nplot ";
      for (size_t i = 0; i < images.size(); ++i) {
        script << (i ? ", " : "") << "'" << data << "' index " << 2 * i
               << " using 1:2 with points pt " << 7 + i % 5 << " lc " << i + 1 << " title '"
               << images[i] << "', '" << data << "' index " << 2 * i + 1
               << " using 1:2 with lines lc " << i + 1 << " notitle";
      }
      script << "\n";
    }
  }
  tonemap::write_text_file((fs::path(report.out) / "operators.gnuplot").string(), script.str());
  std::string folder = "'";
  for (char c : report.out) folder += c == '\'' ? std::string("'\\''") : std::string(1, c);
  if (std::system(("cd " + folder + "' && gnuplot operators.gnuplot 2>&1").c_str()) != 0)
    throw std::runtime_error("gnuplot failed on " + report.out + "/operators.gnuplot");
}

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

void write_tables(const std::vector<OperatorRow>& rows, const OperatorReport& report) {
  namespace fs = std::filesystem;
  std::ostringstream csv, md;
  nlohmann::json json = nlohmann::json::array();
  csv << "image,width,height,operator,sampling,samples,segments,ms,copies,mean_percent,"
         "rms_percent,within_one_code_percent,max_codes,pareto\n";
  md << "# The sampled operators: error against run time\n\nGenerated by `hdrtm report "
        "--operators`. Each row: a global operator through the GPU's sampled path (Artusi et "
        "al. 2003; docs/operators.md) with one strategy, sample count and segment count; its "
        "display luminance against the same operator exact on every pixel on the CPU, on display "
        "values (clamped to [0, 1]; relative errors floored at 1e-3; *≤1 code*: pixels whose "
        "8-bit sRGB codes differ by at most one), and the frame's time as the shim runs it (from "
        "an RGBA16F texture to dithered sRGB, by the wall clock, each frame bounded by a "
        "glFinish, median of "
     << report.frames
     << " interleaved with as many full-screen copies: *copies*), on whatever GL implementation "
        "ran it (docs/report: llvmpipe, 2 CPU cores). ★: on the Pareto front of its operator, "
        "image and size.\n";
  std::string current;
  for (const OperatorRow& r : rows) {
    csv << r.image << ',' << r.width << ',' << r.height << ',' << r.op << ',' << r.sampling << ','
        << r.samples << ',' << r.segments << ',' << r.ms << ',' << r.copies << ','
        << r.error.mean_percent << ',' << r.error.rms_percent << ','
        << 100 * r.error.within_one_code << ',' << r.error.max_codes << ',' << (r.pareto ? 1 : 0)
        << '\n';
    json.push_back({{"image", r.image},
                    {"width", r.width},
                    {"height", r.height},
                    {"operator", r.op},
                    {"sampling", r.sampling},
                    {"samples", r.samples},
                    {"segments", r.segments},
                    {"ms", r.ms},
                    {"copies", r.copies},
                    {"mean_percent", r.error.mean_percent},
                    {"rms_percent", r.error.rms_percent},
                    {"within_one_code_percent", 100 * r.error.within_one_code},
                    {"max_codes", r.error.max_codes},
                    {"pareto", r.pareto}});
    const std::string key = r.image + " " + size_of(r);
    if (key != current) {
      current = key;
      md << "\n## " << key
         << "\n\n| operator | sampling | samples | segments | ms | copies | mean % | RMS % | ≤1 "
            "code % | worst codes | |\n| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | "
            "---: | ---: | --- |\n";
    }
    md << "| " << r.op << " | " << r.sampling << " | " << r.samples << " | " << r.segments << " | "
       << fixed(r.ms, 2) << " | " << fixed(r.copies, 2) << " | " << fixed(r.error.mean_percent, 3)
       << " | " << fixed(r.error.rms_percent, 3) << " | " << fixed(100 * r.error.within_one_code, 2)
       << " | " << fixed(r.error.max_codes, 0) << " | " << (r.pareto ? "★" : "") << " |\n";
  }
  tonemap::write_text_file((fs::path(report.out) / "operators.csv").string(), csv.str());
  tonemap::write_text_file((fs::path(report.out) / "operators.md").string(), md.str());
  write_json((fs::path(report.out) / "operators.json").string(), json);
}

}  // namespace

size_t write_operator_report(const OperatorReport& report, tonemap::gpu::HeadlessContext& context,
                             tonemap::gpu::Pipeline& pipeline) {
  namespace fs = std::filesystem;
  std::vector<OperatorRow> rows;
  pipeline.set_parameters({});
  pipeline.set_statistics_sampling(0);
  for (const std::string& path : report.images) {
    const tonemap::Image original = tonemap::read_image(path);
    const std::string name = fs::path(path).stem().string();
    for (const std::string& size : report.sizes) {
      const auto [w, h] = parse_size(size);
      const tonemap::Image image = resample(original, w, h);
      tonemap::gpu::FrameBench bench(context.loader(), image);
      for (const ops::OperatorInfo& info : ops::operator_list()) {
        const size_t first = rows.size();
        tonemap::OperatorFrameOptions exact_options;
        exact_options.sampling.strategy = sp::Strategy::Exact;
        exact_options.color = false;
        tonemap::OperatorFrames exact(ops::make_operator(info.name, {}), exact_options);
        const tonemap::Plane truth = exact.process(image, 0.0, true).display;
        std::vector<std::pair<int, int>> sweep;  // samples, segments
        for (int n : kSampleCounts) sweep.emplace_back(n, 32);
        for (int k : kSegmentCounts) sweep.emplace_back(16384, k);
        for (sp::Strategy s : kStrategies) {
          for (const auto& [samples, segments] : sweep) {
            tonemap::gpu::SampledOperator op;
            op.name = std::string(info.name);
            op.sampling.strategy = s;
            op.sampling.samples = samples;
            op.segments = segments;
            pipeline.set_operator(op);
            const FrameTiming t = time_frames(pipeline, bench, report.frames);
            pipeline.process_linear(image, 0.0, true);
            OperatorRow r;
            r.image = name;
            r.width = w;
            r.height = h;
            r.op = op.name;
            r.sampling = std::string(sp::strategy_name(s));
            r.samples = samples;
            r.segments = segments;
            r.ms = t.frame_ms;
            r.copies = t.copies();
            r.error = tonemap::display_error(
                truth, pipeline.read_stage(tonemap::gpu::Stage::DisplayLuminance));
            std::cerr << name << " " << size << " " << r.op << " " << r.sampling << " " << samples
                      << "/" << segments << ": " << fixed(r.ms, 2) << " ms, RMS "
                      << fixed(r.error.rms_percent, 3) << " %\n";
            rows.push_back(r);
          }
        }
        mark_fronts(rows, first);
      }
    }
  }
  pipeline.set_operator({});
  write_tables(rows, report);
  if (report.plots) write_plots(rows, report);
  return rows.size();
}

}  // namespace hdrtm
