#include "flow/sgs_gradient_kernel.hpp"

namespace fast::flow {

CellGradientKernel::CellGradientKernel(const Block& b) : local_(b.local), offset_cells_(b.offset) {
  for (auto& c : centre_) c = Field(b.local, 1);
  const ConstFieldView v = centre_[0].view();
  const std::ptrdiff_t stride[3] = {1, v.sj, v.sk};
  for (int d = 0; d < 3; ++d) {
    const int n = b.local[d];
    // the low face of cell 0 is face n−1 only where the block is the whole periodic axis
    const bool wraps = b.periodic[d] && b.ranks[d] == 1;
    const double* h = b.metrics[d].h();  // h[i]: centre i to centre i+1 (index −1: across the low block face)
    const double* iw = b.metrics[d].iw();
    auto& lf = low_face_[d];
    auto& w = inv_width_[d];
    auto& lo = lo_step_[d];
    auto& hi = hi_step_[d];
    auto& id = inv_dist_[d];
    lf.resize(static_cast<std::size_t>(n));
    w.resize(static_cast<std::size_t>(n));
    lo.resize(static_cast<std::size_t>(n));
    hi.resize(static_cast<std::size_t>(n));
    id.resize(static_cast<std::size_t>(n));
    for (int c = 0; c < n; ++c) {
      const auto p = static_cast<std::size_t>(c);
      lf[p] = (c == 0 && wraps) ? n - 1 : c - 1;
      w[p] = iw[c];
      double dist = 0;
      lo[p] = hi[p] = 0;
      if (b.global[d] >= 2) {
        if (c > 0 || !b.on_boundary(d, 0)) {  // the cell below, or the ghost across the block face
          lo[p] = -stride[d];
          dist += h[c - 1];
        }
        if (c < n - 1 || !b.on_boundary(d, 1)) {
          hi[p] = stride[d];
          dist += h[c];
        }
      }
      id[p] = dist > 0 ? 1.0 / dist : 0.0;
    }
  }
}

void CellGradientKernel::load(const Block& b, const VelocityField& u, bool parallel) {
  const int nx = b.local[0], ny = b.local[1], nz = b.local[2];
  const int x_low = b.periodic[0] && b.ranks[0] == 1 ? nx - 1 : -1;
  const int y_low = b.periodic[1] && b.ranks[1] == 1 ? ny - 1 : -1;
  const int z_low = b.periodic[2] && b.ranks[2] == 1 ? nz - 1 : -1;
  const FieldView cu = centre_[0].view(), cv = centre_[1].view(), cw = centre_[2].view();
  const ConstFieldView fu = u[0].view(), fv = u[1].view(), fw = u[2].view();
#pragma omp parallel for schedule(static) if (parallel)
  for (int k = 0; k < nz; ++k) {
    const int km = k > 0 ? k - 1 : z_low;
    for (int j = 0; j < ny; ++j) {
      const int jm = j > 0 ? j - 1 : y_low;
      // x: the face at i-1 (the wrap only at i = 0)
      cu(0, j, k) = 0.5 * (fu(0, j, k) + fu(x_low, j, k));
      for (int i = 1; i < nx; ++i) cu(i, j, k) = 0.5 * (fu(i, j, k) + fu(i - 1, j, k));
      for (int i = 0; i < nx; ++i) {
        cv(i, j, k) = 0.5 * (fv(i, j, k) + fv(i, jm, k));
        cw(i, j, k) = 0.5 * (fw(i, j, k) + fw(i, j, km));
      }
    }
  }
  for (auto& c : centre_) exchange_halos(c, b);
}

}  // namespace fast::flow
