#include "tonemap/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "reference/hash.hpp"
#include "tonemap/text_values.hpp"

namespace tonemap::sampling {

namespace {

double unit(std::uint32_t h) {
  return (h >> 8) * (1.0 / 16777216.0);
}  // [0, 1), 24 bits

// The mean of luminance over [x0, x1) x [y0, y1).
double box_mean(const Plane& l, int x0, int x1, int y0, int y1) {
  double sum = 0.0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) sum += l.at(x, y);
  }
  return sum / (static_cast<double>(x1 - x0) * (y1 - y0));
}

}  // namespace

Strategy strategy_named(std::string_view word) {
  if (word == "exact") return Strategy::Exact;
  if (word == "halton") return Strategy::Halton;
  if (word == "downsample") return Strategy::Downsample;
  if (word == "random") return Strategy::Random;
  throw ParameterError(quoted(word) +
                       " is not a sampling strategy; expected exact, halton, "
                       "downsample or random");
}

std::string_view strategy_name(Strategy strategy) {
  switch (strategy) {
    case Strategy::Exact:
      return "exact";
    case Strategy::Halton:
      return "halton";
    case Strategy::Downsample:
      return "downsample";
    case Strategy::Random:
      return "random";
  }
  return "exact";
}

void SamplingParams::validate() const {
  if (samples < kMinSamples || samples > kMaxSamples) {
    throw ParameterError("--samples: " + std::to_string(samples) +
                         " is invalid (out of range; expected an integer from " +
                         std::to_string(kMinSamples) + " to " + std::to_string(kMaxSamples) + ")");
  }
  if (!(refresh > 0 && refresh <= 1)) {
    throw ParameterError("--sample-refresh: " + shortest(refresh) +
                         " is invalid (out of range; expected a number in (0, 1])");
  }
  if (filter_radius < 0 || filter_radius > 16) {
    throw ParameterError("--sample-filter: " + std::to_string(filter_radius) +
                         " is invalid (out of range; expected an integer from 0 to 16)");
  }
}

double halton(std::uint64_t index, unsigned base) {
  double result = 0.0, f = 1.0;
  while (index > 0) {
    f /= base;
    result += f * static_cast<double>(index % base);
    index /= base;
  }
  return result;
}

Grid sample_grid(int width, int height, int n) {
  Grid g;
  if (width <= 0 || height <= 0) return g;
  const double aspect = static_cast<double>(width) / height;
  g.columns = std::clamp(static_cast<int>(std::lround(std::sqrt(n * aspect))), 1, width);
  g.rows = std::clamp(static_cast<int>(std::lround(static_cast<double>(n) / g.columns)), 1, height);
  return g;
}

Sampler::Sampler(const SamplingParams& params) : params_(params) {
  params_.validate();
}

SampleRect Sampler::slot_rect(size_t slot) {
  const int w = width_, h = height_;
  switch (params_.strategy) {
    case Strategy::Halton: {
      const std::uint64_t i = next_halton_++;
      const int x = std::min(w - 1, static_cast<int>(halton(i, 2) * w));
      const int y = std::min(h - 1, static_cast<int>(halton(i, 3) * h));
      return {x, y, x + 1, y + 1};
    }
    case Strategy::Downsample: {
      const int cx = static_cast<int>(slot % grid_.columns),
                cy = static_cast<int>(slot / grid_.columns);
      const auto edge = [](int i, int cells, int side) {
        return static_cast<int>(static_cast<long long>(i) * side / cells);
      };
      return {edge(cx, grid_.columns, w), edge(cy, grid_.rows, h), edge(cx + 1, grid_.columns, w),
              edge(cy + 1, grid_.rows, h)};
    }
    case Strategy::Random: {
      const int cx = static_cast<int>(slot % grid_.columns),
                cy = static_cast<int>(slot / grid_.columns);
      const std::uint32_t g = generation_[slot]++;
      const std::uint32_t hx =
          hash32(params_.seed ^ hash32(static_cast<std::uint32_t>(slot) ^ hash32(g * 2U)));
      const std::uint32_t hy =
          hash32(params_.seed ^ hash32(static_cast<std::uint32_t>(slot) ^ hash32(g * 2U + 1U)));
      const double cell_w = static_cast<double>(w) / grid_.columns;
      const double cell_h = static_cast<double>(h) / grid_.rows;
      const int x = std::min(w - 1, static_cast<int>((cx + unit(hx)) * cell_w));
      const int y = std::min(h - 1, static_cast<int>((cy + unit(hy)) * cell_h));
      const int r = params_.filter_radius;
      return {std::max(0, x - r), std::max(0, y - r), std::min(w, x + r + 1),
              std::min(h, y + r + 1)};
    }
    case Strategy::Exact:
      break;
  }
  return {};
}

const Sampler::Plan& Sampler::plan(int width, int height, bool reset) {
  plan_.rects.clear();
  plan_.first = 0;
  if (params_.strategy == Strategy::Exact || width <= 0 || height <= 0) {
    plan_.slots = 0;
    return plan_;
  }
  const bool resized = width != width_ || height != height_;
  if (reset || resized || plan_.slots == 0) {
    width_ = width;
    height_ = height;
    grid_ = sample_grid(width, height, params_.samples);
    const size_t n = params_.strategy == Strategy::Halton
                         ? static_cast<size_t>(params_.samples)
                         : static_cast<size_t>(grid_.columns) * grid_.rows;
    plan_.slots = n;
    generation_.assign(n, 0);
    next_halton_ = 1;
    cursor_ = 0;
    for (size_t i = 0; i < n; ++i) plan_.rects.push_back(slot_rect(i));
    return plan_;
  }
  const size_t n = plan_.slots;
  const size_t fresh = std::min(n, static_cast<size_t>(std::ceil(params_.refresh * n)));
  plan_.first = cursor_;
  for (size_t k = 0; k < fresh; ++k) {
    plan_.rects.push_back(slot_rect(cursor_));
    cursor_ = (cursor_ + 1) % n;
  }
  return plan_;
}

std::span<const double> Sampler::draw(const Plane& l, bool reset) {
  drawn_ = 0;
  if (l.empty()) {
    values_.clear();
    plan_.slots = 0;
    return values_;
  }
  if (params_.strategy == Strategy::Exact) {
    drawn_ = l.data.size();
    return l.data;
  }
  const Plan& p = plan(l.width, l.height, reset);
  values_.resize(p.slots);
  for (size_t k = 0; k < p.rects.size(); ++k) {
    const SampleRect& r = p.rects[k];
    values_[(p.first + k) % p.slots] = box_mean(l, r.x0, r.x1, r.y0, r.y1);
  }
  drawn_ = p.rects.size();
  return values_;
}

}  // namespace tonemap::sampling
