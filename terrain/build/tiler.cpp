// One tile's samples: read, padded, nodata filled, quantised to 14 bits with a per-tile base
// and a power-of-two step (1 unless the tile's range exceeds 16383 units).
#include <cmath>

#include "tile_mesh.hpp"

namespace terrain::detail {

TileSamples read_tile(const DemSource& source, const SampleRule& rule, int tile_x, int tile_y) {
  TileSamples t;
  t.tile_x = tile_x;
  t.tile_y = tile_y;
  const int x0 = tile_x * static_cast<int>(kTileCells), y0 = tile_y * static_cast<int>(kTileCells);
  const int w = std::min(kN, source.width() - x0), h = std::min(kN, source.height() - y0);
  std::vector<float> window(static_cast<size_t>(w) * h);
  source.read(x0, y0, w, h, window.data());
  const bool nan_nodata = rule.nodata && std::isnan(*rule.nodata);
  t.units.resize(kN * kN);
  double lo = INFINITY, hi = -INFINITY;
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) {
      float v = window[static_cast<size_t>(std::min(y, h - 1)) * w + std::min(x, w - 1)];
      if (rule.nodata && (v == *rule.nodata || (nan_nodata && std::isnan(v)))) {
        v = rule.fill;
        if (x < w && y < h) ++t.nodata_filled;  // the padding's copies are not counted again
      }
      const double u = v * rule.scale;
      if (!std::isfinite(u) || std::abs(u) > 1e9)
        throw DemError(source.description() + ": height " + std::to_string(v) + " at sample (" +
                       std::to_string(x0 + std::min(x, w - 1)) + ", " +
                       std::to_string(y0 + std::min(y, h - 1)) +
                       ") is not a finite number of height units below 1e9");
      t.units[y * kN + x] = u;
      lo = std::min(lo, u);
      hi = std::max(hi, u);
    }
  // The step is the smallest power of two that fits the range in 14 bits; the base is a multiple
  // of it, so neighbouring tiles with the same step quantise a shared sample alike.
  uint32_t step = 1;
  while ((std::ceil(hi / step) - std::floor(lo / step)) > 16383) step *= 2;
  t.step = step;
  t.base = static_cast<int32_t>(std::floor(lo / step)) * static_cast<int32_t>(step);
  t.q.resize(kN * kN);
  t.qt.resize(kN * kN);
  double qerr = 0;
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) {
      const double u = t.units[y * kN + x];
      const int32_t q = static_cast<int32_t>(std::lround((u - t.base) / step));
      t.q[y * kN + x] = q;
      t.qt[x * kN + y] = q;
      qerr = std::max(qerr, std::abs(t.base + static_cast<double>(q) * step - u));
    }
  t.max_quantisation_error = static_cast<float>(qerr);
  return t;
}

}  // namespace terrain::detail
