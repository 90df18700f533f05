#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cpu/gaussian.hpp"
#include "cpu/parallel.hpp"
#include "cpu/sample.hpp"
#include "cpu/vectorised.hpp"

namespace tonemap::cpu {

namespace {

// A pixel not yet given its zone: the display plane holds V_m once it has one (V >= 0), and
// Ld once the band is done.
constexpr float kUnassigned = -1.0f;

// Ld = L / (1 + V) in world units, Lw / (Lbar / a + Vw), in double: with an absurd key Lbar / a
// is below float's range, and the limit Lw / Vw must survive. Black stays black.
[[gnu::always_inline]] inline float display_of(float lw, float v, double key_ratio) {
  const double ld = static_cast<double>(lw) / (key_ratio + static_cast<double>(v));
  return lw > 0.0f ? static_cast<float>(std::min(ld, double{kFloatMax})) : 0.0f;
}

// Eq. 5 for the pixels still without a zone: |A_i| > epsilon takes V_i. |A| > epsilon is
// tested as |V_i - V_i+1| > epsilon (s + V_i), s + V_i >= 0, which has the same outcomes
// (0 / 0, a black surround with a sharpening term below float, fails both ways; a finite
// difference over an infinite term too). Returns how many took their zone.
TONEMAP_CPU_VECTORISED
unsigned choose_row(const float* current, const float* next, float* chosen_v, int width,
                    float sharpening, float epsilon) {
  unsigned chosen = 0;
  for (int x = 0; x < width; ++x) {
    const float v = current[x];
    const bool take = chosen_v[x] < 0.0f && std::abs(v - next[x]) > epsilon * (sharpening + v);
    chosen_v[x] = take ? v : chosen_v[x];
    chosen += take;
  }
  return chosen;
}

// The pixels no scale's activity exceeded epsilon for take the largest scale computed (when
// every pixel took its zone early, `current` is never read); then every V_m becomes Ld.
// Returns how many took the largest.
TONEMAP_CPU_VECTORISED
unsigned finish_row(const float* lw, const float* current, float* display, int width,
                    double key_ratio) {
  unsigned taken = 0;
  for (int x = 0; x < width; ++x) {
    const bool take = display[x] < 0.0f;
    const float v = take ? current[x] : display[x];
    display[x] = display_of(lw[x], v, key_ratio);
    taken += take;
  }
  return taken;
}

// What one band of rows found.
struct BandResult {
  unsigned zone_counts[kMaxZones] = {};
  unsigned settled = 0;
  int zones_run = 0;
};

// Eq. 4 and 5 for rows [y0, y1): V of each zone for the band only, computed while some pixel
// of the band is still without its zone (a band of sky stops early; the reference's "stops as
// soon as every pixel has its zone" is the largest of the bands' counts). scratch: two band
// planes, then the blur's.
void band(const FloatPlane& lw, int y0, int y1, double key_luminance, const ToneMapParams& params,
          const SettledBlocks* settled, FloatPlane& display, const Options& options, float* scratch,
          BandResult& result) {
  const int w = lw.width(), zones = params.zones;
  const double key_ratio = key_luminance / params.key;  // L = Lw / key_ratio
  const size_t band_floats = static_cast<size_t>(kBandRows) * w;
  float* current = scratch;
  float* next = scratch + band_floats;
  float* blur_scratch = scratch + 2 * band_floats;
  auto band_row = [&](float* plane, int y) { return plane + static_cast<size_t>(y - y0) * w; };

  // Settled pixels (zones = auto) take V = Lw; every other one waits for its zone.
  size_t unassigned = 0;
  for (int y = y0; y < y1; ++y) {
    const float* l = lw.row(y);
    float* v = display.row(y);
    for (int x = 0; x < w; ++x) {
      const bool is_settled = settled && settled->pixel(x, y);
      v[x] = is_settled ? l[x] : kUnassigned;
      result.settled += is_settled;
      unassigned += !is_settled;
    }
  }
  const bool any = unassigned > 0;
  if (any) {
    blur_band(lw, y0, y1, 0, options, current, blur_scratch);
    result.zones_run = 1;
  }
  const float epsilon = static_cast<float>(params.epsilon);
  for (int i = 0; i + 1 < zones && unassigned > 0; ++i) {
    blur_band(lw, y0, y1, i + 1, options, next, blur_scratch);
    ++result.zones_run;
    // 2^phi a / s^2 in scaled units is 2^phi Lbar / s^2 in world units (L = a Lw / Lbar).
    const double s = zone_scale(i);
    const float sharpening = static_cast<float>(std::exp2(params.phi) * key_luminance / (s * s));
    for (int y = y0; y < y1; ++y) {
      const unsigned chosen = choose_row(band_row(current, y), band_row(next, y), display.row(y), w,
                                         sharpening, epsilon);
      result.zone_counts[i] += chosen;
      unassigned -= chosen;
    }
    std::swap(current, next);
  }
  for (int y = y0; y < y1; ++y) {
    // With no blur at all (every pixel settled) nothing takes `current`: V_m is read instead.
    const float* largest = any ? band_row(current, y) : display.row(y);
    result.zone_counts[zones - 1] += finish_row(lw.row(y), largest, display.row(y), w, key_ratio);
  }
}

}  // namespace

LocalResult local_operator(const FloatPlane& world_luminance, double key_luminance,
                           const ToneMapParams& params, const SettledBlocks* settled,
                           FloatPlane& display, const Options& options) {
  const int zones = params.zones;
  if (zones < 1 || zones > kMaxZones) {
    throw std::invalid_argument("cpu::local_operator: zones must be in 1..8");
  }
  const int w = world_luminance.width(), h = world_luminance.height();
  if (display.width() != w || display.height() != h) {
    throw std::invalid_argument("cpu::local_operator: the display plane is not Lw's size");
  }
  size_t blur_scratch = 0;
  for (int z = 0; z < zones; ++z)
    blur_scratch = std::max(blur_scratch, blur_band_scratch(w, z, options));
  const int bands = (h + kBandRows - 1) / kBandRows;
  std::vector<BandResult> found(bands);
  parallel_rows_with_scratch(bands, 2 * static_cast<size_t>(kBandRows) * w + blur_scratch, options,
                             [&](int b, float* scratch) {
                               const int y0 = b * kBandRows, y1 = std::min(h, y0 + kBandRows);
                               band(world_luminance, y0, y1, key_luminance, params, settled,
                                    display, options, scratch, found[b]);
                             });
  LocalResult result;
  result.zone_counts.assign(zones, 0);
  for (const BandResult& b : found) {
    for (int z = 0; z < zones; ++z) result.zone_counts[z] += b.zone_counts[z];
    result.settled_pixels += b.settled;
    result.zones_run = std::max(result.zones_run, b.zones_run);
  }
  return result;
}

}  // namespace tonemap::cpu
