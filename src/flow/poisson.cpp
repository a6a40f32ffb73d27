// Fast direct pressure Poisson solver: FFT/DCT + fast diagonalization + one tridiagonal direction.
// See poisson.hpp for the operator, the layout and the method.
#include "flow/poisson.hpp"

#include <cblas.h>
#include <fftw3.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numeric>
#include <sstream>
#include <utility>

#include "core/error.hpp"
#include "flow/poisson_axis.hpp"

namespace fast::flow {

std::mutex& poisson_detail::fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

void poisson_detail::fftw_threads_once() {
  static std::once_flag flag;
  std::call_once(flag, [] { fftw_init_threads(); });
}

namespace {

using poisson_detail::fftw_planner_mutex;
using poisson_detail::fftw_threads_once;

const char* axis_name(int d) {
  return d == 0 ? "x" : d == 1 ? "y" : "z";
}

const char* method_name(PoissonAxisMethod m) {
  switch (m) {
    case PoissonAxisMethod::automatic:
      return "automatic";
    case PoissonAxisMethod::fft:
      return "fft";
    case PoissonAxisMethod::dct:
      return "dct";
    case PoissonAxisMethod::eigen:
      return "eigen";
    case PoissonAxisMethod::tridiagonal:
      return "tridiagonal";
  }
  return "?";
}

bool is_spectral(PoissonAxisMethod m) {
  return m == PoissonAxisMethod::fft || m == PoissonAxisMethod::dct;
}

// x-pencils solved together (as SIMD lanes, through a transposed buffer) when the tridiagonal
// direction is x: their recurrences run side by side, and a 2 KB stride never hits the cache.
constexpr int kLanes = 16;
// Pencils per block (doubles of one row) in the tridiagonal sweep along y or z.
constexpr std::size_t kSweepBlock = 128;
// Doubles per chunk of pencils in the eigen transforms (256 KB: stays in L2 between fold and dgemm).
constexpr std::size_t kChunkDoubles = 32768;
// Cells per thread below which fewer threads are used.
constexpr std::size_t kSmallGridCells = 16384;

// One block of r rows, a column-major r x n matrix (leading dimensions ld_src, ld_dst),
// transformed along its n columns: dst = src * M^T, or with the even/odd split (mirrored) the
// fold into buf (r x n) and two half-size products (see poisson_axis.hpp). buf: r * n doubles.
void transform_rows(int n, int ne, const double* m_even, const double* m_odd, bool mirrored, bool forward,
                    const double* src, int ld_src, double* dst, int ld_dst, int r, double* buf) {
  const int no = n - ne;
  const std::size_t rb = static_cast<std::size_t>(r);  // leading dimension of buf
  const std::size_t ls = static_cast<std::size_t>(ld_src), lt = static_cast<std::size_t>(ld_dst);
  if (!mirrored) {
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, r, n, n, 1.0, src, ld_src, m_even, n, 0.0, dst, ld_dst);
  } else if (forward) {
    for (int i = 0; i < no; ++i) {
      const double* lo = src + i * ls;
      const double* hi = src + (n - 1 - i) * ls;
      double* ue = buf + i * rb;
      double* uo = buf + (ne + i) * rb;
#pragma omp simd
      for (std::size_t q = 0; q < rb; ++q) {
        ue[q] = lo[q] + hi[q];
        uo[q] = lo[q] - hi[q];
      }
    }
    if (ne > no) std::memcpy(buf + no * rb, src + no * ls, rb * sizeof(double));
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, r, ne, ne, 1.0, buf, r, m_even, ne, 0.0, dst, ld_dst);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, r, no, no, 1.0, buf + ne * rb, r, m_odd, no, 0.0,
                dst + ne * lt, ld_dst);
  } else {
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, r, ne, ne, 1.0, src, ld_src, m_even, ne, 0.0, buf, r);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, r, no, no, 1.0, src + ne * ls, ld_src, m_odd, no, 0.0,
                buf + ne * rb, r);
    for (int i = 0; i < no; ++i) {
      const double* ue = buf + i * rb;
      const double* uo = buf + (ne + i) * rb;
      double* lo = dst + i * lt;
      double* hi = dst + (n - 1 - i) * lt;
#pragma omp simd
      for (std::size_t q = 0; q < rb; ++q) {
        lo[q] = ue[q] + uo[q];
        hi[q] = ue[q] - uo[q];
      }
    }
    if (ne > no) std::memcpy(dst + no * lt, buf + no * rb, rb * sizeof(double));
  }
}

// Thomas solve of up to kLanes contiguous pencils (first, first + line, ...; line = n), each
// (L_x + sigma_b) p = s f, transposed into lanes[m][b] so that the sweeps run as SIMD over b.
// lanes: 2 * kLanes * n doubles (values and factors c_m). See solve_tridiagonal for the recurrences.
void thomas_lanes(double* first, std::size_t count, const double* sigma_in, int n, const double* lower,
                  const double* upper, double s, double* lanes) {
  const std::size_t line = static_cast<std::size_t>(n);
  double* c = lanes + static_cast<std::size_t>(kLanes) * n;
  double sigma[kLanes];
  for (std::size_t b = 0; b < kLanes; ++b) sigma[b] = b < count ? sigma_in[b] : -1.0;  // padding: regular
  for (std::size_t b = 0; b < count; ++b) {
    const double* src = first + b * line;
    for (int m = 0; m < n; ++m) lanes[m * kLanes + b] = src[m];
  }
  for (std::size_t b = count; b < kLanes; ++b)
    for (int m = 0; m < n; ++m) lanes[m * kLanes + b] = 0.0;
  for (int m = 0; m < n; ++m) {
    double* cur = lanes + m * kLanes;
    double* cm = c + m * kLanes;
    const double lm = m > 0 ? lower[m] : 0.0, um = upper[m], dm = -(lower[m] + upper[m]);
    if (m == 0) {
#pragma omp simd
      for (int b = 0; b < kLanes; ++b) {
        const double inv = (n == 1 && sigma[b] == 0.0) ? 0.0 : 1.0 / (dm + sigma[b]);
        cur[b] = s * cur[b] * inv;
        cm[b] = um * inv;
      }
    } else {
      const bool last = m == n - 1;
#pragma omp simd
      for (int b = 0; b < kLanes; ++b) {
        const double beta = dm + sigma[b] - lm * cm[b - kLanes];
        const double inv = (last && sigma[b] == 0.0) ? 0.0 : 1.0 / beta;
        cur[b] = (s * cur[b] - lm * cur[b - kLanes]) * inv;
        cm[b] = um * inv;
      }
    }
  }
  for (int m = n - 2; m >= 0; --m) {
    double* cur = lanes + m * kLanes;
    const double* cm = c + m * kLanes;
#pragma omp simd
    for (int b = 0; b < kLanes; ++b) cur[b] -= cm[b] * cur[b + kLanes];
  }
  for (std::size_t b = 0; b < count; ++b) {
    double* dst = first + b * line;
    for (int m = 0; m < n; ++m) dst[m] = lanes[m * kLanes + b];
  }
}

}  // namespace

// FFTW plans and the aligned arrays they were made for.
struct PoissonPlans {
  double* field = nullptr;      // N doubles: input buffer for misaligned user arrays (workspace())
  double* spectrum = nullptr;   // complex x: the r2c output, work-shape doubles (else null)
  double* scratch = nullptr;    // work-shape doubles: second array of the dgemm ping-pong (eigen only)
  fftw_plan forward = nullptr;  // r2r (R2HC / REDFT10) over the FFTW directions (complex x: DCT ones)
  fftw_plan inverse = nullptr;  // r2r (HC2R / REDFT01)
  fftw_plan r2c = nullptr;      // complex x: real -> complex over x and the other FFT directions
  fftw_plan c2r = nullptr;      // complex x: complex -> real
  int alignment = 0;            // fftw_alignment_of(field)

  ~PoissonPlans() {
    std::lock_guard lock(fftw_planner_mutex());
    for (fftw_plan p : {forward, inverse, r2c, c2r})
      if (p) fftw_destroy_plan(p);
    fftw_free(field);
    fftw_free(spectrum);
    fftw_free(scratch);
  }
};

PoissonSolver::PoissonSolver(const std::array<PoissonAxis, 3>& axes) : PoissonSolver(axes, PoissonOptions{}) {}
PoissonSolver::~PoissonSolver() = default;
PoissonSolver::PoissonSolver(PoissonSolver&&) noexcept = default;
PoissonSolver& PoissonSolver::operator=(PoissonSolver&&) noexcept = default;

PoissonSolver::PoissonSolver(const std::array<PoissonAxis, 3>& axes, const PoissonOptions& options) {
  using poisson_detail::axis_coefficients;
  // 1. validate the widths
  for (int d = 0; d < 3; ++d) {
    const auto& w = axes[d].widths;
    if (w.empty())
      throw InputError(ErrorContext{.key = std::string("poisson.") + axis_name(d) + ".widths",
                                    .value = "0 cells",
                                    .expected = "at least 1 cell"});
    if (w.size() > 1u << 24)
      throw InputError(ErrorContext{.key = std::string("poisson.") + axis_name(d) + ".widths",
                                    .value = std::to_string(w.size()) + " cells",
                                    .expected = "at most 16777216 cells"});
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (!std::isfinite(w[i]) || !(w[i] > 0.0)) {
        std::ostringstream v;
        v << w[i];
        throw InputError(
            ErrorContext{.key = std::string("poisson.") + axis_name(d) + ".widths[" + std::to_string(i) + "]",
                         .value = v.str(),
                         .expected = "a positive finite cell width in m"});
      }
    }
    if (axes[d].bc != PoissonBoundary::periodic && axes[d].bc != PoissonBoundary::neumann)
      throw InputError(
          ErrorContext{.key = std::string("poisson.") + axis_name(d) + ".bc", .expected = "periodic or neumann"});
  }
  if (options.threads < 0)
    throw InputError(ErrorContext{.key = "poisson.threads",
                                  .value = std::to_string(options.threads),
                                  .expected = ">= 0 (0 = all OpenMP threads)"});
  threads_ = options.threads > 0 ? options.threads : std::max(1, omp_get_max_threads());

  // 2. compile each direction: coefficients, uniformity
  total_ = 1;
  total_volume_ = 1.0;
  for (int d = 0; d < 3; ++d) {
    Axis& a = axis_[d];
    a.n = static_cast<int>(axes[d].widths.size());
    a.bc = axes[d].bc;
    a.widths = axes[d].widths;
    a.uniform = poisson_detail::widths_uniform(a.widths);
    auto c = axis_coefficients(a.widths, a.bc == PoissonBoundary::periodic);
    a.lower = std::move(c.lower);
    a.upper = std::move(c.upper);
    n_[d] = a.n;
    total_ *= static_cast<std::size_t>(a.n);
    total_volume_ *= std::accumulate(a.widths.begin(), a.widths.end(), 0.0);
  }
  // small grids: one thread per kSmallGridCells cells at most (fork/join costs more than the work)
  threads_ = static_cast<int>(std::clamp<std::size_t>(total_ / kSmallGridCells, 1, threads_));

  // 3. choose (or check) the method of each direction
  for (int d = 0; d < 3; ++d) {
    const Axis& a = axis_[d];
    const bool periodic = a.bc == PoissonBoundary::periodic;
    PoissonAxisMethod m = options.methods[d];
    const std::string key = std::string("poisson.") + axis_name(d) + ".method";
    if (m == PoissonAxisMethod::fft && !(periodic && a.uniform))
      throw InputError(ErrorContext{.key = key, .value = "fft", .expected = "a uniform periodic direction for fft"});
    if (m == PoissonAxisMethod::dct && !(!periodic && a.uniform))
      throw InputError(ErrorContext{.key = key, .value = "dct", .expected = "a uniform Neumann direction for dct"});
    if (m == PoissonAxisMethod::tridiagonal && periodic)
      throw InputError(
          ErrorContext{.key = key, .value = "tridiagonal", .expected = "a Neumann direction for tridiagonal"});
    if (m == PoissonAxisMethod::automatic && a.uniform) m = periodic ? PoissonAxisMethod::fft : PoissonAxisMethod::dct;
    method_[d] = m;
  }
  const int forced_tridiagonal =
      static_cast<int>(std::count(method_.begin(), method_.end(), PoissonAxisMethod::tridiagonal));
  if (forced_tridiagonal > 1)
    throw InputError(ErrorContext{.key = "poisson.method",
                                  .value = std::to_string(forced_tridiagonal) + " tridiagonal directions",
                                  .expected = "at most one tridiagonal direction"});
  if (forced_tridiagonal == 0) {
    // the stretched Neumann direction whose eigen transform would cost the most (4 N n flops,
    // half when mirror-symmetric) is solved by Thomas instead; on a tie the slower-varying index
    // (its pencils are vectorised across contiguous data)
    auto eigen_cost = [&](int d) {
      const bool split = options.mirror_symmetry && axis_[d].n >= 2 && poisson_detail::widths_mirrored(axis_[d].widths);
      return split ? (axis_[d].n + 1) / 2 : axis_[d].n;
    };
    int best = -1;
    for (int d = 0; d < 3; ++d)
      if (method_[d] == PoissonAxisMethod::automatic && axis_[d].bc == PoissonBoundary::neumann &&
          (best < 0 || eigen_cost(d) >= eigen_cost(best)))
        best = d;
    // no stretched one: the slowest-varying uniform Neumann direction (faster than a DCT there:
    // docs/performance-poisson.md)
    for (int d = 2; d >= 0 && best < 0; --d)
      if (options.methods[d] == PoissonAxisMethod::automatic && method_[d] == PoissonAxisMethod::dct) best = d;
    if (best >= 0) method_[best] = PoissonAxisMethod::tridiagonal;
  }
  for (int d = 0; d < 3; ++d)
    if (method_[d] == PoissonAxisMethod::automatic) method_[d] = PoissonAxisMethod::eigen;
  for (int d = 0; d < 3; ++d)
    if (method_[d] == PoissonAxisMethod::tridiagonal) tridiagonal_axis_ = d;

  // 4. spectra: closed form for FFTW directions, LAPACK for eigen directions
  spectral_scale_ = 1.0;
  for (int d = 0; d < 3; ++d) {
    Axis& a = axis_[d];
    const bool periodic = a.bc == PoissonBoundary::periodic;
    if (is_spectral(method_[d])) {
      const double h = std::accumulate(a.widths.begin(), a.widths.end(), 0.0) / a.n;
      a.eigenvalues = poisson_detail::uniform_eigenvalues(a.n, h, periodic);
      a.zero_mode = 0;
      spectral_scale_ /= periodic ? a.n : 2.0 * a.n;
    } else if (method_[d] == PoissonAxisMethod::eigen) {
      auto e = poisson_detail::axis_eigen(a.widths, periodic, options.mirror_symmetry);
      a.eigenvalues = std::move(e.eigenvalues);
      a.zero_mode = e.zero_mode;
      a.mirrored = e.mirrored;
      a.n_even = e.n_even;
      a.forward = std::move(e.forward);
      a.inverse = std::move(e.inverse);
      a.forward_odd = std::move(e.forward_odd);
      a.inverse_odd = std::move(e.inverse_odd);
      eigen_axes_.push_back(d);
    }
  }

  // 5. the working layout. With x uniform periodic the r2c transform along x gives nx/2+1
  // complex values per line, stored as 2*(nx/2+1) doubles (re, im): every later stage treats
  // them as real lines (re and im decouple: the operator is real), with x eigenvalue lambda[r/2].
  complex_x_ = method_[0] == PoissonAxisMethod::fft && n_[0] >= 2 && options.real_to_complex;
  wn_ = n_;
  if (complex_x_) wn_[0] = 2 * (n_[0] / 2 + 1);
  work_total_ = static_cast<std::size_t>(wn_[0]) * wn_[1] * wn_[2];
  for (int d = 0; d < 3; ++d) {
    work_lambda_[d] = axis_[d].eigenvalues;
    if (d == 0 && complex_x_) {
      work_lambda_[0].resize(wn_[0]);
      for (int r = 0; r < wn_[0]; ++r) work_lambda_[0][r] = axis_[0].eigenvalues[r / 2];
    }
  }

  // 6. buffers and FFTW plans (the FFTW directions together in one multi-dimensional plan)
  plans_ = std::make_unique<PoissonPlans>();
  auto zeroed = [](std::size_t n) {
    double* p = fftw_alloc_real(n);
    if (!p) throw RuntimeError("poisson: out of memory for work arrays");
    std::fill(p, p + n, 0.0);
    return p;
  };
  plans_->field = zeroed(total_);
  if (!eigen_axes_.empty()) plans_->scratch = zeroed(work_total_);  // only the dgemm ping-pong needs it
  if (complex_x_) plans_->spectrum = zeroed(work_total_);
  plans_->alignment = fftw_alignment_of(plans_->field);
  {
    const unsigned flags = options.planning == PoissonPlanning::estimate  ? FFTW_ESTIMATE
                           : options.planning == PoissonPlanning::measure ? FFTW_MEASURE
                                                                          : FFTW_PATIENT;
    const std::array<int, 3> stride{1, n_[0], n_[0] * n_[1]};              // physical layout [doubles]
    const std::array<int, 3> wstride{1, wn_[0], wn_[0] * wn_[1]};          // working layout [doubles]
    const std::array<int, 3> cstride{1, wn_[0] / 2, wn_[0] / 2 * wn_[1]};  // working layout [complex]
    // r2r over the FFTW directions (complex x: only the DCT ones, on the working layout)
    std::vector<fftw_iodim> dims, howmany;
    std::vector<fftw_r2r_kind> kind_fwd, kind_inv;
    for (int d = 2; d >= 0; --d) {  // slowest first, as FFTW prefers
      const int st = complex_x_ ? wstride[d] : stride[d];
      const fftw_iodim dim{wn_[d], st, st};
      const bool r2r = complex_x_ ? method_[d] == PoissonAxisMethod::dct : is_spectral(method_[d]);
      if (r2r) {
        dims.push_back(dim);
        const bool periodic = method_[d] == PoissonAxisMethod::fft;
        kind_fwd.push_back(periodic ? FFTW_R2HC : FFTW_REDFT10);
        kind_inv.push_back(periodic ? FFTW_HC2R : FFTW_REDFT01);
      } else {
        howmany.push_back(dim);
      }
    }
    // complex x: r2c / c2r over x and the other FFT directions (x last: the halved one)
    std::vector<fftw_iodim> cdims, chowmany, cdims_inv, chowmany_inv;
    if (complex_x_) {
      for (int d = 2; d >= 0; --d) {
        const int n = n_[d];
        if (method_[d] == PoissonAxisMethod::fft) {
          cdims.push_back({n, stride[d], cstride[d]});
          cdims_inv.push_back({n, cstride[d], stride[d]});
        } else {
          chowmany.push_back({n, stride[d], cstride[d]});
          chowmany_inv.push_back({n, cstride[d], stride[d]});
        }
      }
    }
    if (!dims.empty() || complex_x_) {
      fftw_threads_once();
      std::lock_guard lock(fftw_planner_mutex());
      fftw_plan_with_nthreads(threads_);
      if (!dims.empty()) {
        double* buf = complex_x_ ? plans_->spectrum : plans_->field;
        plans_->forward =
            fftw_plan_guru_r2r(static_cast<int>(dims.size()), dims.data(), static_cast<int>(howmany.size()),
                               howmany.data(), buf, buf, kind_fwd.data(), flags);
        plans_->inverse =
            fftw_plan_guru_r2r(static_cast<int>(dims.size()), dims.data(), static_cast<int>(howmany.size()),
                               howmany.data(), buf, buf, kind_inv.data(), flags);
        if (!plans_->forward || !plans_->inverse) throw RuntimeError("poisson: FFTW could not plan the transforms");
      }
      if (complex_x_) {
        auto* spec = reinterpret_cast<fftw_complex*>(plans_->spectrum);
        plans_->r2c =
            fftw_plan_guru_dft_r2c(static_cast<int>(cdims.size()), cdims.data(), static_cast<int>(chowmany.size()),
                                   chowmany.data(), plans_->field, spec, flags);
        plans_->c2r = fftw_plan_guru_dft_c2r(static_cast<int>(cdims_inv.size()), cdims_inv.data(),
                                             static_cast<int>(chowmany_inv.size()), chowmany_inv.data(), spec,
                                             plans_->field, flags);
        if (!plans_->r2c || !plans_->c2r) throw RuntimeError("poisson: FFTW could not plan the r2c transforms");
      }
    }
    std::fill(plans_->field, plans_->field + total_, 0.0);
  }

  // 7. tridiagonal shifts per pencil; per-thread buffers of the sweeps and the eigen transforms
  if (tridiagonal_axis_ >= 0) precompute_pivots();
  if (!eigen_axes_.empty()) {
    std::size_t chunk = 0;
    for (int d : eigen_axes_) chunk = std::max(chunk, std::max<std::size_t>(kChunkDoubles, axis_[d].n));
    chunks_.assign(chunk * threads_, 0.0);
  }
  // Thomas along x with y eigen: y-transform, Thomas and inverse y-transform plane by plane while
  // the plane is in cache (two passes over memory fewer)
  fused_planes_ = options.fuse_planes && tridiagonal_axis_ == 0 && method_[1] == PoissonAxisMethod::eigen;
  if (fused_planes_) {
    const std::size_t plane = static_cast<std::size_t>(wn_[0]) * wn_[1];
    fused_.assign((2 * plane + 2 * static_cast<std::size_t>(kLanes) * wn_[0]) * threads_, 0.0);
  }
}

// The shift of every pencil of the tridiagonal direction t: sigma = the sum of the other two
// directions' eigenvalues (working layout), in pencil order [outer][inner]; and the singular
// pencils (sigma = 0 exactly: every other eigenvalue is negative): one, or two with complex x
// (the zero imaginary part of the mean mode). Per-thread sweep buffers.
void PoissonSolver::precompute_pivots() {
  const int t = tridiagonal_axis_;
  const int n = axis_[t].n;
  const int a = (t + 1) % 3, b = (t + 2) % 3;
  const std::array<std::size_t, 3> stride{1, static_cast<std::size_t>(wn_[0]),
                                          static_cast<std::size_t>(wn_[0]) * wn_[1]};
  const std::size_t inner = stride[t], line = inner * n;
  pencil_sigma_.assign(work_total_ / n, 0.0);
  singular_pencils_.clear();
  for (int ib = 0; ib < wn_[b]; ++ib)
    for (int ia = 0; ia < wn_[a]; ++ia) {
      const std::size_t offset = ia * stride[a] + ib * stride[b];  // of the pencil's first value
      const double sigma = work_lambda_[a][ia] + work_lambda_[b][ib];
      pencil_sigma_[(offset / line) * inner + offset % line] = sigma;
      if (sigma == 0.0) singular_pencils_.push_back(offset);
    }
  // t = x: transposed pencils and their factors; else: the factors of one block of pencils
  const std::size_t per_thread = t == 0 ? 2 * static_cast<std::size_t>(kLanes) * n
                                        : static_cast<std::size_t>(n) * std::min<std::size_t>(inner, kSweepBlock);
  sweep_.assign(per_thread * threads_, 0.0);
}

std::size_t PoissonSolver::memory_bytes() const {
  std::size_t doubles = total_ + ((complex_x_ ? 1 : 0) + (eigen_axes_.empty() ? 0 : 1)) * work_total_ +
                        pencil_sigma_.size() + sweep_.size() + chunks_.size() + fused_.size();
  for (const Axis& a : axis_)
    doubles += a.widths.size() + a.lower.size() + a.upper.size() + a.eigenvalues.size() + a.forward.size() +
               a.inverse.size() + a.forward_odd.size() + a.inverse_odd.size();
  return doubles * sizeof(double);
}

std::span<double> PoissonSolver::workspace() {
  return {plans_->field, total_};
}

// out = (transform of direction d applied along d) in, in != out; forward: physical ->
// transformed, else back. The array is cut into cache-sized chunks of pencils; each OpenMP thread
// folds its chunk (mirrored directions) into its buffer and calls single-threaded dgemm on it.
void PoissonSolver::eigen_transform(int d, bool forward, const double* in, double* out) {
  const Axis& a = axis_[d];
  const int n = a.n, ne = a.n_even, no = n - a.n_even;
  const double* m_even = forward ? a.forward.data() : a.inverse.data();
  const double* m_odd = forward ? a.forward_odd.data() : a.inverse_odd.data();
  const bool mirrored = a.mirrored;
  double* buffers = chunks_.data();
  const std::size_t chunk_doubles = chunks_.size() / threads_;

  if (d == 0) {
    // columns = x-pencils, data (n x cols) column-major; transformed = M * physical
    const std::size_t cols = work_total_ / n;
    const std::size_t width = std::max<std::size_t>(1, chunk_doubles / n);
    const std::size_t tasks = (cols + width - 1) / width;
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::size_t task = 0; task < tasks; ++task) {
      const std::size_t c0 = task * width;
      const int c = static_cast<int>(std::min(width, cols - c0));
      const double* src = in + c0 * n;
      double* dst = out + c0 * n;
      double* buf = buffers + static_cast<std::size_t>(omp_get_thread_num()) * chunk_doubles;
      if (!mirrored) {
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, c, n, 1.0, m_even, n, src, n, 0.0, dst, n);
      } else if (forward) {
        for (int col = 0; col < c; ++col) {
          const double* f = src + static_cast<std::size_t>(col) * n;
          double* u = buf + static_cast<std::size_t>(col) * n;
          for (int i = 0; i < no; ++i) {
            u[i] = f[i] + f[n - 1 - i];
            u[ne + i] = f[i] - f[n - 1 - i];
          }
          if (ne > no) u[no] = f[no];
        }
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ne, c, ne, 1.0, m_even, ne, buf, n, 0.0, dst, n);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, no, c, no, 1.0, m_odd, no, buf + ne, n, 0.0, dst + ne,
                    n);
      } else {
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ne, c, ne, 1.0, m_even, ne, src, n, 0.0, buf, n);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, no, c, no, 1.0, m_odd, no, src + ne, n, 0.0, buf + ne,
                    n);
        for (int col = 0; col < c; ++col) {
          const double* u = buf + static_cast<std::size_t>(col) * n;
          double* f = dst + static_cast<std::size_t>(col) * n;
          for (int i = 0; i < no; ++i) {
            f[i] = u[i] + u[ne + i];
            f[n - 1 - i] = u[i] - u[ne + i];
          }
          if (ne > no) f[no] = u[no];
        }
      }
    }
    return;
  }

  // d = 1 (per z-plane, rows = x) or d = 2 (rows = x*y): data (rows x n) column-major with
  // leading dimension ld; transformed = physical * M^T
  const std::size_t rows = d == 1 ? wn_[0] : static_cast<std::size_t>(wn_[0]) * wn_[1];
  const std::size_t planes = d == 1 ? wn_[2] : 1;
  const std::size_t ld = rows, plane_size = rows * n;
  const std::size_t height = std::min(rows, std::max<std::size_t>(1, chunk_doubles / n));
  const std::size_t per_plane = (rows + height - 1) / height;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t task = 0; task < planes * per_plane; ++task) {
    const std::size_t q0 = (task % per_plane) * height;
    const int r = static_cast<int>(std::min(height, rows - q0));
    const std::size_t offset = (task / per_plane) * plane_size + q0;
    double* buf = buffers + static_cast<std::size_t>(omp_get_thread_num()) * chunk_doubles;
    transform_rows(n, ne, m_even, m_odd, mirrored, forward, in + offset, static_cast<int>(ld), out + offset,
                   static_cast<int>(ld), r, buf);
  }
}

// Every direction transformed: p_hat = s f_hat / (lambda_x + lambda_y + lambda_z), zero mode -> 0.
void PoissonSolver::solve_diagonal(double* data) const {
  const int nx = wn_[0], ny = wn_[1], nz = wn_[2];
  const double* lx = work_lambda_[0].data();
  const double* ly = work_lambda_[1].data();
  const double* lz = work_lambda_[2].data();
  const double s = spectral_scale_;
#pragma omp parallel for num_threads(threads_) collapse(2) schedule(static)
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      double* row = data + static_cast<std::size_t>(nx) * (j + static_cast<std::size_t>(ny) * k);
      const double lyz = ly[j] + lz[k];
      for (int i = 0; i < nx; ++i) {
        const double lambda = lx[i] + lyz;
        // the sum is zero only for the mean mode (every other eigenvalue is negative): p-hat = 0
        row[i] = lambda != 0.0 ? row[i] * s / lambda : 0.0;
      }
    }
  }
}

// Thomas solve of (L_t + sigma) p = s f along the tridiagonal direction t for every pencil, the
// factors computed on the fly (no stored pivots: a division per value costs less than reading
// them from memory):
//   beta_0 = d_0 + sigma,  beta_m = d_m + sigma - lower_m c_{m-1},  c_m = upper_m / beta_m,
//   g_0 = s f_0 / beta_0,  g_m = (s f_m - lower_m g_{m-1}) / beta_m,
//   p_{n-1} = g_{n-1},     p_m = g_m - c_m p_{m+1},       d_m = -(lower_m + upper_m).
// A singular pencil (sigma = 0) gets 1/beta_{n-1} = 0: its last value pinned to 0, the rest the
// solution of the leading (n-1) x (n-1) system, which is non-singular.
void PoissonSolver::solve_tridiagonal(double* data) {
  const int t = tridiagonal_axis_;
  const Axis& at = axis_[t];
  const int n = at.n;
  const double* lower = at.lower.data();
  const double* upper = at.upper.data();
  const double* sigma_all = pencil_sigma_.data();
  const double s = spectral_scale_;
  // view the array as [outer][n][inner]
  std::size_t inner = 1, outer = 1;
  for (int d = 0; d < t; ++d) inner *= wn_[d];
  for (int d = t + 1; d < 3; ++d) outer *= wn_[d];
  const std::size_t line = inner * n;  // stride of outer
  const std::size_t per_thread = sweep_.size() / threads_;

  // the singular pencils: remove the weighted mean of f (compatibility) before the sweep
  const double length = std::accumulate(at.widths.begin(), at.widths.end(), 0.0);
  auto remove_weighted_mean = [&](double* base) {
    double sum = 0.0;
    for (int m = 0; m < n; ++m) sum += at.widths[m] * base[m * inner];
    const double mean = sum / length;
    for (int m = 0; m < n; ++m) base[m * inner] -= mean;
  };
  for (std::size_t base : singular_pencils_) remove_weighted_mean(data + base);

  if (inner > 1) {
    // pencils across contiguous memory: vectorised over q in blocks, threads over (outer, block)
    const std::size_t block = std::min<std::size_t>(inner, kSweepBlock);
    const std::size_t blocks = (inner + block - 1) / block;
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::size_t task = 0; task < outer * blocks; ++task) {
      const std::size_t o = task / blocks;
      const std::size_t q0 = (task % blocks) * block;
      const std::size_t len = std::min(inner, q0 + block) - q0;
      double* base = data + o * line + q0;
      const double* sigma = sigma_all + o * inner + q0;
      double* c = sweep_.data() + static_cast<std::size_t>(omp_get_thread_num()) * per_thread;  // n x len
      for (int m = 0; m < n; ++m) {
        double* cur = base + m * inner;
        const double* prev = cur - inner;
        double* cm = c + m * len;
        const double* cprev = cm - len;
        const double lm = m > 0 ? lower[m] : 0.0, um = upper[m], dm = -(lower[m] + upper[m]);
        if (m == 0) {
#pragma omp simd
          for (std::size_t q = 0; q < len; ++q) {
            const double inv = (n == 1 && sigma[q] == 0.0) ? 0.0 : 1.0 / (dm + sigma[q]);
            cur[q] = s * cur[q] * inv;
            cm[q] = um * inv;
          }
        } else if (m < n - 1) {
#pragma omp simd
          for (std::size_t q = 0; q < len; ++q) {
            const double inv = 1.0 / (dm + sigma[q] - lm * cprev[q]);
            cur[q] = (s * cur[q] - lm * prev[q]) * inv;
            cm[q] = um * inv;
          }
        } else {
#pragma omp simd
          for (std::size_t q = 0; q < len; ++q) {
            const double beta = dm + sigma[q] - lm * cprev[q];
            const double inv = sigma[q] == 0.0 ? 0.0 : 1.0 / beta;
            cur[q] = (s * cur[q] - lm * prev[q]) * inv;
          }
        }
      }
      for (int m = n - 2; m >= 0; --m) {
        double* cur = base + m * inner;
        const double* next = cur + inner;
        const double* cm = c + m * len;
#pragma omp simd
        for (std::size_t q = 0; q < len; ++q) cur[q] -= cm[q] * next[q];
      }
    }
  } else {
    // contiguous pencils (t = x): kLanes pencils at a time, transposed into a per-thread buffer
    const std::size_t groups = (outer + kLanes - 1) / kLanes;
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::size_t g = 0; g < groups; ++g) {
      const std::size_t o0 = g * kLanes, count = std::min<std::size_t>(kLanes, outer - o0);
      thomas_lanes(data + o0 * line, count, sigma_all + o0, n, lower, upper, s,
                   sweep_.data() + static_cast<std::size_t>(omp_get_thread_num()) * per_thread);
    }
  }

  // the singular pencils: shift to zero weighted mean (a constant in the null space of L_t)
  for (std::size_t base : singular_pencils_) remove_weighted_mean(data + base);
}

// The fused stage (fused_planes_): for every z-plane, y-transform into a per-thread plane,
// Thomas along x on its ny pencils (as solve_tridiagonal), inverse y-transform back in place.
void PoissonSolver::solve_planes_fused(double* data) {
  const Axis& ax = axis_[0];
  const Axis& ay = axis_[1];
  const int nx = wn_[0], ny = wn_[1], nz = wn_[2];
  const std::size_t plane = static_cast<std::size_t>(nx) * ny;
  const std::size_t per_thread = fused_.size() / threads_;
  const double length = std::accumulate(ax.widths.begin(), ax.widths.end(), 0.0);
  auto remove_weighted_mean = [&](double* pencil) {
    double sum = 0.0;
    for (int m = 0; m < nx; ++m) sum += ax.widths[m] * pencil[m];
    const double mean = sum / length;
    for (int m = 0; m < nx; ++m) pencil[m] -= mean;
  };
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int k = 0; k < nz; ++k) {
    double* fold = fused_.data() + static_cast<std::size_t>(omp_get_thread_num()) * per_thread;
    double* hat = fold + plane;
    double* lanes = hat + plane;
    double* p = data + k * plane;
    transform_rows(ny, ay.n_even, ay.forward.data(), ay.forward_odd.data(), ay.mirrored, true, p, nx, hat, nx, nx,
                   fold);
    for (std::size_t off : singular_pencils_)
      if (off / plane == static_cast<std::size_t>(k)) remove_weighted_mean(hat + off % plane);
    for (int o0 = 0; o0 < ny; o0 += kLanes)
      thomas_lanes(hat + static_cast<std::size_t>(o0) * nx, static_cast<std::size_t>(std::min(kLanes, ny - o0)),
                   pencil_sigma_.data() + static_cast<std::size_t>(k) * ny + o0, nx, ax.lower.data(), ax.upper.data(),
                   spectral_scale_, lanes);
    for (std::size_t off : singular_pencils_)
      if (off / plane == static_cast<std::size_t>(k)) remove_weighted_mean(hat + off % plane);
    transform_rows(ny, ay.n_even, ay.inverse.data(), ay.inverse_odd.data(), ay.mirrored, false, hat, nx, p, nx, nx,
                   fold);
  }
}

void PoissonSolver::solve(std::span<double> f_in_p_out) {
  if (f_in_p_out.size() != total_)
    throw InputError(ErrorContext{.key = "poisson.solve",
                                  .value = std::to_string(f_in_p_out.size()) + " values",
                                  .expected = std::to_string(total_) + " values (nx*ny*nz)"});
  // FFTW plans run on any array with the SIMD alignment of the one they were made for
  double* user = f_in_p_out.data();
  const bool direct = user == plans_->field || fftw_alignment_of(user) == plans_->alignment;
  double* physical = direct ? user : plans_->field;  // FFTW-compatible physical array
  double t0 = omp_get_wtime();
  auto lap = [&t0](double& into) {
    const double t1 = omp_get_wtime();
    into += t1 - t0;
    t0 = t1;
  };
  if (!direct) std::memcpy(physical, user, total_ * sizeof(double));
  lap(times_.copy_s);

  // 1. forward transforms: FFTW directions (r2c into the spectrum with complex x, else in place),
  //    then eigen directions (ping-pong with scratch)
  double* data = physical;
  if (complex_x_) {
    data = plans_->spectrum;
    fftw_execute_dft_r2c(plans_->r2c, physical, reinterpret_cast<fftw_complex*>(data));
  }
  double* other = plans_->scratch;
  if (plans_->forward) fftw_execute_r2r(plans_->forward, data, data);
  lap(times_.fftw_s);
  // dgemm runs single-threaded inside the solver's OpenMP loops (restored below)
  const int blas_threads = openblas_get_num_threads();
  if (!eigen_axes_.empty() && blas_threads != 1) openblas_set_num_threads(1);
  for (int d : eigen_axes_) {
    if (fused_planes_ && d == 1) continue;  // done plane by plane in the fused stage
    eigen_transform(d, true, data, other);
    std::swap(data, other);
  }
  lap(times_.eigen_s);
  // 2. the decoupled 1-D problems
  if (fused_planes_)
    solve_planes_fused(data);
  else if (tridiagonal_axis_ >= 0)
    solve_tridiagonal(data);
  else
    solve_diagonal(data);
  lap(times_.pencils_s);
  // 3. inverse transforms in reverse order (an even number of swaps in all: back in place)
  for (auto it = eigen_axes_.rbegin(); it != eigen_axes_.rend(); ++it) {
    if (fused_planes_ && *it == 1) continue;
    eigen_transform(*it, false, data, other);
    std::swap(data, other);
  }
  if (!eigen_axes_.empty() && blas_threads != 1) openblas_set_num_threads(blas_threads);
  lap(times_.eigen_s);
  if (plans_->inverse) fftw_execute_r2r(plans_->inverse, data, data);
  if (complex_x_) fftw_execute_dft_c2r(plans_->c2r, reinterpret_cast<fftw_complex*>(data), physical);
  lap(times_.fftw_s);
  if (!direct) std::memcpy(user, physical, total_ * sizeof(double));
  lap(times_.copy_s);
  ++times_.solves;
}

double PoissonSolver::residual_max(std::span<const double> p, std::span<const double> f) const {
  if (p.size() != total_ || f.size() != total_)
    throw InputError(ErrorContext{.key = "poisson.residual_max",
                                  .value = std::to_string(p.size()) + " and " + std::to_string(f.size()) + " values",
                                  .expected = std::to_string(total_) + " values each"});
  const int nx = n_[0], ny = n_[1], nz = n_[2];
  const Axis &ax = axis_[0], &ay = axis_[1], &az = axis_[2];
  auto at = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i) + nx * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k);
  };
  // volume-weighted mean of f
  double sum = 0.0;
#pragma omp parallel for num_threads(threads_) reduction(+ : sum) collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) sum += ax.widths[i] * ay.widths[j] * az.widths[k] * f[at(i, j, k)];
  const double mean = sum / total_volume_;
  double worst = 0.0;
#pragma omp parallel for num_threads(threads_) reduction(max : worst) collapse(2)
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const double c = p[at(i, j, k)];
        const int ip = i + 1 < nx ? i + 1 : 0, im = i > 0 ? i - 1 : nx - 1;
        const int jp = j + 1 < ny ? j + 1 : 0, jm = j > 0 ? j - 1 : ny - 1;
        const int kp = k + 1 < nz ? k + 1 : 0, km = k > 0 ? k - 1 : nz - 1;
        // a Neumann end has a zero coefficient, so the wrapped neighbour does not contribute
        const double lp = ax.upper[i] * (p[at(ip, j, k)] - c) + ax.lower[i] * (p[at(im, j, k)] - c) +
                          ay.upper[j] * (p[at(i, jp, k)] - c) + ay.lower[j] * (p[at(i, jm, k)] - c) +
                          az.upper[k] * (p[at(i, j, kp)] - c) + az.lower[k] * (p[at(i, j, km)] - c);
        worst = std::max(worst, std::abs(lp - (f[at(i, j, k)] - mean)));
      }
    }
  }
  return worst;
}

std::string PoissonSolver::method() const {
  std::ostringstream s;
  for (int d = 0; d < 3; ++d) {
    const Axis& a = axis_[d];
    if (d) s << "; ";
    s << axis_name(d) << ": " << method_name(method_[d]) << (a.mirrored ? " mirrored" : "") << " (n=" << a.n << ", "
      << (a.uniform ? "uniform" : "stretched") << ' ' << (a.bc == PoissonBoundary::periodic ? "periodic" : "neumann")
      << ')';
  }
  s << "; threads " << threads_;
  return s.str();
}

}  // namespace fast::flow
