#include "flow/sgs_dynamic_vreman.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace fast::flow {

namespace {

// Quantities filtered per cell, in this order (11):
//   0..8   α_ij      (row-major)
//   9      α_ij α_ij
//   10     Π^g S̄_ij S̄_ij
constexpr int nq = 11;

// S_ij S_ij of the symmetric part of α (1/s²).
inline double strain_squared(const GradientTensor& a) {
  double s = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double sij = 0.5 * (a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] +
                                a[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)]);
      s += sij * sij;
    }
  return s;
}

// The three-point filter at one position: (½ c + ¼ l + ¼ h) / (sum of the weights used), the
// neighbours l and h left out (weight 0) where they lie beyond a bounded domain face.
inline double filter3(double l, double c, double h, bool has_l, bool has_h) {
  const double wl = has_l ? 0.25 : 0.0, wh = has_h ? 0.25 : 0.0, norm = 1.0 / (0.5 + wl + wh);
  double v = 0.5 * c;
  if (has_l) v += wl * l;
  if (has_h) v += wh * h;
  return v * norm;
}

// The x–y filtered planes of the 11 quantities. Layout of a plane: [q][i + nx*j] over the interior.
class PlaneFilter {
 public:
  PlaneFilter(const Block& b, const std::vector<Field>& raw)
      : b_(b),
        raw_(raw),
        nx_(b.local[0]),
        ny_(b.local[1]),
        jlo_(b.on_boundary(1, 0) ? 0 : -1),
        jhi_(b.on_boundary(1, 1) ? ny_ : ny_ + 1),
        n_(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_)),
        rows_(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(jhi_ - jlo_)),
        tmp_(nq * rows_) {}

  // Plane k (−1 and nz: the ghost planes) filtered along x (rows jlo..jhi) into tmp_, then along y.
  void build(int k, std::vector<double>& out) {
    const bool xl = !b_.on_boundary(0, 0), xh = !b_.on_boundary(0, 1);
    const bool yl = !b_.on_boundary(1, 0), yh = !b_.on_boundary(1, 1);
    const int nx = nx_, ny = ny_, jlo = jlo_;
    const std::size_t rows = rows_;
    const int row_count = jhi_ - jlo_;
#pragma omp parallel for schedule(static) if (rows > 4096)
    for (int r = 0; r < row_count; ++r) {
      const int j = jlo + r;
      for (int q = 0; q < nq; ++q) {
        const ConstFieldView s = raw_[static_cast<std::size_t>(q)].view();
        double* t = tmp_.data() + static_cast<std::size_t>(q) * rows + static_cast<std::size_t>(nx) * r;
        for (int i = 0; i < nx; ++i)
          t[i] = filter3(s(i - 1, j, k), s(i, j, k), s(i + 1, j, k), i > 0 || xl, i < nx - 1 || xh);
      }
    }
    out.resize(nq * n_);
#pragma omp parallel for schedule(static) if (n_ > 4096)
    for (int j = 0; j < ny; ++j)
      for (int q = 0; q < nq; ++q) {
        const double* t = tmp_.data() + static_cast<std::size_t>(q) * rows;
        double* o = out.data() + static_cast<std::size_t>(q) * n_ + static_cast<std::size_t>(nx) * j;
        const std::size_t r = static_cast<std::size_t>(nx) * static_cast<std::size_t>(j - jlo);
        const bool has_l = j > 0 || yl, has_h = j < ny - 1 || yh;  // rows jlo..jhi−1 exist in tmp_
        const double* lo = has_l ? t + r - nx : t + r;
        const double* hi = has_h ? t + r + nx : t + r;
        for (int i = 0; i < nx; ++i) o[i] = filter3(lo[i], t[r + i], hi[i], has_l, has_h);
      }
  }

 private:
  const Block& b_;
  const std::vector<Field>& raw_;
  int nx_, ny_, jlo_, jhi_;
  std::size_t n_, rows_;
  std::vector<double> tmp_;
};

}  // namespace

DynamicVremanInput dynamic_vreman_input(const CellGradients& g, std::array<bool, 3> periodic,
                                        std::span<const std::uint8_t> fluid) {
  check_cell_gradients(g);
  DynamicVremanInput in;
  in.block.local = in.block.global = {static_cast<int>(g.nx), static_cast<int>(g.ny), static_cast<int>(g.nz)};
  in.block.periodic = periodic;
  in.block.domain_face = {{{true, true}, {true, true}, {true, true}}};
  in.dx = g.dx, in.dy = g.dy, in.dz = g.dz;
  in.fluid = fluid;
  in.sample = [g](int i, int j, int k) {
    return g
        .alpha[static_cast<std::size_t>(i) + g.nx * (static_cast<std::size_t>(j) + g.ny * static_cast<std::size_t>(k))];
  };
  return in;
}

DynamicVremanResult dynamic_vreman_coefficient(const DynamicVremanInput& in, const DynamicVremanOptions& opt,
                                               std::vector<Field>* work) {
  const Block& b = in.block;
  const int nx = b.local[0], ny = b.local[1], nz = b.local[2];
  const std::size_t n_plane = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny),
                    cells = n_plane * static_cast<std::size_t>(nz);
  if (in.dx.size() != static_cast<std::size_t>(nx) || in.dy.size() != static_cast<std::size_t>(ny) ||
      in.dz.size() != static_cast<std::size_t>(nz) || !in.sample || (!in.fluid.empty() && in.fluid.size() != cells))
    throw InputError(ErrorContext{.key = "dynamic Vreman input", .detail = "inconsistent sizes or no sample callback"});
  if (!(opt.viscosity > 0) || !std::isfinite(opt.viscosity))
    throw InputError(ErrorContext{.key = "dynamic Vreman viscosity",
                                  .value = fmt::format("{}", opt.viscosity),
                                  .expected = "a kinematic viscosity > 0 m^2/s"});
  DynamicVremanResult r;

  // 1. the 11 quantities of every interior cell, then their halos
  std::vector<Field> own;
  std::vector<Field>& raw = work ? *work : own;
  if (raw.size() != nq || raw[0].n() != b.local) raw.assign(nq, Field(b.local, 1));
  {
    std::array<FieldView, nq> q;
    for (int i = 0; i < nq; ++i) q[static_cast<std::size_t>(i)] = raw[static_cast<std::size_t>(i)].view();
    const bool rows = in.sample_row && in.row_work.size() >= static_cast<std::size_t>(omp_get_max_threads()) *
                                                                 static_cast<std::size_t>(nx);
#pragma omp parallel if (cells > 4096)
    {
      GradientTensor* row = rows ? in.row_work.data() + static_cast<std::size_t>(omp_get_thread_num()) * nx : nullptr;
#pragma omp for schedule(static)
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) {
          if (rows) in.sample_row(j, k, row);
          for (int i = 0; i < nx; ++i) {
            const GradientTensor alpha = rows ? row[i] : in.sample(i, j, k);
            const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j),
                       uk = static_cast<std::size_t>(k);
            const double pi_g = vreman_operator(alpha, {in.dx[ui], in.dy[uj], in.dz[uk]});
            for (int a = 0; a < 3; ++a)
              for (int c = 0; c < 3; ++c)
                q[static_cast<std::size_t>(3 * a + c)](i, j, k) =
                    alpha[static_cast<std::size_t>(a)][static_cast<std::size_t>(c)];
            q[9](i, j, k) = gradient_norm_squared(alpha);
            q[10](i, j, k) = pi_g * strain_squared(alpha);
          }
        }
    }
  }
  for (auto& f : raw) exchange_halos(f, b);

  // 2. x–y filtered planes, built in order of k into three slots (plane k in slot (k + 1) % 3)
  PlaneFilter filter(b, raw);
  std::vector<double> planes[3];
  const bool zl = !b.on_boundary(2, 0), zh = !b.on_boundary(2, 1);
  int next = zl ? -1 : 0;  // the next plane to build
  auto ensure = [&](int k) {
    for (; next <= k; ++next) filter.build(next, planes[(next + 1) % 3]);
  };

  // 3. the z filter and the two dissipation differences at every fluid cell
  double sum[3] = {0, 0, 0};  // Σ V num, Σ V den, Σ V over this block's fluid cells
  std::vector<double> f(nq * n_plane);
  const double ratio = opt.test_filter_ratio;
  for (int k = 0; k < nz; ++k) {
    const bool has_l = k > 0 || zl, has_h = k < nz - 1 || zh;
    ensure(has_h ? k + 1 : k);
    const std::vector<double>& pl = planes[k % 3];
    const std::vector<double>& pc = planes[(k + 1) % 3];
    const std::vector<double>& ph = planes[(k + 2) % 3];
    for (std::size_t n = 0; n < f.size(); ++n)
      f[n] = filter3(has_l ? pl[n] : 0.0, pc[n], has_h ? ph[n] : 0.0, has_l, has_h);
    double num = 0, den = 0, vol = 0;
    const double dz = in.dz[static_cast<std::size_t>(k)];
#pragma omp parallel for schedule(static) reduction(+ : num, den, vol) if (n_plane > 4096)
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(j);
        if (!in.fluid.empty() && !in.fluid[c + n_plane * static_cast<std::size_t>(k)]) continue;
        auto q = [&](int index) { return f[static_cast<std::size_t>(index) * n_plane + c]; };
        GradientTensor at{};
        for (int a = 0; a < 3; ++a)
          for (int e = 0; e < 3; ++e) at[static_cast<std::size_t>(a)][static_cast<std::size_t>(e)] = q(3 * a + e);
        const double dx = in.dx[static_cast<std::size_t>(i)], dy = in.dy[static_cast<std::size_t>(j)];
        const double pi_t = vreman_operator(at, {ratio * dx, ratio * dy, ratio * dz});
        const double v = dx * dy * dz;
        num += v * (q(9) - gradient_norm_squared(at));
        den += v * (q(10) - pi_t * strain_squared(at));
        vol += v;
      }
    }
    sum[0] += num;
    sum[1] += den;
    sum[2] += vol;
  }
  b.reducer.sum(std::span<double>(sum, 3));
  if (sum[2] > 0) {
    r.numerator = sum[0] / sum[2];
    r.denominator = sum[1] / sum[2];
  }
  r.raw = (r.denominator != 0 && std::isfinite(r.numerator) && std::isfinite(r.denominator))
              ? -0.5 * opt.viscosity * r.numerator / r.denominator
              : 0.0;
  r.clipped = !(r.raw > 0);
  r.coefficient = r.clipped ? 0.0 : r.raw;
  return r;
}

}  // namespace fast::flow
