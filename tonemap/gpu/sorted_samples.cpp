#include "gpu/sorted_samples.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace tonemap::gpu {

void SortedSamples::sort_all(std::span<const double> samples, bool ordered) {
  slots_.assign(samples.begin(), samples.end());
  sorted_ = slots_;
  std::sort(sorted_.begin(), sorted_.end());
  ordered_ = ordered;
}

std::span<const double> SortedSamples::update(std::span<const double> samples) {
  // A NaN has no place in the order (std::sort leaves it somewhere): no merging from or into
  // such a set.
  const bool ordered =
      std::none_of(samples.begin(), samples.end(), [](double v) { return std::isnan(v); });
  if (samples.size() != slots_.size() || !ordered || !ordered_) {
    sort_all(samples, ordered);
    return sorted_;
  }
  removed_.clear();
  added_.clear();
  for (size_t i = 0; i < samples.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(samples[i]) == std::bit_cast<std::uint64_t>(slots_[i]))
      continue;
    removed_.push_back(slots_[i]);
    added_.push_back(samples[i]);
    slots_[i] = samples[i];
  }
  if (added_.empty()) return sorted_;
  if (2 * added_.size() > samples.size()) {
    sort_all(samples, true);
    return sorted_;
  }
  std::sort(removed_.begin(), removed_.end());
  std::sort(added_.begin(), added_.end());
  // The kept order less the replaced values (each once: equal values are interchangeable).
  kept_.clear();
  size_t r = 0;
  for (double v : sorted_) {
    if (r < removed_.size() && !(removed_[r] < v) && !(v < removed_[r])) {
      ++r;
      continue;
    }
    kept_.push_back(v);
  }
  if (r != removed_.size()) {  // cannot happen while sorted_ is slots_ in order
    sort_all(samples, true);
    return sorted_;
  }
  sorted_.resize(kept_.size() + added_.size());
  std::merge(kept_.begin(), kept_.end(), added_.begin(), added_.end(), sorted_.begin());
  return sorted_;
}

}  // namespace tonemap::gpu
