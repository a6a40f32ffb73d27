#pragma once
// Fast direct solver of the discrete pressure Poisson equation L p = f on the whole box.
//
// Grid: tensor product of three 1-D cell-width lists (x, y, z), each uniform or stretched.
// Unknowns: one value per cell, stored as a flat array of nx*ny*nz doubles with x fastest,
//   index = i + nx*(j + ny*k)   (i < nx, j < ny, k < nz).
// Operator: the standard MAC (staggered) second-order Laplacian, the sum of three 1-D operators
//   (L_x p)_i = [ (p_{i+1}-p_i)/h_{i+1/2} - (p_i-p_{i-1})/h_{i-1/2} ] / w_i,
//   w_i the cell width [m], h_{i+1/2} = (w_i + w_{i+1})/2 the distance between centres [m];
//   Neumann: no flux through the two end faces; periodic: wraps, h_{-1/2} = (w_{n-1} + w_0)/2.
//   Units: p in whatever unit the caller uses, f in that unit per m^2.
// Singularity: with periodic and Neumann ends only, L has the constants as null space. solve()
//   removes the volume-weighted mean of f (the compatibility condition; for a divergence of a
//   velocity that satisfies the box's flux balance it is zero up to round-off) and returns the
//   p with zero volume-weighted mean. On uniform grids these are the plain means.
//
// Method (chosen per direction in the constructor, see PoissonAxisMethod):
//   fft          uniform periodic: FFT (r2c/c2r along x, complex along y/z, or real-to-
//                halfcomplex R2HC/HC2R when x is not periodic); eigenvalues -(4/h^2) sin^2(pi m/n).
//   dct          uniform Neumann: DCT-II forward / DCT-III inverse (FFTW REDFT10 / REDFT01),
//                eigenvalues -(4/h^2) sin^2(pi m/(2n)).
//   eigen        any width list ("fast diagonalization", Lynch, Rice & Thomas 1964): L_1 = W^-1 D
//                is similar to S = W^-1/2 D W^-1/2 (symmetric); S = Q Lambda Q^T by LAPACK
//                (dstev for Neumann, dsyev for periodic); forward transform Q^T W^1/2, inverse
//                W^-1/2 Q, applied with BLAS dgemm over the other two directions. Mirror-
//                symmetric widths (a refinement box centred in that direction) split the
//                transform into even and odd halves: half the flops (poisson_axis.hpp).
//   tridiagonal  at most one Neumann direction: after all other directions are transformed, one
//                tridiagonal (Thomas) solve per pair of wavenumbers (sigma = lambda_a + lambda_b);
//                the singular pencil (sigma = 0) is solved with its last value pinned and then
//                shifted to zero weighted mean. Factors computed on the fly (nothing per cell).
//   All FFTW directions are done by one multi-dimensional plan (guru interface): with x uniform
//   periodic, a real-to-complex one along x and the other periodic directions (nx/2+1 complex
//   values per line, then treated as 2(nx/2+1) real lines: the operator is real, so re and im
//   decouple) plus an r2r one for the DCT directions; otherwise one r2r plan in place.
//   automatic picks: FFTW in every uniform direction, the tridiagonal solve in the stretched
//   Neumann direction that saves the most dgemm work (the longest, counting a mirror-symmetric
//   one as half as long), eigen in the others; with no stretched Neumann direction, the slowest-
//   varying uniform Neumann one is solved by Thomas instead of a DCT (faster: see poisson.cpp).
//
// Cost: FFTW part O(N log n); eigen part 4 N n flops per eigen direction (forward + inverse,
//   2 N n when mirrored); tridiagonal part ~8 N flops and one division per value.
// Memory: one aligned input buffer (N doubles), a scratch field when a direction is eigen, the
//   r2c spectrum with complex x (each ~N doubles), the n x n transforms, small per-thread buffers.
//
// Threads: FFTW plans use omp_get_max_threads() (or PoissonOptions::threads) threads via
//   fftw3_omp; the tridiagonal and diagonal kernels are OpenMP loops over pencils/planes; dgemm
//   runs single-threaded inside OpenMP loops over chunks of pencils (~256 KB each, cache-sized),
//   so solve() sets OpenBLAS to 1 thread for its duration and restores the previous count.
//   (That switch is process-wide: two solvers solving at the same moment in different threads
//   may leave OpenBLAS at 1 thread.) One solve at a time per object (its buffers are members).
// No allocation in solve(): every plan and work array is made in the constructor. With
//   PoissonPlanning::estimate a solve is bitwise reproducible for a given thread count.
// Measured speed and accuracy: docs/performance-poisson.md, docs/validation/poisson.md.
//
// Several MPI ranks: PencilPoisson (poisson_pencil.hpp) solves the same problem on x-pencils with
//   transposes; this solver is the one-rank path (its fused plans are faster) and its reference.

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace fast::flow {

enum class PoissonBoundary { periodic, neumann };

// One direction of the grid: the cell widths [m] (n >= 1 values, positive, finite) and the
// boundary condition at both ends of that direction.
struct PoissonAxis {
  std::vector<double> widths;
  PoissonBoundary bc;
};

// How one direction is treated (automatic = the solver's choice; the others force a path, which
// must be valid: fft needs uniform periodic, dct uniform Neumann, tridiagonal Neumann and at most
// one such direction; eigen always works).
enum class PoissonAxisMethod { automatic, fft, dct, eigen, tridiagonal };

// FFTW planning rigour: estimate plans instantly, measure times candidates (slower to build,
// faster to run), patient more so. Wisdom is never read from or written to disk.
enum class PoissonPlanning { estimate, measure, patient };

struct PoissonOptions {
  std::array<PoissonAxisMethod, 3> methods{PoissonAxisMethod::automatic, PoissonAxisMethod::automatic,
                                           PoissonAxisMethod::automatic};
  PoissonPlanning planning = PoissonPlanning::measure;
  int threads = 0;  // FFTW and OpenMP threads; 0 = omp_get_max_threads(); at most one per 16384 cells
  // eigen directions with mirror-symmetric widths split into even and odd halves (half the work)
  bool mirror_symmetry = true;
  // x uniform periodic: real-to-complex FFT along x (half the work of the halfcomplex r2r)
  bool real_to_complex = true;
  // Thomas along x with y eigen: the y-transforms and the Thomas solve done plane by plane in cache
  bool fuse_planes = true;
};

// Wall time [s] spent in solve() per stage, summed over calls since construction or reset.
struct PoissonStageTimes {
  double fftw_s = 0.0;     // FFT/DCT directions, forward + inverse
  double eigen_s = 0.0;    // dgemm transforms, forward + inverse
  double pencils_s = 0.0;  // tridiagonal or diagonal solve
  double copy_s = 0.0;     // copies through the aligned buffer (0 for aligned arrays)
  long solves = 0;
};

struct PoissonPlans;  // FFTW plans (poisson.cpp), kept out of this header

class PoissonSolver {
 public:
  explicit PoissonSolver(const std::array<PoissonAxis, 3>& axes);
  PoissonSolver(const std::array<PoissonAxis, 3>& axes, const PoissonOptions& options);
  ~PoissonSolver();
  PoissonSolver(const PoissonSolver&) = delete;
  PoissonSolver& operator=(const PoissonSolver&) = delete;
  PoissonSolver(PoissonSolver&&) noexcept;
  PoissonSolver& operator=(PoissonSolver&&) noexcept;

  // Solve L p = f - mean(f) in place: on entry f [unit/m^2], on exit p [unit], zero weighted mean.
  // Size nx*ny*nz, index i + nx*(j + ny*k). Any array works; one whose SIMD alignment differs
  // from FFTW's is copied through an internal buffer (see workspace()).
  void solve(std::span<double> f_in_p_out);

  // max over cells of |(L p)_c - (f_c - mean(f))|, mean = volume-weighted mean of f [unit/m^2].
  double residual_max(std::span<const double> p, std::span<const double> f) const;

  // One line: the method per direction, e.g. "x: dct (n=256, uniform neumann); y: ...".
  std::string method() const;

  // An internal, FFTW-aligned array of nx*ny*nz doubles: fill it with f and call
  // solve(workspace()) to avoid any copy.
  std::span<double> workspace();

  // Grid size per direction and total.
  std::array<int, 3> shape() const { return n_; }
  std::size_t size() const { return total_; }
  // The method actually used per direction (never automatic).
  std::array<PoissonAxisMethod, 3> methods() const { return method_; }
  // Time per stage (see PoissonStageTimes); reset_stage_times() zeroes it.
  const PoissonStageTimes& stage_times() const { return times_; }
  void reset_stage_times() { times_ = {}; }
  // Bytes of work arrays the solver holds (buffers, pivots, transforms; FFTW's own not counted).
  std::size_t memory_bytes() const;

 private:
  // One direction compiled: sizes, metric, eigenvalues and (eigen) transforms.
  struct Axis {
    int n = 0;
    PoissonBoundary bc = PoissonBoundary::neumann;
    bool uniform = false;
    std::vector<double> widths;       // w_i [m], n
    std::vector<double> lower;        // coefficient of p_{i-1} in (L p)_i [1/m^2], n (0 at a Neumann end)
    std::vector<double> upper;        // coefficient of p_{i+1} in (L p)_i [1/m^2], n
    std::vector<double> eigenvalues;  // of L in the transformed basis [1/m^2], n (unused if tridiagonal)
    int zero_mode = 0;                // index of the zero eigenvalue
    // eigen transforms (poisson_axis.hpp, AxisEigen): full n x n, or even/odd blocks when mirrored
    bool mirrored = false;
    int n_even = 0;
    std::vector<double> forward, inverse;          // Q^T W^1/2 [m^1/2], W^-1/2 Q [m^-1/2] (or even blocks)
    std::vector<double> forward_odd, inverse_odd;  // odd blocks when mirrored
  };

  void eigen_transform(int d, bool forward, const double* in, double* out);
  void solve_diagonal(double* data) const;
  void solve_tridiagonal(double* data);
  void solve_planes_fused(double* data);
  void precompute_pivots();

  std::array<int, 3> n_{};
  std::size_t total_ = 0;
  std::array<Axis, 3> axis_;
  std::array<PoissonAxisMethod, 3> method_{};
  int tridiagonal_axis_ = -1;    // direction solved by Thomas, -1 if none
  std::vector<int> eigen_axes_;  // directions transformed by dgemm, in forward order
  double spectral_scale_ = 1.0;  // 1 / (product of FFTW normalisations: n for fft, 2n for dct)
  double total_volume_ = 0.0;    // sum of cell volumes [m^3]
  int threads_ = 1;
  // working layout of the transformed data: as p, except with complex x (r2c along x):
  // wn_[0] = 2*(nx/2+1) doubles per x-line (re, im of each wavenumber)
  bool complex_x_ = false;
  std::array<int, 3> wn_{};
  std::size_t work_total_ = 0;
  std::array<std::vector<double>, 3> work_lambda_;  // eigenvalue per working index [1/m^2], wn_[d]
  std::vector<std::size_t> singular_pencils_;       // tridiagonal: offsets of the sigma = 0 pencils
  PoissonStageTimes times_;

  std::unique_ptr<PoissonPlans> plans_;  // FFTW forward/inverse plans and aligned buffers
  std::vector<double> pencil_sigma_;     // tridiagonal: shift sigma per pencil [1/m^2], N / n_t
  std::vector<double> sweep_;            // tridiagonal: per-thread sweep buffers (factors, transposed lanes)
  bool fused_planes_ = false;            // y-transform + Thomas along x + inverse y-transform per z-plane
  std::vector<double> fused_;            // per thread: fold buffer, transformed plane (nx*ny each), lanes
  std::vector<double> chunks_;           // eigen transforms: per-thread folded chunk, threads x kChunkDoubles
};

}  // namespace fast::flow
