// The pre-lit texture: a height and slope colour ramp (or a user's image, bilinear per cell,
// optionally lit) under Lambert light from the sun, dyadic Lanczos mipmaps, DXT1 by libsquish.
// Each tile computes its texels with a margin from the neighbouring tiles' samples, so its first
// kSeamlessLevels mip levels are those of the whole DEM's texture (no seams) while tiles stay
// independent; coarser levels clamp at their edge.
#include "terrain/texture.hpp"

#include <squish.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace terrain {
namespace {

struct Stop {
  float metres, r, g, b;
};
// Display colours by height: sea floor to coast, lowland green, hills, rock, snow.
constexpr Stop kRamp[] = {{-4000, 10, 30, 90},   {-1, 40, 90, 160},    {0, 70, 120, 60},
                          {300, 110, 140, 70},   {1000, 150, 130, 90}, {2000, 130, 120, 110},
                          {3000, 200, 200, 200}, {4500, 250, 250, 250}};
constexpr float kRock[3] = {120, 110, 100};

std::array<float, 3> ramp(float h) {
  if (h <= kRamp[0].metres) return {kRamp[0].r, kRamp[0].g, kRamp[0].b};
  for (size_t k = 1; k < std::size(kRamp); ++k)
    if (h <= kRamp[k].metres) {
      const Stop &a = kRamp[k - 1], &b = kRamp[k];
      const float t = (h - a.metres) / (b.metres - a.metres);
      return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
    }
  const Stop& l = kRamp[std::size(kRamp) - 1];
  return {l.r, l.g, l.b};
}

double sinc(double x) {
  return x == 0 ? 1 : std::sin(M_PI * x) / (M_PI * x);
}

}  // namespace

namespace {

struct Sun {
  double x, y, z;  // towards the sun: x east, y north, z up
  explicit Sun(const TextureOptions& o) {
    const double az = o.sun_azimuth * M_PI / 180, el = o.sun_elevation * M_PI / 180;
    x = std::sin(az) * std::cos(el);
    y = std::cos(az) * std::cos(el);
    z = std::sin(el);
  }
};

struct Normal {
  double nx, ny, nz, len;
};

Normal normal(const float h[4], double sx, double sy) {
  // Rows run south: the normal of z(x east, y north) is (−dz/dx, −dz/dy, 1).
  const double dzdx = (h[1] + h[3] - h[0] - h[2]) / (2 * sx);
  const double dzdy_south = (h[2] + h[3] - h[0] - h[1]) / (2 * sy);
  const double nx = -dzdx, ny = dzdy_south, nz = 1;
  return {nx, ny, nz, std::sqrt(nx * nx + ny * ny + nz * nz)};
}

// Lambert with a 0.3 ambient floor, so that slopes facing away stay readable.
float light(const Normal& n, const Sun& sun) {
  const double lambert = std::max(0.0, (n.nx * sun.x + n.ny * sun.y + n.nz * sun.z) / n.len);
  return static_cast<float>(0.3 + 0.7 * lambert);
}

std::array<float, 3> shade(const float h[4], double sx, double sy, const Sun& sun) {
  const Normal n = normal(h, sx, sy);
  const float lit = light(n, sun);
  const double slope_deg = std::acos(n.nz / n.len) * 180 / M_PI;
  const float rock = static_cast<float>(std::clamp((slope_deg - 30) / 20, 0.0, 1.0));
  const std::array<float, 3> c = ramp(0.25f * (h[0] + h[1] + h[2] + h[3]));
  std::array<float, 3> out;
  for (int k = 0; k < 3; ++k) out[k] = lit * (c[k] + rock * (kRock[k] - c[k]));
  return out;
}

}  // namespace

std::array<float, 3> shade_cell(const float h[4], double sx, double sy, const TextureOptions& o) {
  return shade(h, sx, sy, Sun(o));
}

void check_colour_image(const ColourImage& image, int dem_width, int dem_height) {
  const std::string& name = image.name;
  if (image.rgb.size() !=
      static_cast<size_t>(std::max(0, image.width)) * std::max(0, image.height) * 3)
    throw std::runtime_error(name + ": the texture image's pixels do not match its size");
  if (image.width < 2 || image.height < 2)
    throw std::runtime_error(name + ": the texture image is " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " pixels; at least 2x2 are needed");
  const double image_aspect = static_cast<double>(image.width) / image.height;
  const double grid_aspect = static_cast<double>(dem_width - 1) / (dem_height - 1);
  if (std::abs(image_aspect / grid_aspect - 1) > kImageAspectTolerance) {
    char text[200];
    std::snprintf(text, sizeof text,
                  ": the texture image's aspect %dx%d (%.4f) differs from the DEM's %dx%d cells "
                  "(%.4f) by more than %g%%",
                  image.width, image.height, image_aspect, dem_width - 1, dem_height - 1,
                  grid_aspect, kImageAspectTolerance * 100);
    throw std::runtime_error(name + text);
  }
}

std::array<float, 3> image_cell(const ColourImage& im, int cells_x, int cells_y, int cx, int cy) {
  // Pixel centres sit at (i + 0.5)·w/cells_x in cell units: the image spans the grid exactly.
  const double px = std::clamp((cx + 0.5) * im.width / cells_x - 0.5, 0.0, im.width - 1.0);
  const double py = std::clamp((cy + 0.5) * im.height / cells_y - 0.5, 0.0, im.height - 1.0);
  const int x0 = std::min(static_cast<int>(px), im.width - 2),
            y0 = std::min(static_cast<int>(py), im.height - 2);
  const double fx = px - x0, fy = py - y0;
  const auto at = [&](int x, int y, int c) {
    return static_cast<double>(im.rgb[(static_cast<size_t>(y) * im.width + x) * 3 + c]);
  };
  std::array<float, 3> out;
  for (int c = 0; c < 3; ++c)
    out[c] = static_cast<float>((1 - fy) * ((1 - fx) * at(x0, y0, c) + fx * at(x0 + 1, y0, c)) +
                                fy * ((1 - fx) * at(x0, y0 + 1, c) + fx * at(x0 + 1, y0 + 1, c)));
  return out;
}

TextureLevel prelit_level0(const DemSource& source, int tile_x, int tile_y, double height_scale,
                           std::optional<float> nodata, float fill, double sx, double sy,
                           const TextureOptions& o) {
  const int m = kTextureMargin, n = kTextureSize + 1 + 2 * m;  // samples a side
  const int x0 = tile_x * kTextureSize - m, y0 = tile_y * kTextureSize - m;
  // The DEM's part of the window, read once, then clamped to the DEM's edges.
  const int rx0 = std::clamp(x0, 0, source.width() - 1),
            ry0 = std::clamp(y0, 0, source.height() - 1);
  const int rx1 = std::clamp(x0 + n - 1, 0, source.width() - 1),
            ry1 = std::clamp(y0 + n - 1, 0, source.height() - 1);
  const int rw = rx1 - rx0 + 1, rh = ry1 - ry0 + 1;
  std::vector<float> window(static_cast<size_t>(rw) * rh);
  source.read(rx0, ry0, rw, rh, window.data());
  const bool nan_nodata = nodata && std::isnan(*nodata);
  std::vector<float> h(static_cast<size_t>(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int sxi = std::clamp(x0 + x, rx0, rx1) - rx0, syi = std::clamp(y0 + y, ry0, ry1) - ry0;
      float v = window[static_cast<size_t>(syi) * rw + sxi];
      if (nodata && (v == *nodata || (nan_nodata && std::isnan(v)))) v = fill;
      h[static_cast<size_t>(y) * n + x] = static_cast<float>(v * height_scale);
    }
  const Sun sun(o);
  TextureLevel t;
  t.size = kTextureSize;
  t.margin = m;
  const int w = n - 1;
  t.rgb.resize(static_cast<size_t>(w) * w * 3);
  for (int y = 0; y < w; ++y)
    for (int x = 0; x < w; ++x) {
      const float c[4] = {h[static_cast<size_t>(y) * n + x], h[static_cast<size_t>(y) * n + x + 1],
                          h[static_cast<size_t>(y + 1) * n + x],
                          h[static_cast<size_t>(y + 1) * n + x + 1]};
      std::array<float, 3> rgb;
      if (o.image) {
        // Cells beyond the DEM take the edge's colour, as its samples clamp for the mesh.
        const int cx = std::clamp(x0 + x, 0, source.width() - 2),
                  cy = std::clamp(y0 + y, 0, source.height() - 2);
        rgb = image_cell(*o.image, source.width() - 1, source.height() - 1, cx, cy);
        if (o.image_lighting) {
          const float l = light(normal(c, sx, sy), sun);
          for (float& v : rgb) v *= l;
        }
      } else {
        rgb = shade(c, sx, sy, sun);
      }
      std::copy(rgb.begin(), rgb.end(), &t.rgb[(static_cast<size_t>(y) * w + x) * 3]);
    }
  return t;
}

std::array<double, 8> lanczos_weights() {
  std::array<double, 8> w;
  double sum = 0;
  for (int t = 0; t < 8; ++t) {
    const double d = (t - 3.5) / 2;  // input texel 2k + t − 3 against output centre 2k + 1
    w[t] = sinc(d) * sinc(d / 2);
    sum += w[t];
  }
  for (double& v : w) v /= sum;
  return w;
}

TextureLevel lanczos_half(const TextureLevel& in) {
  static const std::array<double, 8> w = lanczos_weights();
  TextureLevel out;
  out.size = in.size / 2;
  out.margin = std::max(0, (in.margin - 4) / 2);
  const int wi = in.size + 2 * in.margin, wo = out.size + 2 * out.margin;
  auto clamp_in = [&](int tile_texel) { return std::clamp(tile_texel + in.margin, 0, wi - 1); };
  // Horizontal pass (rows of the input, columns of the output), then vertical.
  std::vector<float> mid(static_cast<size_t>(wi) * wo * 3);
  for (int y = 0; y < wi; ++y)
    for (int xo = 0; xo < wo; ++xo) {
      const int k = xo - out.margin;
      double acc[3] = {0, 0, 0};
      for (int t = 0; t < 8; ++t) {
        const float* p = &in.rgb[(static_cast<size_t>(y) * wi + clamp_in(2 * k + t - 3)) * 3];
        for (int c = 0; c < 3; ++c) acc[c] += w[t] * p[c];
      }
      for (int c = 0; c < 3; ++c)
        mid[(static_cast<size_t>(y) * wo + xo) * 3 + c] = static_cast<float>(acc[c]);
    }
  out.rgb.resize(static_cast<size_t>(wo) * wo * 3);
  for (int yo = 0; yo < wo; ++yo) {
    const int k = yo - out.margin;
    for (int x = 0; x < wo; ++x) {
      double acc[3] = {0, 0, 0};
      for (int t = 0; t < 8; ++t) {
        const float* p = &mid[(static_cast<size_t>(clamp_in(2 * k + t - 3)) * wo + x) * 3];
        for (int c = 0; c < 3; ++c) acc[c] += w[t] * p[c];
      }
      for (int c = 0; c < 3; ++c)
        out.rgb[(static_cast<size_t>(yo) * wo + x) * 3 + c] = static_cast<float>(acc[c]);
    }
  }
  return out;
}

size_t dxt1_level_bytes(int level) {
  const int s = kTextureSize >> level;
  return static_cast<size_t>(squish::GetStorageRequirements(s, s, squish::kDxt1));
}

std::vector<uint8_t> dxt1_mip_chain(const TextureLevel& level0, const TextureOptions& o) {
  std::vector<uint8_t> out;
  const int flags =
      squish::kDxt1 | (o.cluster_fit ? squish::kColourClusterFit : squish::kColourRangeFit);
  TextureLevel level = level0;
  for (int m = 0; m < kTextureLevels; ++m) {
    if (m > 0) level = lanczos_half(level);
    const int s = level.size;
    std::vector<uint8_t> rgba(static_cast<size_t>(s) * s * 4);
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) {
        uint8_t* p = &rgba[(static_cast<size_t>(y) * s + x) * 4];
        for (int c = 0; c < 3; ++c)
          p[c] = static_cast<uint8_t>(std::lround(std::clamp(level.at(x, y, c), 0.0f, 255.0f)));
        p[3] = 255;
      }
    const size_t at = out.size();
    out.resize(at + dxt1_level_bytes(m));
    squish::CompressImage(rgba.data(), s, s, out.data() + at, flags);
  }
  return out;
}

}  // namespace terrain
