// Benchmark of the pressure Poisson solver (src/flow/poisson.hpp), read as ratios to FFTW.
//
// Cases:
//   stretched: 256 x 128 x 128 cells, Neumann on all faces (a wind-tunnel box), clustered around a
//              central refinement box in all three directions (uniform inside, growth 1.04 per
//              cell outside, widths ratio ~ 20 from the core to the ends);
//   periodic:  128^3 uniform periodic.
// For each, with 1 and 2 threads: the fastest wall time of solve() over several repetitions,
// and in the same run the fastest time of one FFTW forward + inverse 3-D real transform of the same
// size (r2c + c2r, FFTW_MEASURE, same thread count) -- the ratio is the number that carries over.
// The stretched case is also timed with forced method variants, to show what the automatic
// choice buys. Usage: bench_poisson [repetitions=10]
#include <cblas.h>
#include <fftw3.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "flow/poisson.hpp"

namespace {

using fast::flow::PoissonAxis;
using fast::flow::PoissonAxisMethod;
using fast::flow::PoissonBoundary;
using fast::flow::PoissonOptions;
using fast::flow::PoissonPlanning;
using fast::flow::PoissonSolver;
using Clock = std::chrono::steady_clock;

// CPU seconds of this process (all threads): on a loaded machine the 1-thread figure is closer to
// the cost than the wall time.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Widths [m]: uniform h0 over the central `core` cells, growing by `growth` per cell outward.
std::vector<double> clustered_widths(int n, int core, double h0, double growth) {
  std::vector<double> w(n);
  const double c0 = 0.5 * (n - core), c1 = c0 + core;
  for (int i = 0; i < n; ++i) {
    const double centre = i + 0.5;
    const double outside = centre < c0 ? c0 - centre : centre > c1 ? centre - c1 : 0.0;
    w[i] = h0 * std::pow(growth, std::ceil(outside));
  }
  return w;
}

// The fastest repetition: on a shared machine the least disturbed one estimates the cost best.
double fastest(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

// One FFTW r2c + c2r pair on nx x ny x nz (FFTW_MEASURE, the threads set when made).
class FftPair {
 public:
  FftPair(int nx, int ny, int nz, int threads) : n_(static_cast<std::size_t>(nx) * ny * nz) {
    fftw_plan_with_nthreads(threads);
    real_ = fftw_alloc_real(n_);
    spec_ = fftw_alloc_complex(static_cast<std::size_t>(nx / 2 + 1) * ny * nz);
    fwd_ = fftw_plan_dft_r2c_3d(nz, ny, nx, real_, spec_, FFTW_MEASURE);
    inv_ = fftw_plan_dft_c2r_3d(nz, ny, nx, spec_, real_, FFTW_MEASURE);
    for (std::size_t c = 0; c < n_; ++c) real_[c] = std::sin(0.001 * static_cast<double>(c));
    seconds();
  }
  ~FftPair() {
    fftw_destroy_plan(fwd_);
    fftw_destroy_plan(inv_);
    fftw_free(real_);
    fftw_free(spec_);
  }
  FftPair(const FftPair&) = delete;
  FftPair& operator=(const FftPair&) = delete;
  // wall seconds of one forward + inverse (the inverse's 1/N scale is left out, as FFTW does);
  // cpu: the CPU seconds of it
  double seconds(double* cpu = nullptr) {
    const double c0 = cpu_seconds();
    const auto t0 = Clock::now();
    fftw_execute(fwd_);
    fftw_execute(inv_);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (cpu) *cpu = cpu_seconds() - c0;
    return wall;
  }

 private:
  std::size_t n_;
  double* real_ = nullptr;
  fftw_complex* spec_ = nullptr;
  fftw_plan fwd_ = nullptr, inv_ = nullptr;
};

struct SolveTiming {
  double seconds = 0.0;      // fastest solve [s]
  double cpu = 0.0;          // CPU time of the fastest-CPU solve [s]
  double fft_cpu = 0.0;      // CPU time of the fastest-CPU FFT pair [s]
  double fft_seconds = 0.0;  // fastest FFT pair, timed alternately with the solves [s]
  double relative_residual = 0.0;
  double setup_seconds = 0.0;
  std::size_t bytes = 0;
  std::string method;
  fast::flow::PoissonStageTimes stages;  // summed over the timed solves [s]
};

// Times solve() and the FFT pair alternately, so that both see the same machine load.
SolveTiming time_solve(const std::array<PoissonAxis, 3>& axes, const PoissonOptions& options, FftPair& fft, int reps) {
  SolveTiming out;
  const auto s0 = Clock::now();
  PoissonSolver solver(axes, options);
  out.setup_seconds = std::chrono::duration<double>(Clock::now() - s0).count();
  out.method = solver.method();
  out.bytes = solver.memory_bytes();
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  std::vector<double> f(solver.size());
  for (auto& x : f) x = g(rng);
  auto ws = solver.workspace();
  std::copy(f.begin(), f.end(), ws.begin());
  solver.solve(ws);  // warm-up
  std::vector<double> t, tf, c, cf;
  solver.reset_stage_times();
  for (int r = 0; r < reps; ++r) {
    double fc = 0.0;
    tf.push_back(fft.seconds(&fc));
    cf.push_back(fc);
    std::copy(f.begin(), f.end(), ws.begin());
    const double c0 = cpu_seconds();
    const auto t0 = Clock::now();
    solver.solve(ws);
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    c.push_back(cpu_seconds() - c0);
  }
  out.seconds = fastest(t);
  out.fft_seconds = fastest(tf);
  out.cpu = fastest(c);
  out.fft_cpu = fastest(cf);
  out.stages = solver.stage_times();
  double fmax = 0.0;
  for (double x : f) fmax = std::max(fmax, std::abs(x));
  out.relative_residual = solver.residual_max(ws, f) / fmax;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line by line, also into a file
  fftw_init_threads();

  // the two grids
  const double h0 = 0.01;  // core cell width [m]
  std::array<PoissonAxis, 3> stretched{PoissonAxis{clustered_widths(256, 96, h0, 1.04), PoissonBoundary::neumann},
                                       PoissonAxis{clustered_widths(128, 48, h0, 1.04), PoissonBoundary::neumann},
                                       PoissonAxis{clustered_widths(128, 48, h0, 1.04), PoissonBoundary::neumann}};
  std::array<PoissonAxis, 3> periodic{PoissonAxis{std::vector<double>(128, h0), PoissonBoundary::periodic},
                                      PoissonAxis{std::vector<double>(128, h0), PoissonBoundary::periodic},
                                      PoissonAxis{std::vector<double>(128, h0), PoissonBoundary::periodic}};
  const auto& w = stretched[0].widths;
  std::printf("# bench_poisson: %d repetitions, fastest wall time; stretched x widths %.4g..%.4g m (ratio %.1f)\n",
              reps, *std::min_element(w.begin(), w.end()), *std::max_element(w.begin(), w.end()),
              *std::max_element(w.begin(), w.end()) / *std::min_element(w.begin(), w.end()));

  using M = PoissonAxisMethod;
  struct Variant {
    const char* name;
    const std::array<PoissonAxis, 3>* axes;
    std::array<M, 3> methods;
    bool mirror, r2c;
    bool main;  // the two headline cases
  };
  const std::array<M, 3> automatic{M::automatic, M::automatic, M::automatic};
  const Variant variants[] = {
      {"256x128x128 stretched xyz, neumann (automatic)", &stretched, automatic, true, true, true},
      {"  same, no mirror split (= any asymmetric grid)", &stretched, automatic, false, true, false},
      {"  same, tridiagonal along z instead of x", &stretched, {M::eigen, M::eigen, M::tridiagonal}, true, true, false},
      {"  same, eigen in all three, no mirror split", &stretched, {M::eigen, M::eigen, M::eigen}, false, true, false},
      {"128^3 uniform periodic (automatic)", &periodic, automatic, true, true, true},
      {"  same, halfcomplex r2r instead of r2c", &periodic, automatic, true, false, false},
  };

  std::printf("\n%-48s %7s %9s %10s %6s %8s %8s %6s %8s %7s %6s\n", "case", "threads", "solve_ms", "fftpair_ms",
              "ratio", "cpu_ms", "fftcpu_ms", "ratio", "residual", "setup_s", "B/cell");
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    openblas_set_num_threads(threads);
    FftPair fft_big(256, 128, 128, threads), fft_cube(128, 128, 128, threads);
    for (const auto& v : variants) {
      PoissonOptions o;
      o.methods = v.methods;
      o.planning = PoissonPlanning::measure;
      o.threads = threads;
      o.mirror_symmetry = v.mirror;
      o.real_to_complex = v.r2c;
      const bool big = v.axes == &stretched;
      const auto r = time_solve(*v.axes, o, big ? fft_big : fft_cube, reps);
      const double cells = big ? 256.0 * 128 * 128 : 128.0 * 128 * 128;
      std::printf("%-48s %7d %9.2f %10.2f %6.2f %8.2f %8.2f %6.2f %8.1e %7.2f %6.1f\n", v.name, threads,
                  1e3 * r.seconds, 1e3 * r.fft_seconds, r.seconds / r.fft_seconds, 1e3 * r.cpu, 1e3 * r.fft_cpu,
                  r.cpu / r.fft_cpu, r.relative_residual, r.setup_seconds, static_cast<double>(r.bytes) / cells);
      const auto& st = r.stages;
      const double k = 1e3 / static_cast<double>(std::max(1L, st.solves));
      std::printf("    stages (mean ms): fftw %.2f, dgemm %.2f, pencil solve %.2f, copies %.2f\n", k * st.fftw_s,
                  k * st.eigen_s, k * st.pencils_s, k * st.copy_s);
      if (v.main) std::printf("    method: %s\n", r.method.c_str());
    }
  }
  std::printf(
      "\nratio = fastest solve / fastest FFTW r2c+c2r pair of the same size, timed alternately (target stretched: <= "
      "3)\n");
  std::printf("cpu_ms = CPU time of the process (all threads) for the fastest-CPU repetition; its ratio\n");
  std::printf("         is the better figure when the machine is shared (wall times then include waiting)\n");
  std::printf("residual = max |L p - (f - mean f)| / max |f| for a random f\n");
  return 0;
}
