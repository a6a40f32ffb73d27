#pragma once
// Cell-centred velocity gradients of the staggered field over this rank's block at once — the fast
// path behind the subgrid models (sgs_models.hpp), which evaluate them three times per time step.
//
// Same discrete gradient as the point function cell_gradient() (sgs_models.hpp), which stays the
// reference for tests and the visualization fields:
//   ∂u_d/∂x_d  = (u_d(c) − u_d(c − e_d)) / w_d     (difference across the cell; face −1 wraps to
//                n−1 on a periodic axis of one rank, is the neighbour's face on a split one)
//   ∂u_j/∂x_i  = (ū_j(hi) − ū_j(lo)) / (x_hi − x_lo), ū_j the cell-centred u_j, hi/lo the
//                neighbouring cells along i — the periodic image or another block's cell across a
//                block face, the cell itself at a bounded domain face (one-sided), and 0 on an
//                axis of one cell.
// The work is split into two kernels: (1) the cell-centred velocities into three ghosted fields of
// the block (24 B per cell) whose halos are then exchanged (exchange_halos: periodic copies on one
// rank, neighbour messages on many; collective), (2) the tensor of any interior cell from them and
// the faces, with the neighbour steps and inverse distances of every axis precomputed from the
// block once (its speed against cell_gradient(): docs/performance.md).

#include <array>
#include <cstddef>
#include <vector>

#include "flow/block.hpp"
#include "flow/field.hpp"
#include "flow/sgs_vreman.hpp"

namespace fast::flow {

class CellGradientKernel {
 public:
  // Neighbour tables of `block` (its cells, periodicity, neighbours and metrics; the block is not kept).
  explicit CellGradientKernel(const Block& block);

  // Kernel 1: the cell-centred velocities of `u` (m/s, ghosts valid) of every interior cell (OpenMP
  // over k-planes when `parallel`), then their halos; call it whenever `u` changed, before
  // gradient(). Collective over the block's ranks.
  void load(const Block& block, const VelocityField& u, bool parallel = true);

  // Kernel 2: α_ij = ∂u_j/∂x_i at interior cell (i, j, k) of the block (1/s), from the faces of `u`
  // and the centre velocities of the last load(u).
  GradientTensor gradient(const VelocityField& u, int i, int j, int k) const {
    GradientTensor a;
    const int ii[3] = {i, j, k};
    // diagonal: across the cell
    for (int d = 0; d < 3; ++d) {
      int lo[3] = {i, j, k};
      lo[d] = low_face_[d][static_cast<std::size_t>(ii[d])];
      a[d][d] = (u[d](i, j, k) - u[d](lo[0], lo[1], lo[2])) * inv_width_[d][static_cast<std::size_t>(ii[d])];
    }
    const std::ptrdiff_t c = centre_[0].view().offset(i, j, k);
    for (int di = 0; di < 3; ++di) {
      const std::size_t p = static_cast<std::size_t>(ii[di]);
      const std::ptrdiff_t hi = hi_step_[di][p], lo = lo_step_[di][p];
      const double inv = inv_dist_[di][p];
      for (int dj = 0; dj < 3; ++dj) {
        if (dj == di) continue;
        const double* uc = centre_[dj].view().p;
        a[di][dj] = (uc[c + hi] - uc[c + lo]) * inv;
      }
    }
    if (has_offset_)
      for (int di = 0; di < 3; ++di)
        for (int dj = 0; dj < 3; ++dj) a[di][dj] += offset_[di][dj];
    return a;
  }

  // Kernel 2 along a row: out[i] = gradient(u, i, j, k) for every cell i of row (j, k), bitwise the
  // same values, with the row's y and z neighbours looked up once (the subgrid models' fast path).
  void gradient_row(const VelocityField& u, int j, int k, GradientTensor* out) const {
    const int nx = local_[0];
    const ConstFieldView fu = u[0].view(), fv = u[1].view(), fw = u[2].view();
    const double* u0 = fu.p + fu.offset(0, j, k);
    const double* u1 = fv.p + fv.offset(0, j, k);
    const double* u2 = fw.p + fw.offset(0, j, k);
    const double* u1_low = fv.p + fv.offset(0, low_face_[1][static_cast<std::size_t>(j)], k);
    const double* u2_low = fw.p + fw.offset(0, j, low_face_[2][static_cast<std::size_t>(k)]);
    const double iwy = inv_width_[1][static_cast<std::size_t>(j)], iwz = inv_width_[2][static_cast<std::size_t>(k)];
    const std::ptrdiff_t c0 = centre_[0].view().offset(0, j, k);
    const double* cu = centre_[0].view().p + c0;
    const double* cv = centre_[1].view().p + c0;
    const double* cw = centre_[2].view().p + c0;
    const std::ptrdiff_t hy = hi_step_[1][static_cast<std::size_t>(j)], ly = lo_step_[1][static_cast<std::size_t>(j)];
    const std::ptrdiff_t hz = hi_step_[2][static_cast<std::size_t>(k)], lz = lo_step_[2][static_cast<std::size_t>(k)];
    const double idy = inv_dist_[1][static_cast<std::size_t>(j)], idz = inv_dist_[2][static_cast<std::size_t>(k)];
    const int* lfx = low_face_[0].data();
    const double* iwx = inv_width_[0].data();
    const std::ptrdiff_t *hx = hi_step_[0].data(), *lx = lo_step_[0].data();
    const double* idx = inv_dist_[0].data();
    for (int i = 0; i < nx; ++i) {
      GradientTensor& a = out[i];
      a[0][0] = (u0[i] - u0[lfx[i]]) * iwx[i];
      a[1][1] = (u1[i] - u1_low[i]) * iwy;
      a[2][2] = (u2[i] - u2_low[i]) * iwz;
      a[0][1] = (cv[i + hx[i]] - cv[i + lx[i]]) * idx[i];
      a[0][2] = (cw[i + hx[i]] - cw[i + lx[i]]) * idx[i];
      a[1][0] = (cu[i + hy] - cu[i + ly]) * idy;
      a[1][2] = (cw[i + hy] - cw[i + ly]) * idy;
      a[2][0] = (cu[i + hz] - cu[i + lz]) * idz;
      a[2][1] = (cv[i + hz] - cv[i + lz]) * idz;
      if (has_offset_)
        for (int di = 0; di < 3; ++di)
          for (int dj = 0; dj < 3; ++dj) a[di][dj] += offset_[di][dj];
    }
  }

  // A constant tensor added to every gradient (1/s): the rotation of a turning frame.
  void set_offset(const GradientTensor& w) {
    offset_ = w;
    has_offset_ = false;
    for (const auto& row : w)
      for (double x : row) has_offset_ = has_offset_ || x != 0.0;
  }

  // Whether the tables were built for a block of this shape and place.
  bool fits(const Block& b) const { return local_ == b.local && offset_cells_ == b.offset; }

 private:
  std::array<int, 3> local_{}, offset_cells_{};
  std::array<std::vector<int>, 3> low_face_;            // per axis and cell: index of the low face (−1 or n−1 at 0)
  std::array<std::vector<double>, 3> inv_width_;        // 1 / w, 1/m
  std::array<std::vector<std::ptrdiff_t>, 3> lo_step_;  // index offset in centre_ to the lower neighbour cell
  std::array<std::vector<std::ptrdiff_t>, 3> hi_step_;  // ... to the upper one
  std::array<std::vector<double>, 3> inv_dist_;         // 1 / (x_hi − x_lo), 0 on an axis of one cell
  std::array<Field, 3> centre_;                         // cell-centred u, v, w (one ghost layer), m/s
  GradientTensor offset_{};
  bool has_offset_ = false;
};

}  // namespace fast::flow
