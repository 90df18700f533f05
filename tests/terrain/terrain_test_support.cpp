#include "terrain_test_support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>

namespace terrain_test {

using terrain::DemSource;

std::string jacksboro_path() {
  return std::string(TEST_DATA_DIR) + "/dem/jacksboro_fault_dem.pgm";
}

namespace {
std::filesystem::path run_dir() {
  return std::filesystem::temp_directory_path() / ("hdrterrain-test-" + std::to_string(::getpid()));
}
// The run's files (about 200 MB of data sets) go when the tests end.
struct RemoveRunDir : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(run_dir(), ec);
  }
};
[[maybe_unused]] ::testing::Environment* const remove_run_dir =
    ::testing::AddGlobalTestEnvironment(new RemoveRunDir);
}  // namespace

std::string temp_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("hdrterrain-test-" + std::to_string(::getpid())) /
      (std::string(info->test_suite_name()) + "." + info->name()) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

Result run(const std::string& args) {
  const std::string command = std::string(HDRTERRAIN_PATH) + " " + args + " 2>&1";
  FILE* p = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const std::string& path, const void* data, size_t bytes) {
  std::ofstream(path, std::ios::binary)
      .write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
}

namespace {
std::unique_ptr<DemSource> from(int w, int h, double (*f)(int, int, std::mt19937&)) {
  std::mt19937 rng(12345);
  std::vector<float> s(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      s[static_cast<size_t>(y) * w + x] = static_cast<float>(f(x, y, rng));
  return terrain::memory_dem(w, h, std::move(s));
}
}  // namespace

std::unique_ptr<DemSource> cliffs(int w, int h) {
  return from(w, h, [](int x, int y, std::mt19937&) {
    return 600.0 * ((x + 2 * y) / 97) + 300.0 * ((3 * x - y + 1000) / 61 % 2);
  });
}
std::unique_ptr<DemSource> spikes(int w, int h) {
  return from(w, h, [](int, int, std::mt19937& r) {
    const uint32_t v = r();
    return v % 173 == 0 ? (v & 1 ? 900.0 : -900.0) : 100.0;
  });
}
std::unique_ptr<DemSource> plateaus(int w, int h) {
  const auto fbm = terrain::generate_fbm(513, 7);
  std::vector<float> s(static_cast<size_t>(w) * h);
  std::vector<float> row(w);
  for (int y = 0; y < h; ++y) {
    fbm->read(0, y % 513, std::min(w, 513), 1, row.data());
    for (int x = 0; x < w; ++x)
      s[static_cast<size_t>(y) * w + x] = 150.0f * std::floor(row[x % 513] / 150.0f);
  }
  return terrain::memory_dem(w, h, std::move(s));
}
std::unique_ptr<DemSource> noise(int w, int h) {
  return from(w, h, [](int, int, std::mt19937& r) {
    return std::uniform_real_distribution<double>(-3000, 3000)(r);
  });
}
std::unique_ptr<DemSource> bathymetry(int w, int h) {
  return from(w, h, [](int x, int y, std::mt19937&) {
    return -5000.0 * std::exp(-std::pow((x - 1.3 * y - 40) / 60.0, 2)) + 200.0 * std::sin(x * 0.05);
  });
}

std::vector<double> expected_units(const DemSource& dem, uint32_t tile_x, uint32_t tile_y,
                                   double scale, float fill) {
  const int n = terrain::kTileSamples;
  std::vector<double> u(static_cast<size_t>(n) * n);
  const std::optional<float> nd = dem.nodata();
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int sx = std::min<int>(tile_x * 256 + x, dem.width() - 1);
      const int sy = std::min<int>(tile_y * 256 + y, dem.height() - 1);
      float v;
      dem.read(sx, sy, 1, 1, &v);
      if (nd && (v == *nd || (std::isnan(*nd) && std::isnan(v)))) v = fill;
      u[static_cast<size_t>(y) * n + x] = v * scale;
    }
  return u;
}

LevelCheck check_level(const terrain::TileView& t, uint32_t level,
                       const std::vector<double>& units) {
  constexpr int n = terrain::kTileSamples;
  LevelCheck r;
  auto fail = [&](const std::string& m) {
    if (r.failures.size() < 5) r.failures.push_back("level " + std::to_string(level) + ": " + m);
  };
  const terrain::TileHeader& th = *t.header;
  const uint32_t block_end = t.levels[level].block_end;
  std::vector<terrain::UnpackedVertex> v(t.vertices.size());
  std::vector<int64_t> at(n * n, -1);  // the level's vertex at each sample
  for (size_t i = 0; i < v.size(); ++i) {
    v[i] = terrain::unpack_vertex(t.vertices[i]);
    if (v[i].x >= n || v[i].y >= n) {
      fail("vertex " + std::to_string(i) + " outside the tile");
      return r;
    }
    const double quantised =
        th.base + std::round((units[v[i].y * n + v[i].x] - th.base) / th.step) * th.step;
    if (th.base + double(v[i].q) * th.step != quantised)
      fail("vertex " + std::to_string(i) + " height " + std::to_string(v[i].q) +
           " is not the quantised sample");
    if (i < block_end) {
      if (at[v[i].y * n + v[i].x] >= 0) fail("two vertices at one sample");
      at[v[i].y * n + v[i].x] = static_cast<int64_t>(i);
    }
  }
  std::vector<char> used(block_end, 0);
  std::vector<int> covered(n * n, 0);
  r.raster.assign(n * n, NAN);
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  int64_t doubled_area = 0;
  int orientation = 0;
  const std::span<const uint32_t> idx = t.level_indices(level);
  size_t start = 0;
  while (start < idx.size()) {
    size_t end = start;
    while (end < idx.size() && idx[end] != terrain::kPrimitiveRestart) ++end;
    const std::vector<uint32_t> fan(idx.begin() + start, idx.begin() + end);
    start = end + 1;
    if (fan.size() < 4) {
      fail("a fan of fewer than 2 triangles");
      continue;
    }
    std::vector<uint32_t> distinct(fan);
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    if (distinct.size() > 9) fail("a fan of " + std::to_string(distinct.size()) + " vertices");
    for (uint32_t k : fan)
      if (k >= block_end) {
        fail("index " + std::to_string(k) + " beyond the level's blocks");
        return r;
      } else
        used[k] = 1;
    for (size_t k = 1; k + 1 < fan.size(); ++k) {
      const auto& a = v[fan[0]];
      const auto& b = v[fan[k]];
      const auto& c = v[fan[k + 1]];
      ++r.triangles;
      auto edge = [](const terrain::UnpackedVertex& p, const terrain::UnpackedVertex& q, int64_t x,
                     int64_t y) {
        return (int64_t(q.x) - p.x) * (y - p.y) - (int64_t(q.y) - p.y) * (x - p.x);
      };
      const int64_t area = edge(a, b, c.x, c.y);
      if (area == 0) {
        fail("a degenerate triangle");
        continue;
      }
      const int sign = area > 0 ? 1 : -1;
      if (orientation == 0) orientation = sign;
      if (sign != orientation) fail("a triangle of the other orientation");
      doubled_area += std::abs(area);
      for (auto [p, q] : {std::pair{fan[0], fan[k]}, {fan[k], fan[k + 1]}, {fan[k + 1], fan[0]}}) {
        ++edges[{std::min(p, q), std::max(p, q)}];
        const int dx = int(v[q].x) - int(v[p].x), dy = int(v[q].y) - int(v[p].y);
        const int g = std::gcd(std::abs(dx), std::abs(dy));
        for (int s = 1; s < g; ++s)
          if (at[(v[p].y + s * dy / g) * n + v[p].x + s * dx / g] >= 0) fail("a T-vertex");
      }
      const uint32_t x0 = std::min({a.x, b.x, c.x}), x1 = std::max({a.x, b.x, c.x});
      const uint32_t y0 = std::min({a.y, b.y, c.y}), y1 = std::max({a.y, b.y, c.y});
      for (uint32_t y = y0; y <= y1; ++y)
        for (uint32_t x = x0; x <= x1; ++x) {
          const int64_t wa = edge(b, c, x, y) * sign, wb = edge(c, a, x, y) * sign,
                        wc = edge(a, b, x, y) * sign;
          if (wa < 0 || wb < 0 || wc < 0) continue;
          const double steps = double(wa * a.q + wb * b.q + wc * c.q) / double(std::abs(area));
          const double h = th.base + steps * th.step;
          const double u = units[y * n + x];
          const double quantised = th.base + std::round((u - th.base) / th.step) * th.step;
          r.max_error_quantised = std::max(r.max_error_quantised, std::abs(h - quantised));
          r.max_error_source = std::max(r.max_error_source, std::abs(h - u));
          ++covered[y * n + x];
          r.raster[y * n + x] = steps;
        }
    }
  }
  for (uint32_t k = 0; k < block_end; ++k)
    if (!used[k]) fail("vertex " + std::to_string(k) + " of the level's blocks unused");
  for (int k = 0; k < n * n; ++k)
    if (!covered[k]) {
      fail("sample " + std::to_string(k) + " not covered");
      break;
    }
  if (doubled_area != 2 * 256 * 256) fail("the triangles' area is not the tile's");
  for (const auto& [e, count] : edges) {
    const auto& p = v[e.first];
    const auto& q = v[e.second];
    const bool border =
        (p.x == q.x && (p.x == 0 || p.x == 256)) || (p.y == q.y && (p.y == 0 || p.y == 256));
    if (count != (border ? 1 : 2)) fail("an edge in " + std::to_string(count) + " triangles");
  }
  return r;
}

// The stated rule, written out: the image spans the cells edge to edge, so cell c's centre
// (c + 0.5) / cells is pixel coordinate (c + 0.5) · w / cells − 0.5; bilinear, clamped.
double image_rule(const terrain::ColourImage& im, int cells_x, int cells_y, int cx, int cy, int c) {
  const double u = std::clamp((cx + 0.5) * im.width / cells_x - 0.5, 0.0, im.width - 1.0);
  const double v = std::clamp((cy + 0.5) * im.height / cells_y - 0.5, 0.0, im.height - 1.0);
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  const int i1 = std::min(i + 1, im.width - 1), j1 = std::min(j + 1, im.height - 1);
  const auto p = [&](int x, int y) {
    return im.rgb[(static_cast<size_t>(y) * im.width + x) * 3 + c];
  };
  const double fu = u - i, fv = v - j;
  return (1 - fv) * ((1 - fu) * p(i, j) + fu * p(i1, j)) +
         fv * ((1 - fu) * p(i, j1) + fu * p(i1, j1));
}

}  // namespace terrain_test
