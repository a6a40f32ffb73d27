#include "flow/field_statistics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "flow/solver.hpp"

namespace fast::flow {

namespace {

const std::vector<std::string> vtk_field_choices = {"velocity", "pressure", "reynolds_stresses", "eddy_viscosity"};

constexpr int q(Moment m) {
  return static_cast<int>(m);
}

}  // namespace

StatisticsSpec read_statistics(const Section& root) {
  StatisticsSpec s;
  const Section st = root.section("statistics");
  if (!st.present()) return s;
  s.enabled = st.boolean("enabled", true);
  s.start = st.real("start_s", {.def = 0.0, .min = 0.0});
  s.every = st.integer("every", {.def = 1, .min = 1});
  s.vtk_fields = st.texts("vtk_fields", vtk_field_choices);
  for (const auto& f : s.vtk_fields)
    if (std::find(vtk_field_choices.begin(), vtk_field_choices.end(), f) == vtk_field_choices.end())
      st.fail("vtk_fields", "a list of \"velocity\", \"pressure\", \"reynolds_stresses\", \"eddy_viscosity\"",
              fmt::format("unknown field \"{}\"", f));
  return s;
}

void accumulate_moments(const std::array<int, 3>& n, const VelocityField& u, const Field& p, const Field* nu_t,
                        double w, int k_begin, int k_end, MomentSums& sums) {
  const int nx = n[0], ny = n[1];
  const ConstFieldView U = u[0].view(), V = u[1].view(), W = u[2].view(), P = p.view();
  const ConstFieldView N = nu_t ? nu_t->view() : ConstFieldView{};
  std::array<double*, moment_count> s{};
  for (int m = 0; m < moment_count; ++m) s[m] = sums.sum[m].data();
  const long long cells = 1LL * nx * ny * (k_end - k_begin);
#pragma omp parallel for schedule(static) if (parallel_worth(cells))
  for (int k = k_begin; k < k_end; ++k)
    for (int j = 0; j < ny; ++j) {
      const std::size_t row =
          static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k);
      for (int i = 0; i < nx; ++i) {
        // cell-centred velocity: mean of the two faces of each component (m/s)
        const double uc = 0.5 * (U(i, j, k) + U(i - 1, j, k));
        const double vc = 0.5 * (V(i, j, k) + V(i, j - 1, k));
        const double wc = 0.5 * (W(i, j, k) + W(i, j, k - 1));
        const std::size_t c = row + i;
        s[q(Moment::u)][c] += w * uc;
        s[q(Moment::v)][c] += w * vc;
        s[q(Moment::w)][c] += w * wc;
        s[q(Moment::p)][c] += w * P(i, j, k);
        s[q(Moment::uu)][c] += w * uc * uc;
        s[q(Moment::vv)][c] += w * vc * vc;
        s[q(Moment::ww)][c] += w * wc * wc;
        s[q(Moment::uv)][c] += w * uc * vc;
        s[q(Moment::uw)][c] += w * uc * wc;
        s[q(Moment::vw)][c] += w * vc * wc;
        if (nu_t) s[q(Moment::nu_t)][c] += w * N(i, j, k);
      }
    }
}

Profile plane_average(const Grid& grid, const MomentSums& sums, int axis) {
  if (!(sums.weight > 0.0)) throw RuntimeError("plane_average: no samples");
  const int n[3] = {grid.n(0), grid.n(1), grid.n(2)};
  Profile pr;
  pr.axis = axis;
  const int m = n[axis];
  for (int a = 0; a < m; ++a) pr.coordinate.push_back(grid.axes[axis].centre(a));
  // plane averages of the time means of every sum (area weights of the cells in the plane)
  std::array<std::vector<double>, moment_count> avg;
  for (auto& v : avg) v.assign(m, 0.0);
  std::vector<double> area(m, 0.0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const int idx[3] = {i, j, k};
        double a = 1.0;
        for (int d = 0; d < 3; ++d)
          if (d != axis) a *= grid.axes[d].width(idx[d]);
        const std::size_t c =
            static_cast<std::size_t>(i) + n[0] * (static_cast<std::size_t>(j) + n[1] * static_cast<std::size_t>(k));
        const int at = idx[axis];
        area[at] += a;
        for (int q2 = 0; q2 < moment_count; ++q2) avg[q2][at] += a * sums.sum[q2][c];
      }
  for (int a = 0; a < m; ++a)
    for (int q2 = 0; q2 < moment_count; ++q2) avg[q2][a] /= area[a] * sums.weight;
  // covariances about the plane-and-time means
  for (auto& v : pr.mean) v.assign(m, 0.0);
  for (int a = 0; a < m; ++a) {
    const double U = avg[q(Moment::u)][a], V = avg[q(Moment::v)][a], W = avg[q(Moment::w)][a];
    pr.mean[q(Moment::u)][a] = U;
    pr.mean[q(Moment::v)][a] = V;
    pr.mean[q(Moment::w)][a] = W;
    pr.mean[q(Moment::p)][a] = avg[q(Moment::p)][a];
    pr.mean[q(Moment::uu)][a] = avg[q(Moment::uu)][a] - U * U;
    pr.mean[q(Moment::vv)][a] = avg[q(Moment::vv)][a] - V * V;
    pr.mean[q(Moment::ww)][a] = avg[q(Moment::ww)][a] - W * W;
    pr.mean[q(Moment::uv)][a] = avg[q(Moment::uv)][a] - U * V;
    pr.mean[q(Moment::uw)][a] = avg[q(Moment::uw)][a] - U * W;
    pr.mean[q(Moment::vw)][a] = avg[q(Moment::vw)][a] - V * W;
    pr.mean[q(Moment::nu_t)][a] = avg[q(Moment::nu_t)][a];
  }
  return pr;
}

std::string profile_csv(const Profile& pr, const MomentSums& sums, double density) {
  const char* names = "xyz";
  std::vector<std::string> cols = {std::string(1, names[pr.axis]),
                                   "U",
                                   "V",
                                   "W",
                                   "P",
                                   "uu",
                                   "vv",
                                   "ww",
                                   "uv",
                                   "uw",
                                   "vw",
                                   "nu_t",
                                   "samples",
                                   "averaging_time_s"};
  std::vector<std::vector<double>> rows;
  for (std::size_t a = 0; a < pr.coordinate.size(); ++a) {
    std::vector<double> r = {pr.coordinate[a]};
    for (int q2 = 0; q2 < moment_count; ++q2) r.push_back(pr.mean[q2][a] * (q2 == q(Moment::p) ? density : 1.0));
    r.push_back(static_cast<double>(sums.samples));
    r.push_back(sums.weight);
    rows.push_back(std::move(r));
  }
  return format_csv(cols, rows);
}

FieldStatistics::FieldStatistics(StatisticsSpec spec, const Grid& grid, std::array<int, 3> local)
    : spec_(std::move(spec)),
      grid_(grid),
      n_(local == std::array<int, 3>{} ? std::array<int, 3>{grid.n(0), grid.n(1), grid.n(2)} : local),
      nx_(static_cast<std::size_t>(n_[0])),
      ny_(static_cast<std::size_t>(n_[1])) {
  if (spec_.enabled)
    for (auto& v : sums_.sum) v.assign(nx_ * ny_ * static_cast<std::size_t>(n_[2]), 0.0);
  sums_.last_time = spec_.start;
}

void FieldStatistics::sample(const VelocityField& u, const Field& p, const Field* nu_t, double time,
                             std::int64_t step) {
  if (!spec_.enabled || !(time > spec_.start) || step % spec_.every != 0) return;
  // weight: the simulated time since the previous sample (or since the start time)
  const double from = sums_.started ? sums_.last_time : spec_.start;
  const double w = time - from;
  if (!(w > 0.0)) return;
  accumulate_moments(n_, u, p, nu_t, w, 0, n_[2], sums_);
  sums_.weight += w;
  sums_.samples += 1;
  sums_.last_time = time;
  sums_.started = true;
}

void FieldStatistics::after_step(const FlowSolver& solver) {
  const auto& st = solver.state();
  sample(st.u, st.p, solver.eddy_viscosity(), st.time, st.step);
}

double FieldStatistics::mean(Moment m, int i, int j, int k) const {
  if (!(sums_.weight > 0.0)) return 0.0;
  return sums_.sum[q(m)][index(i, j, k)] / sums_.weight;
}

double FieldStatistics::covariance(Moment a, Moment b, Moment ab, int i, int j, int k) const {
  return mean(ab, i, j, k) - mean(a, i, j, k) * mean(b, i, j, k);
}

int FieldStatistics::profile_axis() const {
  int axis = -1, count = 0;
  for (int d = 0; d < 3; ++d)
    if (!grid_.axes[d].periodic) axis = d, ++count;
  return count == 1 ? axis : -1;
}

void FieldStatistics::write_profile(const std::filesystem::path& folder, double density) const {
  const int axis = profile_axis();
  if (!spec_.enabled || axis < 0 || !(sums_.weight > 0.0)) return;
  if (!whole()) throw RuntimeError("flow: statistics profile written from a block's sums (gather_statistics first)");
  std::filesystem::create_directories(folder);
  const char* names = "xyz";
  write_file_atomic(folder / fmt::format("profile_{}.csv", names[axis]),
                    profile_csv(plane_average(grid_, sums_, axis), sums_, density));
}

std::vector<VtkCellField> FieldStatistics::vtk_fields(double density) const {
  std::vector<VtkCellField> f;
  if (!spec_.enabled || !(sums_.weight > 0.0)) return f;
  auto wanted = [&](const char* name) {
    return std::find(spec_.vtk_fields.begin(), spec_.vtk_fields.end(), name) != spec_.vtk_fields.end();
  };
  using Idx = std::size_t;
  if (wanted("velocity"))
    f.push_back({"mean_velocity", 3,
                 [this](Idx i, Idx j, Idx k, int c) { return mean(static_cast<Moment>(c), int(i), int(j), int(k)); }});
  if (wanted("pressure"))
    f.push_back({"mean_pressure", 1, [this, density](Idx i, Idx j, Idx k, int) {
                   return density * mean(Moment::p, int(i), int(j), int(k));
                 }});
  if (wanted("reynolds_stresses")) {
    f.push_back({"reynolds_normal", 3, [this](Idx i, Idx j, Idx k, int c) {
                   const Moment m = static_cast<Moment>(c);
                   return covariance(m, m, static_cast<Moment>(q(Moment::uu) + c), int(i), int(j), int(k));
                 }});
    f.push_back({"reynolds_shear", 3, [this](Idx i, Idx j, Idx k, int c) {
                   // (uv, uw, vw)
                   const Moment a[3] = {Moment::u, Moment::u, Moment::v}, b[3] = {Moment::v, Moment::w, Moment::w};
                   const Moment ab[3] = {Moment::uv, Moment::uw, Moment::vw};
                   return covariance(a[c], b[c], ab[c], int(i), int(j), int(k));
                 }});
  }
  if (wanted("eddy_viscosity"))
    f.push_back(
        {"mean_nu_t", 1, [this](Idx i, Idx j, Idx k, int) { return mean(Moment::nu_t, int(i), int(j), int(k)); }});
  return f;
}

}  // namespace fast::flow
