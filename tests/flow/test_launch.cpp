// Tests of the launcher (flow/launch.hpp): every index of a box visited exactly once, on one thread
// and with the OpenMP split (boxes above parallel_worth), and the reductions against closed forms.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "flow/launch.hpp"

using namespace fast::flow;

namespace {

// Boxes reaching into ghosts: small (serial) and large (threaded).
const Box small_box{{-1, 0, -1}, {5, 4, 3}};
const Box large_box{{-1, -1, 0}, {64, 33, 20}};

}  // namespace

TEST(Launch, ForEachVisitsEveryIndexOnce) {
  for (const Box& b : {small_box, large_box}) {
    const int nx = b.hi[0] - b.lo[0], ny = b.hi[1] - b.lo[1], nz = b.hi[2] - b.lo[2];
    std::vector<std::atomic<int>> hits(static_cast<std::size_t>(nx) * ny * nz);
    for_each(b, [&](int i, int j, int k) {
      ++hits[static_cast<std::size_t>((i - b.lo[0]) + nx * ((j - b.lo[1]) + ny * (k - b.lo[2])))];
    });
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
  }
  EXPECT_GT(large_box.size(), 32768);  // the threaded path is the one tested
}

TEST(Launch, ForEachRowHandsWholeRows) {
  std::atomic<long long> cells{0};
  for_each_row(large_box, [&](int, int, int i0, int i1) {
    EXPECT_EQ(i0, large_box.lo[0]);
    EXPECT_EQ(i1, large_box.hi[0]);
    cells += i1 - i0;
  });
  EXPECT_EQ(cells.load(), large_box.size());
}

TEST(Launch, ReductionsMatchClosedForms) {
  for (const Box& b : {small_box, large_box}) {
    EXPECT_EQ(reduce_sum(b, [](int, int, int) { return 1.0; }), static_cast<double>(b.size()));
    // Σ i over the box = (number of (j, k) pairs) × Σ_{i=lo}^{hi-1} i
    const double rows = 1.0 * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]);
    const double sum_i = 0.5 * (b.hi[0] - b.lo[0]) * (b.lo[0] + b.hi[0] - 1);
    EXPECT_DOUBLE_EQ(reduce_sum(b, [](int i, int, int) { return double(i); }), rows * sum_i);
    EXPECT_EQ(reduce_max(
                  b, [](int i, int j, int k) { return double(i + 2 * j + 3 * k); }, -1e300),
              double(b.hi[0] - 1 + 2 * (b.hi[1] - 1) + 3 * (b.hi[2] - 1)));
  }
}

TEST(Launch, EmptyBoxCallsNothing) {
  const Box empty{{0, 0, 0}, {4, 0, 3}};
  int calls = 0;
  for_each(empty, [&](int, int, int) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(reduce_sum(empty, [](int, int, int) { return 1.0; }), 0.0);
  EXPECT_EQ(reduce_max(
                empty, [](int, int, int) { return 1.0; }, -2.0),
            -2.0);
}
