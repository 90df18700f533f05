#include "gpu/gaussian_packed.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "gpu/gaussian.hpp"
#include "tonemap/reference.hpp"

namespace tonemap::gpu {

namespace {

// Scales whose sigma = s / 4 is at most ~1 px (zones 0..3: s <= 4.1) at full resolution, up to
// ~3 px (4, 5) at half, the rest (6, 7) at a quarter: at least 0.6 px of blur is left to do at
// each level (pyramid_scale), and no level holds more than four scales.
constexpr int kLevelOf[kMaxZones] = {0, 0, 0, 0, 1, 1, 2, 2};

}  // namespace

int packed_level(int zone) {
  return kLevelOf[zone];
}

namespace {

// The last (largest) zone of `level`, which the level above is made from.
int largest_zone_of(int level) {
  int zone = 0;
  for (int z = 0; z < kMaxZones; ++z) {
    if (kLevelOf[z] == level) zone = z;
  }
  return zone;
}

std::vector<double> convolve(const std::vector<double>& signal, const std::vector<double>& kernel) {
  const int r = static_cast<int>(kernel.size() / 2), n = static_cast<int>(signal.size());
  std::vector<double> out(signal.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int k = -r; k <= r; ++k) out[i] += kernel[k + r] * signal[std::clamp(i + k, 0, n - 1)];
  }
  return out;
}

using Scales = std::array<double, kMaxZones>;

// What the passes do along one axis to an impulse at full-resolution pixel `centre` (far from
// the borders of `size` pixels) for `zone`, its own kernel at its level being `own`: at each
// level below, that level's largest kernel (`scales`, solved for the levels below) and the
// 2-box down; then `own`; then bilinear back to full resolution (gaussian_downsample.frag,
// gaussian_packed.frag, display.frag's level_at).
std::vector<double> chain_response(const Scales& scales, int zone, const std::vector<double>& own,
                                   int centre, int size) {
  std::vector<double> signal(size, 0.0);
  signal[centre] = 1.0;
  const int k = kLevelOf[zone];
  for (int level = 0; level < k; ++level) {
    const int below = largest_zone_of(level);
    signal = convolve(signal, gaussian_kernel(scales[below]));
    std::vector<double> down((signal.size() + 1) / 2);
    for (size_t i = 0; i < down.size(); ++i)
      down[i] = 0.5 * (signal[2 * i] + signal[std::min(2 * i + 1, signal.size() - 1)]);
    signal = std::move(down);
  }
  signal = convolve(signal, own);
  if (k == 0) return signal;
  const double f = std::ldexp(1.0, k);
  const int n = static_cast<int>(signal.size());
  std::vector<double> out(size, 0.0);
  for (int p = 0; p < size; ++p) {
    const double u = (p + 0.5) / f - 0.5;
    const int i0 = static_cast<int>(std::floor(u));
    const double t = u - i0;
    out[p] = (1 - t) * signal[std::clamp(i0, 0, n - 1)] + t * signal[std::clamp(i0 + 1, 0, n - 1)];
  }
  return out;
}

struct Moments {
  double variance = 0, mean_offset = 0;  // about the impulse: sum w d^2, sum w |d|
  int reach = 0;                         // the largest |d| with a weight
};

Moments moments_of(const std::vector<double>& response, int centre) {
  Moments m;
  for (int p = 0; p < static_cast<int>(response.size()); ++p) {
    const int d = p - centre;
    m.variance += response[p] * d * d;
    m.mean_offset += response[p] * std::abs(d);
    if (response[p] > 0) m.reach = std::max(m.reach, std::abs(d));
  }
  return m;
}

// Room for the largest scale's chain either side of the impulse.
constexpr int kResponseSize = 512, kResponseCentre = 256;

// The response's variance averaged over the impulse's phases against the level's grid.
double mean_variance(const Scales& scales, int zone, const std::vector<double>& own) {
  const int phases = 1 << kLevelOf[zone];
  double sum = 0;
  for (int phase = 0; phase < phases; ++phase) {
    const int centre = kResponseCentre + phase;
    sum += moments_of(chain_response(scales, zone, own, centre, kResponseSize), centre).variance;
  }
  return sum / phases;
}

// The scales of the kernels at each zone's level, solved once, level by level (each depends
// on the levels below it).
const Scales& solved_scales() {
  static const Scales scales = [] {
    Scales s{};
    for (int zone = 0; zone < kMaxZones; ++zone) s[zone] = zone_scale(zone);
    for (int zone = 0; zone < kMaxZones; ++zone) {
      if (kLevelOf[zone] == 0) continue;
      // The reference's kernel as it is applied: its discrete variance (sum k^2 w_k, about
      // sigma^2 + 1/12 once sigma passes a pixel, well below it for the small kernels).
      const std::vector<double> reference = gaussian_kernel(zone_scale(zone));
      const double target = moments_of(reference, static_cast<int>(reference.size() / 2)).variance;
      // The response's variance grows with the kernel's scale: bisect for the target. Where the
      // chain alone exceeds it, the smallest kernel.
      double lo = 0.05, hi = zone_scale(zone);
      if (mean_variance(s, zone, gaussian_kernel(lo)) >= target) {
        s[zone] = lo;
        continue;
      }
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        (mean_variance(s, zone, gaussian_kernel(mid)) < target ? lo : hi) = mid;
      }
      s[zone] = 0.5 * (lo + hi);
    }
    return s;
  }();
  return scales;
}

// The largest over the phases of the response's moments.
Moments worst_moments(int zone) {
  Moments worst;
  for (int phase = 0; phase < (1 << kLevelOf[zone]); ++phase) {
    const int centre = kResponseCentre + phase;
    const Moments m =
        moments_of(chain_response(solved_scales(), zone, gaussian_kernel(solved_scales()[zone]),
                                  centre, kResponseSize),
                   centre);
    worst.mean_offset = std::max(worst.mean_offset, m.mean_offset);
    worst.reach = std::max(worst.reach, m.reach);
  }
  return worst;
}

}  // namespace

double packed_scale(int zone) {
  return solved_scales()[zone];
}

int packed_reach(int zone) {
  return worst_moments(zone).reach;
}

double packed_mean_offset(int zone) {
  return 2 * worst_moments(zone).mean_offset;
}

int packed_channel(int zone) {
  int channel = 0;
  for (int z = 0; z < zone; ++z) channel += kLevelOf[z] == kLevelOf[zone];
  return channel;
}

std::string packed_layout_defines(int zones) {
  std::string levels, channels;
  int used = 0;
  for (int z = 0; z < zones; ++z) {
    levels += (z ? "," : "") + std::to_string(packed_level(z));
    channels += (z ? "," : "") + std::to_string(packed_channel(z));
    used = std::max(used, packed_level(z) + 1);
  }
  return "#define ZONE_LEVELS " + levels + "\n#define ZONE_CHANNELS " + channels +
         "\n#define LEVELS " + std::to_string(used) + "\n";
}

PackedGaussians::PackedGaussians(Passes& passes)
    : passes_(passes),
      gl_(passes.gl),
      programs_(passes.gl, version_header(passes.gles), "gaussian_packed.frag"),
      downsamples_(passes.gl, version_header(passes.gles), "gaussian_downsample.frag") {}

PackedGaussians::~PackedGaussians() {
  if (gl_.DeleteProgram) release_all();
}

void PackedGaussians::release_all() {
  for (Level& l : levels_) {
    for (Target* t : {&l.scaled, &l.tmp, &l.blurred}) release(gl_, *t);
    l = Level{};
  }
  zones_ = 0;
  storage_ = 0;
}

void PackedGaussians::configure(int width, int height, GLenum storage, int zones) {
  if (zones == zones_ && storage == storage_ && width == width_ && height == height_) return;
  release_all();
  if (zones == 0) return;
  width_ = width;
  height_ = height;
  storage_ = storage;
  zones_ = zones;
  const bool half = storage == GL_R16F;
  int w = width, h = height;
  for (int k = 0; k < kLevels; ++k) {
    Level& level = levels_[k];
    std::vector<std::vector<double>> kernels(4);
    for (int zone = 0; zone < zones; ++zone) {
      if (packed_level(zone) != k) continue;
      kernels[packed_channel(zone)] = gaussian_kernel(packed_scale(zone));
    }
    for (const auto& kernel : kernels)
      level.radius = std::max(level.radius, static_cast<int>(kernel.size() / 2));
    if (k > 0) {
      w = (w + 1) / 2;
      h = (h + 1) / 2;
    }
    if (level.radius == 0) continue;  // no scale this far: nothing at this level
    level.weights.assign(4 * (2 * level.radius + 1), 0.0f);
    for (int c = 0; c < 4; ++c) {
      const int r = static_cast<int>(kernels[c].size() / 2);
      for (int i = -r; i <= r && !kernels[c].empty(); ++i)
        level.weights[4 * (i + level.radius) + c] = static_cast<float>(kernels[c][i + r]);
    }
    // Two scales or fewer in RG, more in RGBA.
    int scales = 0;
    for (int zone = 0; zone < zones; ++zone) scales += packed_level(zone) == k;
    const bool pair = scales <= 2;
    const GLenum format = pair ? (half ? GL_RG16F : GL_RG32F) : (half ? GL_RGBA16F : GL_RGBA32F);
    const GLenum layout = pair ? GL_RG : GL_RGBA;
    if (k > 0) level.scaled = make_target(gl_, w, h, storage, GL_RED, GL_FLOAT);
    level.tmp = make_target(gl_, w, h, format, layout, GL_FLOAT);
    level.blurred = make_target(gl_, w, h, format, layout, GL_FLOAT);
    if (k > 0) {  // the display pass reads them bilinearly, clamped to the edge
      gl_.BindTexture(GL_TEXTURE_2D, level.blurred.texture);
      gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
  }
}

void PackedGaussians::run(const Target& scaled) {
  passes_.timer.begin(GaussianStage::kName);
  const bool half = storage_ == GL_R16F;
  const Target* source = &scaled;
  for (int k = 0; k < kLevels; ++k) {
    Level& level = levels_[k];
    if (level.radius == 0) break;
    if (k > 0) {  // the 2x2 box of the level below's largest scale
      const GLuint down = downsamples_.get(
          "#define CHANNEL " + std::to_string(packed_channel(largest_zone_of(k - 1))) +
          "\n#define ROUND_TO_HALF " + std::to_string(half) + "\n");
      passes_.use(down);
      gl_.Uniform1i(passes_.uniform(down, "u_source"), 0);
      passes_.bind_texture(0, levels_[k - 1].blurred.texture);
      passes_.draw_into(level.scaled);
      source = &level.scaled;
    }
    const std::string radius = "#define RADIUS " + std::to_string(level.radius) +
                               "\n#define ROUND_TO_HALF " + std::to_string(half) + "\n";
    for (int pass = 0; pass < 2; ++pass) {
      const GLuint p =
          programs_.get(radius + "#define SCALAR_SOURCE " + std::to_string(pass == 0) + "\n");
      passes_.use(p);
      gl_.Uniform1i(passes_.uniform(p, "u_source"), 0);
      gl_.Uniform4fv(passes_.uniform(p, "u_weights"), 2 * level.radius + 1, level.weights.data());
      gl_.Uniform2i(passes_.uniform(p, "u_direction"), pass == 0, pass == 1);
      passes_.bind_texture(0, pass == 0 ? source->texture : level.tmp.texture);
      passes_.draw_into(pass == 0 ? level.tmp : level.blurred);
    }
  }
  programs_.end_frame();
  downsamples_.end_frame();
}

}  // namespace tonemap::gpu
