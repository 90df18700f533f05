// A seeded fBm terrain: value noise summed over octaves whose lattice cells run from the whole
// DEM down to one sample, amplitude halving per octave. Each sample depends on (seed, x, y)
// alone, so any window generates on its own: a 16385² DEM never exists whole in memory.
#include <cmath>
#include <vector>

#include "terrain/dem.hpp"

namespace terrain {
namespace {

constexpr double kAmplitude = 1200.0;  // metres, of the first octave

// Lattice value in [-1, 1] (a 64-bit mix, splitmix64's finaliser).
double lattice(uint32_t seed, int octave, int64_t i, int64_t j) {
  uint64_t z = (static_cast<uint64_t>(seed) << 32 ^ static_cast<uint64_t>(octave) << 56) +
               static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ull +
               static_cast<uint64_t>(j) * 0xC2B2AE3D27D4EB4Full;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

class FbmDem final : public DemSource {
 public:
  FbmDem(int size, uint32_t seed) : size_(size), seed_(seed) {}
  int width() const override { return size_; }
  int height() const override { return size_; }
  bool needs_scan() const override { return false; }
  double spacing_x() const override { return 10; }
  double spacing_y() const override { return 10; }
  std::string description() const override {
    return "generated fBm " + std::to_string(size_) + "x" + std::to_string(size_) + " seed " +
           std::to_string(seed_);
  }
  void read(int x0, int y0, int w, int h, float* out) const override {
    std::vector<double> acc(static_cast<size_t>(w) * h, 0.0);
    double amplitude = kAmplitude;
    int octave = 0;
    for (int cell = size_ - 1; cell >= 1; cell /= 2, amplitude *= 0.5, ++octave) {
      // The lattice points the window touches, then smoothstep-weighted bilinear blending.
      const int i0 = x0 / cell, j0 = y0 / cell;
      const int ni = (x0 + w - 1) / cell - i0 + 2, nj = (y0 + h - 1) / cell - j0 + 2;
      std::vector<double> lat(static_cast<size_t>(ni) * nj);
      for (int j = 0; j < nj; ++j)
        for (int i = 0; i < ni; ++i)
          lat[j * ni + i] = amplitude * lattice(seed_, octave, i0 + i, j0 + j);
      std::vector<int> ci(w);
      std::vector<double> wx(w);
      for (int x = 0; x < w; ++x) {
        const int gx = x0 + x;
        ci[x] = gx / cell - i0;
        const double f = static_cast<double>(gx % cell) / cell;
        wx[x] = f * f * (3 - 2 * f);
      }
      for (int y = 0; y < h; ++y) {
        const int gy = y0 + y;
        const int cj = gy / cell - j0;
        const double f = static_cast<double>(gy % cell) / cell;
        const double wy = f * f * (3 - 2 * f);
        const double* r0 = &lat[cj * ni];
        const double* r1 = r0 + ni;
        double* a = &acc[static_cast<size_t>(y) * w];
        for (int x = 0; x < w; ++x) {
          const int i = ci[x];
          const double top = r0[i] + wx[x] * (r0[i + 1] - r0[i]);
          const double bottom = r1[i] + wx[x] * (r1[i + 1] - r1[i]);
          a[x] += top + wy * (bottom - top);
        }
      }
    }
    for (size_t k = 0; k < acc.size(); ++k) out[k] = static_cast<float>(acc[k]);
  }

 private:
  int size_;
  uint32_t seed_;
};

}  // namespace

std::unique_ptr<DemSource> generate_fbm(int size, uint32_t seed) {
  const int cells = size - 1;
  if (size < 3 || size > 16385 || (cells & (cells - 1)) != 0)
    throw DemError("generated DEM size " + std::to_string(size) +
                   ": must be 2^k + 1 with 1 <= k <= 14 (3, 5, ..., 4097, ..., 16385)");
  return std::make_unique<FbmDem>(size, seed);
}

}  // namespace terrain
