// The local operator's blurs of a float plane, borders clamped to the edge.
//
// Direct: the reference's kernel (gaussian_kernel) in float, a vertical pass into a row buffer
// then a horizontal one, row by row, so that V's rows come straight from Lw's: a band of rows
// needs nothing of another band's V. r + 1 products a sample and pass (the kernel is
// symmetric), on 32 samples at once kept in registers.
//
// Recursive: Deriche's fourth-order approximation (R. Deriche, "Recursively implementing the
// Gaussian and its derivatives", INRIA RR-1893, 1993) of the sampled Gaussian exp(-x^2 / 2
// sigma^2), x >= 0, as
//   (a0 cos(w0 x / sigma) + a1 sin(w0 x / sigma)) e^(-b0 x / sigma)
//   + (c0 cos(w1 x / sigma) + c1 sin(w1 x / sigma)) e^(-b1 x / sigma),
// a sum of four complex exponentials alpha_k z_k^x (z_k = e^((-b +- i w) / sigma)). Its causal
// half (x >= 0) and anticausal half (x >= 1, mirrored) are each a ratio of polynomials in z^-1
// with the same denominator prod (1 - z_k z^-1): a fourth-order recursion each way, 8 products
// a sample whatever sigma, summed. sigma is the reference kernel's own standard deviation
// (pixel integration and truncation included), and the gain is normalised so that a constant
// stays constant. Borders: the recursions start from their steady state for the edge sample
// repeated forever, which is the clamped extension exactly. The impulse response differs
// from the reference's kernel by at most 7.3e-4 in L1 (zones 3..7; 7.5e-3 for zone 2 and
// 0.1 for zones 0 and 1, too narrow for it: those stay direct), has a negative lobe of
// -1.6e-4 and reaches beyond the reference's radius with 2.2e-4 of its mass. A band runs the
// vertical recursions over kHaloSigmas sigma more rows each side, from the steady state of the
// first: the response to what lies beyond has decayed below 2^-24 there (its slowest pole,
// e^(-1.723 / sigma) a row).
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "cpu/gaussian.hpp"
#include "cpu/parallel.hpp"
#include "cpu/sample.hpp"
#include "cpu/vectorised.hpp"

namespace tonemap::cpu {

namespace {

// Eight floats as one value (GCC's vector extension): explicit register blocking that compiles
// to AVX2 in the x86-64-v3 clone and to SSE pairs in the baseline one. Loads and stores go
// through the unaligned, aliasing variant of the type.
using Vec = float __attribute__((vector_size(32)));
using UnalignedVec = float __attribute__((vector_size(32), aligned(4), may_alias));
constexpr int kVec = 8, kBlock = 4 * kVec;  // 32 samples: four registers of accumulators
#define TONEMAP_LOAD(p) (*reinterpret_cast<const UnalignedVec*>(p))
#define TONEMAP_STORE(p, v) (*reinterpret_cast<UnalignedVec*>(p) = (v))

// The vertical pass of a band: out[y][x] = w0 s[y][x] + sum_j w_j (s[y - j][x] + s[y + j][x])
// (the kernel is symmetric: r + 1 products), rows[i] being the source row y0 - r + i, clamped
// to the image. Blocks of 32 columns by every row of the band, so that the (band + 2r) rows of
// a block stay in L1 while they are read 2r + 1 times.
TONEMAP_CPU_VECTORISED
void vertical_band(const float* const* rows, int band_rows, const float* weights, int radius,
                   int width, float* __restrict out) {
  int x0 = 0;
  for (; x0 + kBlock <= width; x0 += kBlock) {
    for (int y = 0; y < band_rows; ++y) {
      const float* const* centre = rows + y + radius;
      const float* c = centre[0] + x0;
      const Vec w0 = weights[0] - Vec{};
      Vec a0 = w0 * TONEMAP_LOAD(c), a1 = w0 * TONEMAP_LOAD(c + kVec),
          a2 = w0 * TONEMAP_LOAD(c + 2 * kVec), a3 = w0 * TONEMAP_LOAD(c + 3 * kVec);
      for (int j = 1; j <= radius; ++j) {
        const Vec w = weights[j] - Vec{};
        const float *b = centre[-j] + x0, *a = centre[j] + x0;
        a0 += w * (TONEMAP_LOAD(b) + TONEMAP_LOAD(a));
        a1 += w * (TONEMAP_LOAD(b + kVec) + TONEMAP_LOAD(a + kVec));
        a2 += w * (TONEMAP_LOAD(b + 2 * kVec) + TONEMAP_LOAD(a + 2 * kVec));
        a3 += w * (TONEMAP_LOAD(b + 3 * kVec) + TONEMAP_LOAD(a + 3 * kVec));
      }
      float* o = out + static_cast<size_t>(y) * width + x0;
      TONEMAP_STORE(o, a0);
      TONEMAP_STORE(o + kVec, a1);
      TONEMAP_STORE(o + 2 * kVec, a2);
      TONEMAP_STORE(o + 3 * kVec, a3);
    }
  }
  for (int y = 0; y < band_rows; ++y) {  // the columns past the last whole block
    const float* const* centre = rows + y + radius;
    for (int x = x0; x < width; ++x) {
      float v = weights[0] * centre[0][x];
      for (int j = 1; j <= radius; ++j) v += weights[j] * (centre[-j][x] + centre[j][x]);
      out[static_cast<size_t>(y) * width + x] = v;
    }
  }
}

// The horizontal pass of one row, in place: padded holds it with r samples each side.
TONEMAP_CPU_VECTORISED
void horizontal_row(const float* padded, const float* weights, int radius, int width,
                    float* __restrict out) {
  const float* row = padded + radius;
  int x = 0;
  for (; x + kBlock <= width; x += kBlock) {
    const float* c = row + x;
    const Vec w0 = weights[0] - Vec{};
    Vec a0 = w0 * TONEMAP_LOAD(c), a1 = w0 * TONEMAP_LOAD(c + kVec),
        a2 = w0 * TONEMAP_LOAD(c + 2 * kVec), a3 = w0 * TONEMAP_LOAD(c + 3 * kVec);
    for (int j = 1; j <= radius; ++j) {
      const Vec w = weights[j] - Vec{};
      const float *b = c - j, *a = c + j;
      a0 += w * (TONEMAP_LOAD(b) + TONEMAP_LOAD(a));
      a1 += w * (TONEMAP_LOAD(b + kVec) + TONEMAP_LOAD(a + kVec));
      a2 += w * (TONEMAP_LOAD(b + 2 * kVec) + TONEMAP_LOAD(a + 2 * kVec));
      a3 += w * (TONEMAP_LOAD(b + 3 * kVec) + TONEMAP_LOAD(a + 3 * kVec));
    }
    TONEMAP_STORE(out + x, a0);
    TONEMAP_STORE(out + x + kVec, a1);
    TONEMAP_STORE(out + x + 2 * kVec, a2);
    TONEMAP_STORE(out + x + 3 * kVec, a3);
  }
  for (; x < width; ++x) {
    float v = weights[0] * row[x];
    for (int j = 1; j <= radius; ++j) v += weights[j] * (row[x - j] + row[x + j]);
    out[x] = v;
  }
  // Positive weights keep V >= 0; a sum of the largest floats may round past them.
  for (int i = 0; i < width; ++i) out[i] = std::min(out[i], kFloatMax);
}

#undef TONEMAP_LOAD
#undef TONEMAP_STORE

// The kernel's centre and one side, in float.
std::vector<float> half_kernel(int zone) {
  const std::vector<double> kernel = gaussian_kernel(zone_scale(zone));
  const size_t r = kernel.size() / 2;
  return std::vector<float>(kernel.begin() + r, kernel.end());
}

// The largest radius, zone 7's (26.8 px): the band's source rows fit an array on the stack.
constexpr int kMaxRadius = 27;

// Scratch of a direct band: its vertical pass (kBandRows rows) and one padded row.
size_t direct_scratch(int width, int radius) {
  if (radius > kMaxRadius) throw std::logic_error("cpu::gaussian: a kernel wider than zone 7's");
  return static_cast<size_t>(kBandRows) * width + width + 2 * radius;
}

void direct_band(const FloatPlane& in, int y0, int y1, int zone, float* out, float* scratch) {
  const std::vector<float> weights = half_kernel(zone);
  const int radius = static_cast<int>(weights.size()) - 1;
  const int width = in.width(), rows = y1 - y0;
  float* vertical = scratch;
  float* padded = vertical + static_cast<size_t>(kBandRows) * width;
  std::array<const float*, kBandRows + 2 * kMaxRadius> sources;
  for (int i = 0; i < rows + 2 * radius; ++i)
    sources[i] = in.row(std::clamp(y0 - radius + i, 0, in.height() - 1));
  vertical_band(sources.data(), rows, weights.data(), radius, width, vertical);
  for (int y = 0; y < rows; ++y) {
    const float* v = vertical + static_cast<size_t>(y) * width;
    std::copy(v, v + width, padded + radius);
    std::fill(padded, padded + radius, v[0]);
    std::fill(padded + radius + width, padded + 2 * radius + width, v[width - 1]);
    horizontal_row(padded, weights.data(), radius, width, out + static_cast<size_t>(y) * width);
  }
}

// ---- recursive ----

// The recursions y+[n] = sum n_i x[n - i] - sum d_i y+[n - i] (i = 0..3, 1..4) and y-[n] =
// sum m_i x[n + i] - sum d_i y-[n + i] (i = 1..4), whose sum is the blur; the gains are their
// steady states per unit of a constant input.
struct Recursion {
  float n[4];
  float m[5];  // m[1..4]
  float d[5];  // d[1..4]
  float causal_gain, anticausal_gain;
};

// Deriche's constants for the Gaussian (RR-1893, Table 1, 4th order).
constexpr double kA0 = 1.680, kA1 = 3.735, kB0 = 1.783, kB1 = 1.723;
constexpr double kW0 = 0.6318, kW1 = 1.997, kC0 = -0.6803, kC1 = -0.2598;

// `input_scale` multiplies the feed-forward coefficients: the vertical pass runs on Lw / 256 so
// that no partial sum of the largest floats overflows (its coefficients sum to about 10).
Recursion deriche(double sigma, double input_scale) {
  using C = std::complex<double>;
  const C z[4] = {std::exp(C(-kB0, kW0) / sigma), std::exp(C(-kB0, -kW0) / sigma),
                  std::exp(C(-kB1, kW1) / sigma), std::exp(C(-kB1, -kW1) / sigma)};
  // Re((a - i b) z^x) = a cos + b sin: half of each residue on each of a conjugate pair.
  const C alpha[4] = {C(kA0, -kA1) / 2.0, C(kA0, kA1) / 2.0, C(kC0, -kC1) / 2.0, C(kC0, kC1) / 2.0};
  // Polynomials in one variable, coefficient i of power i.
  auto times_one_minus = [](std::vector<C> p, C root) {  // p (1 - root v)
    p.push_back(0.0);
    for (size_t i = p.size() - 1; i > 0; --i) p[i] -= root * p[i - 1];
    return p;
  };
  std::vector<C> den{1.0}, num(4, 0.0), anti(5, 0.0);
  for (const C& root : z) den = times_one_minus(den, root);
  for (int k = 0; k < 4; ++k) {
    std::vector<C> others{1.0};
    for (int j = 0; j < 4; ++j) {
      if (j != k) others = times_one_minus(others, z[j]);
    }
    // Causal: alpha_k / (1 - z_k v); anticausal: alpha_k z_k v / (1 - z_k v), v = z.
    for (int i = 0; i < 4; ++i) {
      num[i] += alpha[k] * others[i];
      anti[i + 1] += alpha[k] * z[k] * others[i];
    }
  }
  double sum_n = 0, sum_m = 0, sum_d = 0;
  for (int i = 0; i < 4; ++i) sum_n += num[i].real();
  for (int i = 1; i <= 4; ++i) sum_m += anti[i].real(), sum_d += den[i].real();
  const double gain = (sum_n + sum_m) / (1.0 + sum_d);  // the DC response, normalised to 1
  Recursion r{};
  for (int i = 0; i < 4; ++i) r.n[i] = static_cast<float>(num[i].real() / gain * input_scale);
  for (int i = 1; i <= 4; ++i) {
    r.m[i] = static_cast<float>(anti[i].real() / gain * input_scale);
    r.d[i] = static_cast<float>(den[i].real());
  }
  r.causal_gain = static_cast<float>(sum_n / gain * input_scale / (1.0 + sum_d));
  r.anticausal_gain = static_cast<float>(sum_m / gain * input_scale / (1.0 + sum_d));
  return r;
}

// The vertical recursions for rows [y0, y1) of `in`, run over [e0, e1) (the band and its halo,
// within the image), into out ((y1 - y0) rows). Columns are independent: the loops over x
// are the vectorised ones. scratch: 8 width floats (a ring of four rows each way).
TONEMAP_CPU_VECTORISED
void recursive_columns(const FloatPlane& in, int y0, int y1, int e0, int e1, const Recursion& f,
                       float* out, float* scratch) {
  const int w = in.width();
  const float n0 = f.n[0], n1 = f.n[1], n2 = f.n[2], n3 = f.n[3];
  const float m1 = f.m[1], m2 = f.m[2], m3 = f.m[3], m4 = f.m[4];
  const float d1 = f.d[1], d2 = f.d[2], d3 = f.d[3], d4 = f.d[4];
  // Rows outside [e0, e1) are the edge rows repeated: exact at the image's edges, the halo's
  // approximation inside it.
  auto x_row = [&](int y) { return in.row(std::clamp(y, e0, e1 - 1)); };
  auto band_row = [&](int y) { return out + static_cast<size_t>(y - y0) * w; };
  // y+ of the four rows before, newest first: the steady state before e0, then ring rows
  // until the band, whose own rows hold theirs.
  float* ring[4] = {scratch, scratch + w, scratch + 2 * w, scratch + 3 * w};
  const float* first = x_row(e0);
  for (float* r : ring) {
    for (int x = 0; x < w; ++x) r[x] = f.causal_gain * first[x];
  }
  const float* past[4] = {ring[0], ring[1], ring[2], ring[3]};
  for (int y = e0; y < y1; ++y) {
    const float *x_0 = x_row(y), *x_1 = x_row(y - 1), *x_2 = x_row(y - 2), *x_3 = x_row(y - 3);
    const float *y_1 = past[0], *y_2 = past[1], *y_3 = past[2], *y_4 = past[3];
    // Before the band, the oldest ring row is free for the new one (it is read in this loop
    // at the same x, before it is written).
    float* dst = y >= y0 ? band_row(y) : const_cast<float*>(y_4);
    for (int x = 0; x < w; ++x) {
      dst[x] = n0 * x_0[x] + n1 * x_1[x] + n2 * x_2[x] + n3 * x_3[x] - d1 * y_1[x] - d2 * y_2[x] -
               d3 * y_3[x] - d4 * y_4[x];
    }
    past[3] = past[2], past[2] = past[1], past[1] = past[0], past[0] = dst;
  }
  // y- of the four rows after, newest first, from the steady state after e1.
  float* after[4] = {scratch + 4 * w, scratch + 5 * w, scratch + 6 * w, scratch + 7 * w};
  const float* last = x_row(e1 - 1);
  for (float* r : after) {
    for (int x = 0; x < w; ++x) r[x] = f.anticausal_gain * last[x];
  }
  for (int y = e1 - 1; y >= y0; --y) {
    const float *x_1 = x_row(y + 1), *x_2 = x_row(y + 2), *x_3 = x_row(y + 3), *x_4 = x_row(y + 4);
    float *s1 = after[0], *s2 = after[1], *s3 = after[2], *s4 = after[3];
    float* dst = y < y1 ? band_row(y) : nullptr;
    for (int x = 0; x < w; ++x) {
      s4[x] = m1 * x_1[x] + m2 * x_2[x] + m3 * x_3[x] + m4 * x_4[x] - d1 * s1[x] - d2 * s2[x] -
              d3 * s3[x] - d4 * s4[x];
    }
    if (dst) {
      for (int x = 0; x < w; ++x) dst[x] += s4[x];
    }
    after[0] = s4, after[1] = s1, after[2] = s2, after[3] = s3;
  }
}

// The horizontal recursions over kGroup rows of `rows` (each `w` floats) at once, transposed
// into [x][row] so that the loops over the rows are the vectorised ones (the recursion runs
// along x). The result is scaled by `output_scale` and clamped into [0, FLT_MAX]. scratch:
// (2 w + 5) kGroup floats.
constexpr int kGroup = 16;

TONEMAP_CPU_VECTORISED
void recursive_rows(float* rows, int count, int w, const Recursion& f, float output_scale,
                    float* scratch) {
  constexpr int G = kGroup;
  float* __restrict xs = scratch;                 // the input, transposed
  float* __restrict ys = scratch + w * G;         // y+, then the result
  float* __restrict state = scratch + 2 * w * G;  // before the first sample, then y- ring
  for (int g = 0; g < G; ++g) {
    const float* src = rows + static_cast<size_t>(std::min(g, count - 1)) * w;  // missing: last
    for (int x = 0; x < w; ++x) xs[x * G + g] = src[x];
  }
  const float n0 = f.n[0], n1 = f.n[1], n2 = f.n[2], n3 = f.n[3];
  const float m1 = f.m[1], m2 = f.m[2], m3 = f.m[3], m4 = f.m[4];
  const float d1 = f.d[1], d2 = f.d[2], d3 = f.d[3], d4 = f.d[4];
  auto x_at = [&](int x) { return xs + std::clamp(x, 0, w - 1) * G; };
  float* before = state;
  for (int g = 0; g < G; ++g) before[g] = f.causal_gain * xs[g];
  for (int x = 0; x < w; ++x) {
    const float *x_0 = x_at(x), *x_1 = x_at(x - 1), *x_2 = x_at(x - 2), *x_3 = x_at(x - 3);
    auto past = [&](int k) { return x >= k ? ys + (x - k) * G : before; };
    const float *y_1 = past(1), *y_2 = past(2), *y_3 = past(3), *y_4 = past(4);
    float* dst = ys + x * G;
    for (int g = 0; g < G; ++g) {
      dst[g] = n0 * x_0[g] + n1 * x_1[g] + n2 * x_2[g] + n3 * x_3[g] - d1 * y_1[g] - d2 * y_2[g] -
               d3 * y_3[g] - d4 * y_4[g];
    }
  }
  float* ring[4] = {state + G, state + 2 * G, state + 3 * G, state + 4 * G};
  const float* last = xs + (w - 1) * G;
  for (float* r : ring) {
    for (int g = 0; g < G; ++g) r[g] = f.anticausal_gain * last[g];
  }
  for (int x = w - 1; x >= 0; --x) {
    const float *x_1 = x_at(x + 1), *x_2 = x_at(x + 2), *x_3 = x_at(x + 3), *x_4 = x_at(x + 4);
    float *s1 = ring[0], *s2 = ring[1], *s3 = ring[2], *s4 = ring[3];
    float* dst = ys + x * G;
    for (int g = 0; g < G; ++g) {
      const float v = m1 * x_1[g] + m2 * x_2[g] + m3 * x_3[g] + m4 * x_4[g] - d1 * s1[g] -
                      d2 * s2[g] - d3 * s3[g] - d4 * s4[g];
      s4[g] = v;
      const float sum = (dst[g] + v) * output_scale;
      dst[g] = std::min(std::max(sum, 0.0f), kFloatMax);
    }
    ring[0] = s4, ring[1] = s1, ring[2] = s2, ring[3] = s3;
  }
  for (int g = 0; g < count; ++g) {
    float* dst = rows + static_cast<size_t>(g) * w;
    for (int x = 0; x < w; ++x) dst[x] = ys[x * G + g];
  }
}

// The standard deviation of the reference's kernel of this zone (pixel integration and
// truncation included): what the recursive filter is matched to.
double kernel_sigma(int zone) {
  const std::vector<double> kernel = gaussian_kernel(zone_scale(zone));
  const int r = static_cast<int>(kernel.size() / 2);
  double variance = 0;
  for (int k = -r; k <= r; ++k) variance += kernel[k + r] * k * k;
  return std::sqrt(variance);
}

// 24 ln 2 / 1.723: the rows after which the slowest pole's response has fallen by 2^-24.
constexpr double kHaloSigmas = 9.66;

int halo_rows(int zone) {
  return static_cast<int>(std::ceil(kHaloSigmas * kernel_sigma(zone)));
}

bool is_recursive(int zone, const Options& options) {
  return options.blur == Blur::Recursive && zone >= kFirstRecursiveZone;
}

}  // namespace

size_t blur_band_scratch(int width, int zone, const Options& options) {
  if (is_recursive(zone, options)) {
    return std::max(8 * static_cast<size_t>(width), (2 * static_cast<size_t>(width) + 5) * kGroup);
  }
  return direct_scratch(width, gaussian_radius(zone_scale(zone)));
}

void blur_band(const FloatPlane& in, int y0, int y1, int zone, const Options& options, float* out,
               float* scratch) {
  const int w = in.width();
  if (!is_recursive(zone, options)) return direct_band(in, y0, y1, zone, out, scratch);
  constexpr double kInputScale = 1.0 / 256;  // exact, undone at the end
  const double sigma = kernel_sigma(zone);
  const int halo = halo_rows(zone);
  recursive_columns(in, y0, y1, std::max(0, y0 - halo), std::min(in.height(), y1 + halo),
                    deriche(sigma, kInputScale), out, scratch);
  const Recursion horizontal = deriche(sigma, 1.0);
  for (int g = y0; g < y1; g += kGroup) {
    recursive_rows(out + static_cast<size_t>(g - y0) * w, std::min(kGroup, y1 - g), w, horizontal,
                   static_cast<float>(1 / kInputScale), scratch);
  }
}

void gaussian_blur(const FloatPlane& in, FloatPlane& out, int zone, const Options& options) {
  if (zone < 0 || zone >= kMaxZones) throw std::invalid_argument("cpu::gaussian_blur: zone 0..7");
  if (in.width() != out.width() || in.height() != out.height() || &in == &out) {
    throw std::invalid_argument("cpu::gaussian_blur: needs another plane of the same size");
  }
  if (in.size() == 0) return;
  // Each band into a contiguous buffer (blur_band's rows are width apart), then into `out`.
  const int w = in.width(), bands = (in.height() + kBandRows - 1) / kBandRows;
  const size_t band_floats = static_cast<size_t>(kBandRows) * w;
  parallel_rows_with_scratch(bands, band_floats + blur_band_scratch(w, zone, options), options,
                             [&](int b, float* scratch) {
                               const int y0 = b * kBandRows,
                                         y1 = std::min(in.height(), y0 + kBandRows);
                               blur_band(in, y0, y1, zone, options, scratch, scratch + band_floats);
                               for (int y = y0; y < y1; ++y) {
                                 const float* row = scratch + static_cast<size_t>(y - y0) * w;
                                 std::copy(row, row + w, out.row(y));
                               }
                             });
}

}  // namespace tonemap::cpu
