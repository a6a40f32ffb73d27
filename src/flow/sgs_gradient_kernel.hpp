#pragma once
// Cell-centred velocity gradients of the staggered field for the whole grid at once — the fast path
// behind the subgrid models (sgs_models.hpp), which evaluate them three times per time step.
//
// Same discrete gradient as the point function cell_gradient() (sgs_models.hpp), which stays the
// reference for tests and the visualization fields:
//   ∂u_d/∂x_d  = (u_d(c) − u_d(c − e_d)) / w_d     (difference across the cell; face −1 wraps to
//                n−1 on a periodic axis)
//   ∂u_j/∂x_i  = (ū_j(hi) − ū_j(lo)) / (x_hi − x_lo), ū_j the cell-centred u_j, hi/lo the
//                neighbouring cells along i — wrapped on a periodic axis, the cell itself at a
//                non-periodic domain edge (one-sided), and 0 on an axis of one cell.
// The work is split into two kernels over k-planes: (1) the cell-centred velocities into three
// nx·ny·nz arrays (24 B per cell, held by the kernel object), (2) the tensor of any cell from them
// and the faces, with the neighbour indices and inverse distances of every axis precomputed from
// the grid once (its speed against cell_gradient(): docs/performance.md).

#include <array>
#include <cstddef>
#include <vector>

#include "flow/field.hpp"
#include "flow/grid.hpp"
#include "flow/sgs_vreman.hpp"

namespace fast::flow {

class CellGradientKernel {
 public:
  // Neighbour tables of `grid` (its cell counts and periodicity; the grid is not kept).
  explicit CellGradientKernel(const Grid& grid);

  // Kernel 1: the cell-centred velocities of `u` (m/s) of every interior cell (OpenMP over k-planes
  // when `parallel`); call it whenever `u` changed, before gradient().
  void load(const Grid& grid, const VelocityField& u, bool parallel = true);

  // Kernel 2: α_ij = ∂u_j/∂x_i at interior cell (i, j, k) (1/s), from the faces of `u` and the centre
  // velocities of the last load(u).
  GradientTensor gradient(const VelocityField& u, int i, int j, int k) const {
    GradientTensor a;
    const int ii[3] = {i, j, k};
    // diagonal: across the cell
    for (int d = 0; d < 3; ++d) {
      int lo[3] = {i, j, k};
      lo[d] = low_face_[d][static_cast<std::size_t>(ii[d])];
      a[d][d] = (u[d](i, j, k) - u[d](lo[0], lo[1], lo[2])) * inv_width_[d][static_cast<std::size_t>(ii[d])];
    }
    const std::size_t c = cell(i, j, k);
    for (int di = 0; di < 3; ++di) {
      const std::size_t p = static_cast<std::size_t>(ii[di]);
      const std::ptrdiff_t hi = hi_step_[di][p], lo = lo_step_[di][p];
      const double inv = inv_dist_[di][p];
      for (int dj = 0; dj < 3; ++dj) {
        if (dj == di) continue;
        const double* uc = centre_[dj].data();
        a[di][dj] = (uc[c + hi] - uc[c + lo]) * inv;
      }
    }
    if (has_offset_)
      for (int di = 0; di < 3; ++di)
        for (int dj = 0; dj < 3; ++dj) a[di][dj] += offset_[di][dj];
    return a;
  }

  // A constant tensor added to every gradient (1/s): the rotation of a turning frame.
  void set_offset(const GradientTensor& w) {
    offset_ = w;
    has_offset_ = false;
    for (const auto& row : w)
      for (double x : row) has_offset_ = has_offset_ || x != 0.0;
  }

  // Whether the tables were built for a grid of this shape.
  bool fits(const Grid& g) const {
    return nx_ == static_cast<std::size_t>(g.n(0)) && ny_ == static_cast<std::size_t>(g.n(1)) &&
           nz_ == static_cast<std::size_t>(g.n(2));
  }

  std::size_t cell(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + nx_ * (static_cast<std::size_t>(j) + ny_ * static_cast<std::size_t>(k));
  }

 private:
  std::size_t nx_ = 0, ny_ = 0, nz_ = 0;
  std::array<std::vector<int>, 3> low_face_;            // per axis and cell: index of the low face (−1 or n−1 at 0)
  std::array<std::vector<double>, 3> inv_width_;        // 1 / w, 1/m
  std::array<std::vector<std::ptrdiff_t>, 3> lo_step_;  // flat-index offset to the lower neighbour cell
  std::array<std::vector<std::ptrdiff_t>, 3> hi_step_;  // ... to the upper one
  std::array<std::vector<double>, 3> inv_dist_;         // 1 / (x_hi − x_lo), 0 on an axis of one cell
  std::array<std::vector<double>, 3> centre_;           // cell-centred u, v, w (nx·ny·nz each), m/s
  GradientTensor offset_{};
  bool has_offset_ = false;
};

}  // namespace fast::flow
