// gpu/sorted_samples.cpp: the merged order against std::sort of the same samples, over a
// sequence that replaces some slots a frame as temporal reuse does, with ties, zeros of both
// signs, infinities, a NaN and a change of count on the way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "gpu/sorted_samples.hpp"

namespace {

std::vector<double> sorted_copy(const std::vector<double>& v) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return s;
}

// Equal as ordered values (a -0 and a +0 may trade places: they compare equal).
void expect_same_order(std::span<const double> got, const std::vector<double>& want, int frame) {
  ASSERT_EQ(got.size(), want.size()) << "frame " << frame;
  for (size_t i = 0; i < want.size(); ++i) {
    if (std::isnan(want[i])) continue;
    ASSERT_EQ(got[i], want[i]) << "frame " << frame << ", rank " << i;
  }
}

TEST(SortedSamples, MergesReplacedSlotsIntoTheKeptOrder) {
  std::mt19937 rng(7);
  // Few distinct values, so that ties are many, and the specials among them.
  const double specials[] = {0.0, -0.0, std::numeric_limits<double>::infinity(), 1e-30, 5e4};
  std::uniform_int_distribution<int> level(0, 40);
  std::uniform_int_distribution<int> special(0, 9);
  auto draw = [&] {
    const int s = special(rng);
    return s < 5 ? specials[s] : std::ldexp(1.0, level(rng) - 20);
  };
  tonemap::gpu::SortedSamples sorted;
  std::vector<double> slots(2048);
  for (double& v : slots) v = draw();
  size_t cursor = 0;
  for (int frame = 0; frame < 40; ++frame) {
    if (frame == 20) slots.resize(1024);  // a new count
    const size_t fresh = frame % 10 == 5 ? slots.size() : slots.size() / 8;
    for (size_t k = 0; k < fresh; ++k) slots[(cursor + k) % slots.size()] = draw();
    cursor += fresh;
    expect_same_order(sorted.update(slots), sorted_copy(slots), frame);
  }
}

TEST(SortedSamples, ANanSortsAllAgainBeforeAndAfter) {
  tonemap::gpu::SortedSamples sorted;
  std::vector<double> slots = {3, 1, 2, 5, 4, 6, 8, 7};
  expect_same_order(sorted.update(slots), sorted_copy(slots), 0);
  slots[2] = std::nan("");
  EXPECT_EQ(sorted.update(slots).size(), slots.size());
  slots[2] = 0.5;
  slots[5] = 9;
  expect_same_order(sorted.update(slots), sorted_copy(slots), 2);
  slots[0] = 10;
  expect_same_order(sorted.update(slots), sorted_copy(slots), 3);
}

}  // namespace
