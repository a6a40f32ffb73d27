// Benchmark of the flow solver's time step: ns per cell per step and bytes per
// cell on
//   tgv128       128^3 uniform periodic box, 3-D Taylor–Green vortex at Re = 1600
//   stretched    256 x 128 x 128 clustered in all three directions (growth <= 1.05), inflow /
//                convective outflow in x, free slip in y and z, a noisy free stream
//   vreman       the tgv128 box with the Vreman subgrid model (c = 0.07), the cost of LES
//   dynamic      the same with the dynamic Vreman model (the global coefficient every step)
//   vreman-step  vreman with ν_t once per step ([les] nu_t_update = "step")
// with 1 and 2 threads, split into momentum (convection + diffusion), the subgrid model's ν_t,
// pressure solve and the rest;
// in the same run, one FFTW forward + inverse 3-D real transform of the same size and a STREAM
// triad, so that the numbers read as ratios that hold on any machine.
//
//   bench_step [--steps N] [--case tgv128|stretched|rotating|vreman|dynamic|vreman-step|all] [--threads 1,2] [--small]
// (--small: 64^3 and 128 x 64 x 64, for a quick check). Prints a Markdown table.
#include <fftw3.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "flow/case.hpp"
#include "flow/run.hpp"
#include "flow/sgs_models.hpp"
#include "flow/solver.hpp"

using namespace fast::flow;
using clock_type = std::chrono::steady_clock;

namespace {

// Resident set size of the process now, bytes (/proc/self/statm).
double current_rss_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  long pages = 0, resident = 0;
  if (f) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * 4096.0;
}

double seconds(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

Axis uniform(int n, double len) {
  AxisSpec s;
  s.min = 0;
  s.max = len;
  s.cells = n;
  return build_axis(s, true, "x");
}

// Clustered axis with about n cells: refined in the middle fifth, growth 1.05 outside.
Axis clustered(int n, double len) {
  AxisSpec s;
  s.kind = AxisSpec::Kind::clustered;
  s.min = 0;
  s.max = len;
  s.refine_min = 0.4 * len;
  s.refine_max = 0.6 * len;
  s.growth = 1.05;
  // bisection on the inner spacing for the cell count
  double lo = 1e-4 * len, hi = 0.2 * len;
  for (int it = 0; it < 60; ++it) {
    s.spacing = std::sqrt(lo * hi);
    const int m = build_axis(s, false, "x").n();
    (m > n ? lo : hi) = s.spacing;
  }
  s.spacing = hi;
  return build_axis(s, false, "x");
}

// STREAM triad a = b + s c over arrays much larger than the caches; best of 5, GB/s (3 arrays
// of 8-byte doubles moved per element; write-allocate traffic not counted, as in STREAM).
double stream_triad(int threads) {
  const std::size_t n = 20'000'000;
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  omp_set_num_threads(threads);
  double best = 1e30;
  for (int r = 0; r < 5; ++r) {
    auto t0 = clock_type::now();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    best = std::min(best, seconds(t0));
  }
  if (a[n / 2] != 7.0) std::printf("triad check failed\n");
  return 3.0 * 8.0 * n / best / 1e9;
}

// One FFTW forward + inverse 3-D real transform (r2c + c2r) of nx*ny*nz, best of 5, seconds.
double fftw_pair(int nx, int ny, int nz, int threads) {
  fftw_plan_with_nthreads(threads);
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  const std::size_t nc = static_cast<std::size_t>(nz / 2 + 1) * ny * nx;
  double* r = fftw_alloc_real(n);
  fftw_complex* c = fftw_alloc_complex(nc);
  fftw_plan f = fftw_plan_dft_r2c_3d(nz, ny, nx, r, c, FFTW_MEASURE);
  fftw_plan b = fftw_plan_dft_c2r_3d(nz, ny, nx, c, r, FFTW_MEASURE);
  for (std::size_t i = 0; i < n; ++i) r[i] = std::sin(0.001 * i);
  double best = 1e30;
  for (int k = 0; k < 5; ++k) {
    auto t0 = clock_type::now();
    fftw_execute(f);
    fftw_execute(b);
    best = std::min(best, seconds(t0));
  }
  fftw_destroy_plan(f);
  fftw_destroy_plan(b);
  fftw_free(r);
  fftw_free(c);
  return best;
}

struct Result {
  double ns_total, ns_momentum, ns_subgrid, ns_pressure, ns_other;
  double bytes_per_cell_solver, bytes_per_cell_rss;
  std::string method;
};

Result run(const std::string& which, bool small, int threads, int steps) {
  omp_set_num_threads(threads);
  const double L = 2 * std::numbers::pi;
  Grid g;
  BoundarySet bc;
  SolverSettings st;
  InitialCondition ic;
  st.cfl = 0.5;
  if (which == "tgv128" || which == "vreman" || which == "dynamic" || which == "vreman-step") {
    const int n = small ? 64 : 128;
    g = Grid({uniform(n, L), uniform(n, L), uniform(n, L)});
    st.nu = 1.0 / 1600.0;
    ic.kind = InitialCondition::Kind::taylor_green;
  } else {
    const int n = small ? 64 : 128;
    g = Grid({clustered(2 * n, 4.0), clustered(n, 2.0), clustered(n, 2.0)});
    st.nu = 1e-4;
    bc.faces[0] = {BoundaryType::inflow, {1.0, 0.0, 0.0}};
    bc.faces[1] = {BoundaryType::outflow, {}};
    for (int f = 2; f < 6; ++f) bc.faces[f] = {BoundaryType::free_slip, {}};
    ic.velocity = {1.0, 0.0, 0.0};
    ic.noise = 0.1;
    if (which == "rotating") {  // the stretched case in a frame pitching at 0.05 rad/s about its middle
      bc.frame.rotation = {0.0, 0.05, 0.0};
      bc.frame.center = {0.5 * (g.axes[0].min() + g.axes[0].max()), 0.5 * (g.axes[1].min() + g.axes[1].max()),
                         0.5 * (g.axes[2].min() + g.axes[2].max())};
    }
  }
  const double rss0 = current_rss_bytes();
  FlowSolver s(g, bc, st);
  if (which == "vreman" || which == "dynamic" || which == "vreman-step") {
    auto model = std::make_unique<VremanModel>(VremanSettings{.dynamic = which == "dynamic", .update_every = 3});
    model->set_viscosity(st.nu);
    s.set_eddy_viscosity(std::move(model), which == "vreman-step" ? FlowSolver::EddyViscosityUpdate::once_per_step
                                                                  : FlowSolver::EddyViscosityUpdate::every_stage);
  }
  apply_initial_condition(ic, s);
  s.step(s.next_dt());  // warm-up (first touch, caches)
  const StepTimings before = s.timings();
  auto t0 = clock_type::now();
  for (int i = 0; i < steps; ++i) s.step(s.next_dt());
  const double wall = seconds(t0);
  const StepTimings& after = s.timings();
  const double cs = static_cast<double>(g.cells()) * steps;
  Result r;
  r.ns_total = 1e9 * wall / cs;
  r.ns_momentum = 1e9 * (after.momentum_s - before.momentum_s) / cs;
  r.ns_subgrid = 1e9 * (after.subgrid_s - before.subgrid_s) / cs;
  r.ns_pressure = 1e9 * (after.pressure_s - before.pressure_s) / cs;
  r.ns_other = r.ns_total - r.ns_momentum - r.ns_subgrid - r.ns_pressure;
  r.bytes_per_cell_solver = static_cast<double>(s.bytes_allocated()) / g.cells();
  r.bytes_per_cell_rss = (current_rss_bytes() - rss0) / g.cells();
  r.method = s.pressure_method();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 10;
  std::string which = "all";
  std::vector<int> threads = {1, 2};
  bool small = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--steps") && i + 1 < argc)
      steps = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--case") && i + 1 < argc)
      which = argv[++i];
    else if (!std::strcmp(argv[i], "--small"))
      small = true;
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      threads.clear();
      std::string t = argv[++i];
      for (std::size_t p = 0; p < t.size();) {
        std::size_t q = t.find(',', p);
        threads.push_back(std::atoi(t.substr(p, q - p).c_str()));
        p = q == std::string::npos ? t.size() : q + 1;
      }
    } else {
      std::printf(
          "usage: bench_step [--steps N] [--case tgv128|stretched|rotating|vreman|dynamic|vreman-step|all] [--threads "
          "1,2] "
          "[--small]\n");
      return 2;
    }
  }
  fftw_init_threads();
  std::printf(
      "| case | threads | ns/cell/step | momentum | subgrid | pressure | other | bytes/cell (fields) | bytes/cell (RSS "
      "growth) "
      "| FFTW r2c+c2r pair (ms) | pressure solve / FFTW pair | STREAM triad (GB/s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string c : {"tgv128", "stretched", "rotating", "vreman", "dynamic", "vreman-step"}) {
    if (which != "all" && which != c) continue;
    for (int t : threads) {
      Result r = run(c, small, t, steps);
      const int n = small ? 64 : 128;
      const int nx = c == "stretched" ? 2 * n : n;
      const double fft = fftw_pair(nx, n, n, t);
      const double solve_s = r.ns_pressure * 1e-9 * nx * n * n / 3.0;  // three solves per step
      const double triad = stream_triad(t);
      std::printf("| %s%s | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f | %.0f | %.1f | %.2f | %.1f |\n", c.c_str(),
                  small ? " (small)" : "", t, r.ns_total, r.ns_momentum, r.ns_subgrid, r.ns_pressure, r.ns_other,
                  r.bytes_per_cell_solver, r.bytes_per_cell_rss, 1e3 * fft, solve_s / fft, triad);
      std::fflush(stdout);
      if (t == threads.back()) std::printf("<!-- %s pressure: %s -->\n", c.c_str(), r.method.c_str());
    }
  }
  return 0;
}
