#include "flow/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "core/error.hpp"
#include "flow/momentum.hpp"
#include "flow/projection.hpp"

namespace fast::flow {

namespace {

// Low-storage RK3 coefficients (Spalart, Moser & Rogers 1991; Wray 1990).
constexpr double rk_gamma[3] = {8.0 / 15.0, 5.0 / 12.0, 3.0 / 4.0};
constexpr double rk_zeta[3] = {0.0, -17.0 / 60.0, -5.0 / 12.0};

using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

std::array<PoissonAxis, 3> poisson_axes(const Grid& g, const BoundarySet& bc) {
  std::array<PoissonAxis, 3> a;
  for (int d = 0; d < 3; ++d)
    a[d] = PoissonAxis{g.axes[d].widths(), bc.periodic(d) ? PoissonBoundary::periodic : PoissonBoundary::neumann};
  return a;
}

}  // namespace

FlowSolver::FlowSolver(Grid grid, BoundarySet bc, SolverSettings settings)
    : grid_(std::move(grid)), bc_(bc), settings_(settings),
      decomp_(Decomposition::single({grid_.n(0), grid_.n(1), grid_.n(2)})) {
  constexpr int ghosts = 1;
  state_.u = VelocityField(decomp_, ghosts);
  state_.p = Field(decomp_, ghosts);
  rhs_ = VelocityField(decomp_, ghosts);
  u_next_ = VelocityField(decomp_, ghosts);
  PoissonOptions opt;
  if (!parallel_worth(grid_.cells())) opt.threads = 1;  // small grids: threads cost more than they give
  opt.planning = settings_.deterministic_pressure ? PoissonPlanning::estimate : PoissonPlanning::measure;
  poisson_ = std::make_unique<PoissonSolver>(poisson_axes(grid_, bc_), opt);
}

FlowSolver::~FlowSolver() = default;

void FlowSolver::set_eddy_viscosity(std::unique_ptr<EddyViscosityModel> model) {
  nu_model_ = std::move(model);
  if (nu_model_) {
    nu_eff_ = Field(decomp_, 1, settings_.nu);
    nu_t_ = Field(decomp_, 1, 0.0);
  }
}

void FlowSolver::set_forcing(std::unique_ptr<ForcingHook> hook) {
  forcing_ = std::move(hook);
  loads_.clear();
  if (forcing_)
    for (const auto& name : forcing_->bodies()) loads_.push_back(BodyLoad{.name = name});
}

void FlowSolver::fill_viscosity() {
  nu_model_->compute(grid_, state_.u, nu_t_);
  const auto n = decomp_.local;
  const double nu = settings_.nu;
  auto e = nu_eff_.view();
  auto t = nu_t_.view();
  const long long grid_cells = grid_.cells();
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(grid_cells))
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) e(i, j, k) = nu + t(i, j, k);
  fill_scalar_ghosts(grid_, bc_, nu_eff_);
}

void FlowSolver::project_initial() {
  apply_velocity_boundaries(grid_, bc_, state_.u);
  balance_outflow(grid_, bc_, state_.u);
  apply_velocity_boundaries(grid_, bc_, state_.u);
  auto work = poisson_->workspace();
  divergence_to_array(grid_, state_.u, 1.0, work);
  poisson_->solve(work);
  Field phi(decomp_, 1);
  array_to_field(work, phi);
  fill_scalar_ghosts(grid_, bc_, phi);
  correct_velocity(grid_, bc_, phi, 1.0, state_.u);
  apply_velocity_boundaries(grid_, bc_, state_.u);
}

void FlowSolver::stage(int k, double dt) {
  auto t0 = clock_type::now();
  auto& u = state_.u;

  // 1-3. eddy viscosity, then the explicit right-hand side R_k of u_{k-1} fused with the update
  //      u* = u_{k-1} + dt (gamma_k R_k + zeta_k R_{k-1}) + alpha_k dt f into u_next_; outflow
  //      faces advanced from the old values; then u* becomes the state
  if (nu_model_) {
    fill_viscosity();
    timings_.subgrid_s += seconds_since(t0);
    t0 = clock_type::now();
  }
  const Field* nuf = nu_model_ ? &nu_eff_ : nullptr;
  const double alpha = rk_gamma[k] + rk_zeta[k];
  advance_outflow(grid_, bc_, u, u_next_, alpha * dt);
  std::array<Box, 3> boxes;
  std::array<RkStage, 3> rk;
  for (int d = 0; d < 3; ++d) {
    boxes[d] = update_box(grid_, d, bc_.periodic(d));
    rk[d] = RkStage{dt * rk_gamma[k], dt * rk_zeta[k], alpha * dt * settings_.body_force[d]};
  }
  momentum_rk_update_all(grid_, u, boxes, settings_.nu, nuf, rk, rhs_, u_next_);
  for (int d = 0; d < 3; ++d) std::swap(u[d], u_next_[d]);
  timings_.momentum_s += seconds_since(t0);
  t0 = clock_type::now();
  // boundary faces of the swapped-in field: Dirichlet values first (they enter the flux balance)
  apply_velocity_boundaries(grid_, bc_, u);
  balance_outflow(grid_, bc_, u);

  // 4. direct forcing of the predicted velocity (hook b)
  if (forcing_) {
    const double t_stage = state_.time + dt * (k == 0 ? rk_gamma[0] : k == 1 ? rk_gamma[0] + rk_gamma[1] + rk_zeta[1] : 1.0);
    forcing_->apply(grid_, ForcingStage{.stage = k, .time = t_stage, .dt_stage = alpha * dt}, u, loads_);
  }
  apply_velocity_boundaries(grid_, bc_, u);

  // 5. projection: L phi = div u* / (alpha dt), u = u* - alpha dt G phi, p = phi
  auto work = poisson_->workspace();
  divergence_to_array(grid_, u, 1.0 / (alpha * dt), work);
  timings_.other_s += seconds_since(t0);
  t0 = clock_type::now();
  poisson_->solve(work);
  timings_.pressure_s += seconds_since(t0);
  t0 = clock_type::now();
  correct_velocity_flat(grid_, bc_, work, alpha * dt, u);
  // the pressure of the step, p = Σ_k α_k φ_k (Σ α_k = 1): the pressure whose gradient the three
  // projections applied over the step, α_k dt each. The stage pressures differ by O(1), independent
  // of dt, next to immersed bodies (each projection also absorbs the previous stage's correction of
  // the solid faces, in proportion α_{k-1}/α_k), so the last stage's φ alone misplaces the surface
  // pressure: its drag on a sphere is 4.5 % below the forcing integral, the weighted one agrees
  // (tests/flow/validation_force_methods.cpp). Away from bodies both are p to O(dt).
  weighted_array_to_field(work, alpha, k > 0, state_.p);
  if (k == 2) fill_scalar_ghosts(grid_, bc_, state_.p);
  apply_velocity_boundaries(grid_, bc_, u);
  timings_.other_s += seconds_since(t0);
}

void FlowSolver::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw RuntimeError(fmt::format("flow: invalid time step {} s", dt));
  for (auto& l : loads_) {
    l.momentum = {0, 0, 0};
    l.angular_momentum = {0, 0, 0};
  }
  for (int k = 0; k < 3; ++k) stage(k, dt);
  for (auto& l : loads_)
    for (int c = 0; c < 3; ++c) {
      l.momentum[c] /= dt;
      l.angular_momentum[c] /= dt;
    }
  state_.time += dt;
  state_.step += 1;
  state_.dt = dt;
  timings_.steps += 1;
}

StepLimits FlowSolver::limits() const {
  const auto& u = state_.u;
  const int nx = grid_.n(0), ny = grid_.n(1), nz = grid_.n(2);
  const double *ihx = grid_.metrics[0].ih(), *ihy = grid_.metrics[1].ih(), *ihz = grid_.metrics[2].ih();
  const double *iwx = grid_.metrics[0].iw(), *iwy = grid_.metrics[1].iw(), *iwz = grid_.metrics[2].iw();
  double c = 0.0, v = 0.0;
  auto pu = u[0].view(), pv = u[1].view(), pw = u[2].view();
  const Field* nuf = nu_model_ ? &nu_eff_ : nullptr;
  const long long grid_cells = grid_.cells();
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(grid_cells)) reduction(max : c, v)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        c = std::max(c, std::abs(pu(i, j, k)) * ihx[i] + std::abs(pv(i, j, k)) * ihy[j] + std::abs(pw(i, j, k)) * ihz[k]);
        const double nu = nuf ? (*nuf)(i, j, k) : settings_.nu;
        v = std::max(v, nu * (iwx[i] * iwx[i] + iwy[j] * iwy[j] + iwz[k] * iwz[k]));
      }
  StepLimits l;
  l.convective = c > 0 ? settings_.cfl / c : 1e30;
  l.viscous = v > 0 ? settings_.fourier / v : 1e30;
  return l;
}

double FlowSolver::next_dt() const {
  if (settings_.dt) return *settings_.dt;
  return std::min(limits().dt(), settings_.dt_max);
}

double FlowSolver::cfl(double dt) const {
  const double l = limits().convective;
  return l >= 1e30 ? 0.0 : dt * settings_.cfl / l;
}

double FlowSolver::kinetic_energy() const {
  const auto& u = state_.u;
  double e = 0.0, vol = 0.0;
  const int n[3] = {grid_.n(0), grid_.n(1), grid_.n(2)};
  for (int d = 0; d < 3; ++d) {
    // faces of component d: interior ones with the control volume h w w; boundary ones (bounded
    // directions) with half a cell
    const bool per = bc_.periodic(d);
    const int lo = per ? 0 : -1;
    const int hi = per ? n[d] : n[d];
    const double* h = grid_.metrics[d].h();
    const double* w = grid_.metrics[d].w();
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    const double* w1 = grid_.metrics[d1].w();
    const double* w2 = grid_.metrics[d2].w();
    auto v = u[d].view();
    double ed = 0.0;
  const long long grid_cells = grid_.cells();
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(grid_cells)) reduction(+ : ed)
    for (int q = 0; q < n[d2]; ++q)
      for (int r = 0; r < n[d1]; ++r)
        for (int a = lo; a < hi; ++a) {
          int idx[3];
          idx[d] = a;
          idx[d1] = r;
          idx[d2] = q;
          double len = h[a];
          if (!per && a == -1) len = 0.5 * w[0];
          if (!per && a == n[d] - 1) len = 0.5 * w[n[d] - 1];
          const double x = v(idx[0], idx[1], idx[2]);
          ed += 0.5 * x * x * len * w1[r] * w2[q];
        }
    e += ed;
  }
  vol = grid_.axes[0].length() * grid_.axes[1].length() * grid_.axes[2].length();
  return e / vol;
}

double FlowSolver::max_divergence() const { return flow::max_divergence(grid_, state_.u); }

double FlowSolver::max_speed() const {
  double m = 0.0;
  for (int d = 0; d < 3; ++d) {
    const auto& f = state_.u[d];
    const auto n = decomp_.local;
    auto v = f.view();
  const long long grid_cells = grid_.cells();
#pragma omp parallel for collapse(2) schedule(static) if (parallel_worth(grid_cells)) reduction(max : m)
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) m = std::max(m, std::abs(v(i, j, k)));
  }
  return m;
}

std::array<double, 3> FlowSolver::cell_velocity(int i, int j, int k) const {
  const auto& u = state_.u;
  return {0.5 * (u[0](i, j, k) + u[0](i - 1, j, k)), 0.5 * (u[1](i, j, k) + u[1](i, j - 1, k)),
          0.5 * (u[2](i, j, k) + u[2](i, j, k - 1))};
}

std::size_t FlowSolver::bytes_allocated() const {
  std::size_t b = 0;
  auto add = [&](const Field& f) { b += f.storage().size() * sizeof(double); };
  for (int d = 0; d < 3; ++d) {
    add(state_.u[d]);
    add(rhs_[d]);
    add(u_next_[d]);
  }
  add(state_.p);
  add(nu_eff_);
  add(nu_t_);
  return b;
}

}  // namespace fast::flow
