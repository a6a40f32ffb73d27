#pragma once
// The one launcher of the solver's loops over cells. Drivers hand it an index
// box (local indices of this rank's block, ghosts allowed) and a kernel; OpenMP threads share the
// (k, j) rows out statically today, and a GPU back end implements the same three calls.
//   for_each(box, f)       f(i, j, k) for every index of the box
//   for_each_row(box, f)   f(j, k, i_lo, i_hi) once per row, for kernels that vectorise along i
//   reduce_sum / reduce_max over a box: this rank's partial result (the Block's Reducer combines
//                          the ranks'); the same static split of rows, so sums are reproducible
// Boxes of fewer cells than parallel_worth() run on the calling thread.

#include <algorithm>

#include "flow/field.hpp"

namespace fast::flow {

template <class F>
void for_each_row(const Box& b, F&& f) {
  if (b.size() == 0) return;
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(b.size()))
  for (int k = b.lo[2]; k < b.hi[2]; ++k)
    for (int j = b.lo[1]; j < b.hi[1]; ++j) f(j, k, b.lo[0], b.hi[0]);
}

template <class F>
void for_each(const Box& b, F&& f) {
  for_each_row(b, [&](int j, int k, int i0, int i1) {
    for (int i = i0; i < i1; ++i) f(i, j, k);
  });
}

// Σ f(i, j, k) over the box (this rank's part).
template <class F>
double reduce_sum(const Box& b, F&& f) {
  double s = 0.0;
  if (b.size() == 0) return s;
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(b.size())) reduction(+ : s)
  for (int k = b.lo[2]; k < b.hi[2]; ++k)
    for (int j = b.lo[1]; j < b.hi[1]; ++j)
      for (int i = b.lo[0]; i < b.hi[0]; ++i) s += f(i, j, k);
  return s;
}

// max(init, max f(i, j, k)) over the box (this rank's part).
template <class F>
double reduce_max(const Box& b, F&& f, double init = 0.0) {
  double m = init;
  if (b.size() == 0) return m;
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(b.size())) reduction(max : m)
  for (int k = b.lo[2]; k < b.hi[2]; ++k)
    for (int j = b.lo[1]; j < b.hi[1]; ++j)
      for (int i = b.lo[0]; i < b.hi[0]; ++i) m = std::max(m, f(i, j, k));
  return m;
}

}  // namespace fast::flow
