#include "flow/projection.hpp"

#include <algorithm>
#include <cmath>

#include "flow/momentum.hpp"
#include "flow/projection_kernels.hpp"

namespace fast::flow {

void divergence_to_array(const Grid& g, const VelocityField& u, double scale, std::span<double> out) {
  const int nx = g.n(0), ny = g.n(1), nz = g.n(2);
  const double *pu = u[0].view().p, *pv = u[1].view().p, *pw = u[2].view().p;
  const auto sj = u[0].stride_j(), sk = u[0].stride_k();
  const double *iwx = g.metrics[0].iw(), *iwy = g.metrics[1].iw(), *iwz = g.metrics[2].iw();
  const long long grid_cells = g.cells();
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(grid_cells))
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const std::ptrdiff_t row = sj * j + sk * k;
      double* o = out.data() + static_cast<std::ptrdiff_t>(nx) * (j + static_cast<std::ptrdiff_t>(ny) * k);
      for (int i = 0; i < nx; ++i)
        o[i] = scale * kernels::divergence(pu, pv, pw, row + i, sj, sk, iwx[i], iwy[j], iwz[k]);
    }
}

double max_divergence(const Grid& g, const VelocityField& u) {
  const int nx = g.n(0), ny = g.n(1), nz = g.n(2);
  const double *pu = u[0].view().p, *pv = u[1].view().p, *pw = u[2].view().p;
  const auto sj = u[0].stride_j(), sk = u[0].stride_k();
  const double *iwx = g.metrics[0].iw(), *iwy = g.metrics[1].iw(), *iwz = g.metrics[2].iw();
  double m = 0.0;
  const long long grid_cells = g.cells();
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(grid_cells)) reduction(max : m)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double d = kernels::divergence(pu, pv, pw, sj * j + sk * k + i, sj, sk, iwx[i], iwy[j], iwz[k]);
        m = std::max(m, std::abs(d));
      }
  return m;
}

void array_to_field(std::span<const double> in, Field& f) { weighted_array_to_field(in, 1.0, false, f); }

void weighted_array_to_field(std::span<const double> in, double weight, bool accumulate, Field& f) {
  const int nx = f.n()[0], ny = f.n()[1], nz = f.n()[2];
  auto v = f.view();
  const long long grid_cells = f.interior().size();
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(grid_cells))
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const double* src = in.data() + static_cast<std::ptrdiff_t>(nx) * (j + static_cast<std::ptrdiff_t>(ny) * k);
      double* dst = v.p + v.offset(0, j, k);
      if (accumulate)
        for (int i = 0; i < nx; ++i) dst[i] += weight * src[i];
      else
        for (int i = 0; i < nx; ++i) dst[i] = weight * src[i];
    }
}

void correct_velocity(const Grid& g, const BoundarySet& bc, const Field& phi, double scale, VelocityField& u) {
  const double* p = phi.view().p;
  const std::ptrdiff_t s[3] = {1, phi.stride_j(), phi.stride_k()};
  for (int d = 0; d < 3; ++d) {
    const Box box = update_box(g, d, bc.periodic(d));
    double* ud = u[d].view().p;
    const double* ih = g.metrics[d].ih();
    const std::ptrdiff_t sa = s[d];
  const long long grid_cells = g.cells();
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(grid_cells))
    for (int k = box.lo[2]; k < box.hi[2]; ++k)
      for (int j = box.lo[1]; j < box.hi[1]; ++j) {
        const std::ptrdiff_t row = s[1] * j + s[2] * k;
        for (int i = box.lo[0]; i < box.hi[0]; ++i) {
          const int idx[3] = {i, j, k};
          ud[row + i] -= scale * kernels::face_gradient(p, row + i, sa, ih[idx[d]]);
        }
      }
  }
}

void correct_velocity_flat(const Grid& g, const BoundarySet& bc, std::span<const double> phi, double scale,
                           VelocityField& u) {
  const int n[3] = {g.n(0), g.n(1), g.n(2)};
  const std::ptrdiff_t fs[3] = {1, n[0], static_cast<std::ptrdiff_t>(n[0]) * n[1]};  // flat strides
  const double* p = phi.data();
  const long long grid_cells = g.cells();
  for (int d = 0; d < 3; ++d) {
    const Box box = update_box(g, d, bc.periodic(d));
    double* ud = u[d].view().p;
    const std::ptrdiff_t sj = u[d].stride_j(), sk = u[d].stride_k();
    const double* ih = g.metrics[d].ih();
    // offset of the neighbour along d, with the periodic wrap at the last index
    const std::ptrdiff_t step = fs[d], wrap = -fs[d] * (n[d] - 1);
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(grid_cells))
    for (int k = box.lo[2]; k < box.hi[2]; ++k)
      for (int j = box.lo[1]; j < box.hi[1]; ++j) {
        double* row = ud + sj * j + sk * k;
        const double* prow = p + fs[1] * j + fs[2] * k;
        if (d == 0) {
          const int inner = std::min(box.hi[0], n[0] - 1);
#pragma omp simd
          for (int i = 0; i < inner; ++i) row[i] -= scale * (prow[i + 1] - prow[i]) * ih[i];
          if (box.hi[0] == n[0]) row[n[0] - 1] -= scale * (prow[0] - prow[n[0] - 1]) * ih[n[0] - 1];  // periodic wrap
        } else {
          const int idx = d == 1 ? j : k;
          const std::ptrdiff_t nb = idx == n[d] - 1 ? wrap : step;
          const double c = scale * ih[idx];
#pragma omp simd
          for (int i = 0; i < n[0]; ++i) row[i] -= c * (prow[i + nb] - prow[i]);
        }
      }
  }
}

}  // namespace fast::flow
