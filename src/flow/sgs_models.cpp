#include "flow/sgs_models.hpp"

#include <fmt/format.h>
#include <omp.h>

#include "core/error.hpp"

namespace fast::flow {

namespace {

// Value of component d at face index (i, j, k), where index -1 along d is the low domain face;
// on a periodic axis that face is the same as face n-1.
inline double face(const Grid& g, const VelocityField& u, int d, std::array<int, 3> c) {
  if (c[d] < 0 && g.axes[d].periodic) c[d] += g.n(d);
  return u[d](c[0], c[1], c[2]);
}

inline double centre_component(const Grid& g, const VelocityField& u, int d, std::array<int, 3> c) {
  std::array<int, 3> m = c;
  m[d] -= 1;
  return 0.5 * (face(g, u, d, c) + face(g, u, d, m));
}

}  // namespace

std::array<double, 3> cell_centre_velocity(const Grid& g, const VelocityField& u, int i, int j, int k) {
  return {centre_component(g, u, 0, {i, j, k}), centre_component(g, u, 1, {i, j, k}),
          centre_component(g, u, 2, {i, j, k})};
}

GradientTensor cell_gradient(const Grid& g, const VelocityField& u, int i, int j, int k) {
  const std::array<int, 3> c{i, j, k};
  GradientTensor a{};
  for (int d = 0; d < 3; ++d) {
    std::array<int, 3> m = c;
    m[d] -= 1;
    a[static_cast<std::size_t>(d)][static_cast<std::size_t>(d)] =
        (face(g, u, d, c) - face(g, u, d, m)) * g.metrics[d].iw()[c[d]];
  }
  for (int di = 0; di < 3; ++di) {  // derivative direction
    const int n = g.n(di);
    if (n < 2) continue;
    const bool periodic = g.axes[di].periodic;
    std::array<int, 3> lo = c, hi = c;
    double dist = 0;
    const double* h = g.metrics[di].h();  // h[i]: centre i to centre i+1
    if (c[di] > 0 || periodic) {
      lo[di] = c[di] > 0 ? c[di] - 1 : n - 1;
      dist += h[c[di] - 1];
    }
    if (c[di] < n - 1 || periodic) {
      hi[di] = c[di] < n - 1 ? c[di] + 1 : 0;
      dist += h[c[di]];
    }
    for (int dj = 0; dj < 3; ++dj) {
      if (dj == di) continue;
      a[static_cast<std::size_t>(di)][static_cast<std::size_t>(dj)] =
          (centre_component(g, u, dj, hi) - centre_component(g, u, dj, lo)) / dist;
    }
  }
  return a;
}

VremanModel::VremanModel(VremanSettings s) : settings_(s), coefficient_(s.constant) {
  if (!(s.constant >= 0) || !(s.test_filter_ratio > 1) || s.update_every < 1)
    throw InputError(ErrorContext{.key = "les",
                                  .detail = fmt::format("Vreman settings: constant {} (>= 0), test "
                                                        "filter ratio {} (> 1), update_every {} (>= 1)",
                                                        s.constant, s.test_filter_ratio, s.update_every)});
}

void VremanModel::reserve_rows(int nx) {
  const auto need = static_cast<std::size_t>(omp_get_max_threads()) * static_cast<std::size_t>(nx);
  if (row_work_.size() < need) row_work_.resize(need);  // once: the gradients of one row per thread
}

void VremanModel::compute(const Block& b, const VelocityField& u, Field& nu_t) {
  const int nx = b.local[0], ny = b.local[1], nz = b.local[2];
  const auto cells = static_cast<std::size_t>(b.cells());
  if (!solid_.empty() && solid_.size() != cells)
    throw InputError(ErrorContext{
        .key = "solid mask", .value = std::to_string(solid_.size()), .expected = fmt::format("{} cells", cells)});
  const bool update = settings_.dynamic && calls_ % settings_.update_every == 0;
  if (!settings_.dynamic) coefficient_ = settings_.constant;
  // the cell-centred velocities, unless neither the dynamic procedure nor ν_t needs them (C = 0;
  // the same decision on every rank, since C is global)
  if (!gradients_ || !gradients_->fits(b)) {
    gradients_.emplace(b);
    gradients_->set_offset(frame_gradient_);
  }
  if (update || coefficient_ != 0.0) gradients_->load(b, u, parallel_worth(static_cast<long long>(cells)));
  const CellGradientKernel& grad = *gradients_;
  const double* wx = b.metrics[0].w();
  const double* wy = b.metrics[1].w();
  const double* wz = b.metrics[2].w();

  // 1. the coefficient: fixed, or the dynamic global one every `update_every` calls
  if (update) {
    if (fluid_.size() != cells) {
      fluid_.assign(cells, 1);
      for (std::size_t c = 0; c < solid_.size(); ++c) fluid_[c] = solid_[c] ? 0 : 1;
    }
    DynamicVremanInput in;
    in.block = b;
    in.dx = {wx, static_cast<std::size_t>(nx)}, in.dy = {wy, static_cast<std::size_t>(ny)},
    in.dz = {wz, static_cast<std::size_t>(nz)};
    in.fluid = fluid_;
    in.sample = [&](int i, int j, int k) { return grad.gradient(u, i, j, k); };
    in.sample_row = [&](int j, int k, GradientTensor* row) { grad.gradient_row(u, j, k, row); };
    reserve_rows(nx);
    in.row_work = row_work_;
    if (!(viscosity_ > 0))
      throw RuntimeError("dynamic Vreman model: the molecular viscosity was not set (VremanModel::set_viscosity)");
    last_ =
        dynamic_vreman_coefficient(in, DynamicVremanOptions{viscosity_, settings_.test_filter_ratio}, &dynamic_work_);
    coefficient_ = last_.coefficient;
  }
  ++calls_;

  // 2. ν_t = C Π in fluid cells, 0 in solid ones
  const double c = coefficient_;
  if (c == 0.0) {  // no gradients were loaded
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) nu_t(i, j, k) = 0.0;
    return;
  }
  reserve_rows(nx);
#pragma omp parallel
  {
    GradientTensor* row = row_work_.data() + static_cast<std::size_t>(omp_get_thread_num()) * nx;
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        grad.gradient_row(u, j, k, row);
        const std::size_t first = static_cast<std::size_t>(nx) * (j + static_cast<std::size_t>(ny) * k);
        for (int i = 0; i < nx; ++i)
          nu_t(i, j, k) = !solid_.empty() && solid_[first + static_cast<std::size_t>(i)]
                              ? 0.0
                              : c * vreman_operator(row[i], {wx[i], wy[j], wz[k]});
      }
  }
}

}  // namespace fast::flow
