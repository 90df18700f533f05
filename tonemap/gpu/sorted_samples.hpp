// The sampled operator's samples in ascending order from frame to frame, for the fit's
// quantiles (tonemap::fit_sorted_operator_curve). With temporal reuse a frame draws 1/8 of the
// slots anew: those are sorted and merged into the kept order, O(N + k log k) instead of a sort
// of all N (0.85 ms of the frame thread's 1.9 ms for 16384 samples; docs/operators.md, "Cost on
// the GPU").
#pragma once

#include <span>
#include <vector>

namespace tonemap::gpu {

class SortedSamples {
 public:
  // `samples` slot by slot; a slot whose value is bit for bit the previous call's is taken as
  // kept. Returns the same values in ascending order: the multiset std::sort gives, whatever
  // the history (a new count, or more than half the slots new, sorts all again).
  std::span<const double> update(std::span<const double> samples);

 private:
  void sort_all(std::span<const double> samples, bool ordered);

  std::vector<double> slots_;                   // the previous call's samples, slot by slot
  std::vector<double> sorted_;                  // the same, ascending
  bool ordered_ = false;                        // sorted_ is slots_ in order (no NaN among them)
  std::vector<double> removed_, added_, kept_;  // scratch
};

}  // namespace tonemap::gpu
