// Validation of the flow solver against published flows, through the example cases (run as
// fast-flow runs them, at the coarse resolution of examples/validation/*):
//   lid-driven cavity Re 100 and 1000 vs Ghia, Ghia & Shin, J. Comput. Phys. 48 (1982) 387
//   3-D Taylor–Green vortex Re 1600 (64^3) vs the 512^3 DNS dissipation of Dairay et al.,
//   J. Comput. Phys. 337 (2017) 252 (peak -dE/dt = 0.0129 near t = 9; references.md)
// The reference files are in ../shared/data; the tests skip when it is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/csv.hpp"
#include "flow/run.hpp"
#include "run_example.hpp"

using namespace fast::flow;
using fast::flow::test::run_example;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<double>> read_table(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<double>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::vector<double> row;
    double x;
    while (is >> x) row.push_back(x);
    if (!row.empty()) out.push_back(row);
  }
  return out;
}

double interp(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    if (xs[i] <= x && x <= xs[i + 1]) return ys[i] + (x - xs[i]) / (xs[i + 1] - xs[i]) * (ys[i + 1] - ys[i]);
  return x < xs.front() ? ys.front() : ys.back();
}

// The last sample of a probe file: (coordinate column, value column).
std::pair<std::vector<double>, std::vector<double>> last_profile(const fs::path& file, const std::string& coord,
                                                                 const std::string& value) {
  auto t = fast::read_csv(file);
  const double step = t.rows.back()[t.column("step")];
  std::vector<double> x, v;
  for (const auto& r : t.rows)
    if (r[t.column("step")] == step) {
      x.push_back(r[t.column(coord)]);
      v.push_back(r[t.column(value)]);
    }
  return {x, v};
}

void cavity(int re, int column, double tol_u, double tol_v) {
  const fs::path ghia = "../shared/data/cavity-ghia1982/ghia1982.dat";
  if (!fs::exists(ghia)) GTEST_SKIP() << "reference data " << ghia << " not found (needs ../shared)";
  const fs::path out = fs::temp_directory_path() / ("fast_flow_validation_cavity" + std::to_string(re));
  run_example("cavity-re" + std::to_string(re), out, {});
  auto ref = read_table(ghia);
  auto [y, u] = last_profile(out / "probes/u_vertical_centreline.csv", "y", "u");
  auto [x, v] = last_profile(out / "probes/v_horizontal_centreline.csv", "x", "v");
  double eu = 0, ev = 0;
  for (const auto& r : ref) {
    eu = std::max(eu, std::abs(interp(y, u, r[0]) - r[1 + column]));
    ev = std::max(ev, std::abs(interp(x, v, r[6]) - r[7 + column]));
  }
  ::testing::Test::RecordProperty("max_error_u", std::to_string(eu));
  ::testing::Test::RecordProperty("max_error_v", std::to_string(ev));
  EXPECT_LT(eu, tol_u);
  EXPECT_LT(ev, tol_v);
  fs::remove_all(out);
}

}  // namespace

// Ghia et al. at Re 100 on 32^2 cells: centreline profiles within 0.02 of the lid speed.
TEST(FlowValidation, CavityRe100VsGhia) {
  cavity(100, 0, 0.02, 0.02);
}

// Re 1000 on 64^2 cells (coarse; the thin wall layers are under-resolved): within 0.04.
TEST(FlowValidation, CavityRe1000VsGhia) {
  cavity(1000, 1, 0.04, 0.04);
}

// Taylor–Green vortex at Re 1600 on 64^3 up to t = 10 (just past the dissipation peak; the test
// budget does not allow t = 20 at 64^3). 64^3 under-resolves this flow for a second-order scheme:
// the laminar phase (t <= 3) matches the DNS dissipation within 5 %, the transition comes early
// (docs/validation.md), so the peak is checked within 15 % in
// value and 1 in time, and the energy E(t) within 0.006 (5 % of E0) throughout.
TEST(FlowValidation, TaylorGreenRe1600Dissipation) {
  const fs::path dns = "../shared/data/tgv-re1600/TGV_Re1600.dat";
  if (!fs::exists(dns)) GTEST_SKIP() << "reference data " << dns << " not found (needs ../shared)";
  const fs::path out = fs::temp_directory_path() / "fast_flow_validation_tgv1600";
  run_example("tgv3d-re1600", out, {"time.end_s=10.0", "output.checkpoint_every=0"});
  auto h = fast::read_csv(out / "history.csv");
  std::vector<double> t, e;
  for (const auto& r : h.rows) {
    t.push_back(r[h.column("t")]);
    e.push_back(r[h.column("kinetic_energy")]);
  }
  auto ref = read_table(dns);
  std::vector<double> rt, reps, re;
  for (const auto& r : ref) {
    rt.push_back(r[0]);
    re.push_back(r[1]);
    reps.push_back(r[2]);
  }
  // -dE/dt by central differences of the history
  double peak = 0, t_peak = 0, early = 0;
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    const double eps = (e[i - 1] - e[i + 1]) / (t[i + 1] - t[i - 1]);
    if (eps > peak) peak = eps, t_peak = t[i];
    if (t[i] <= 3.0) early = std::max(early, std::abs(eps / interp(rt, reps, t[i]) - 1.0));
  }
  EXPECT_NEAR(e.front(), 0.125, 1e-3);  // E0 = 1/8 of V0^2
  EXPECT_LT(early, 0.05) << "laminar phase";
  EXPECT_NEAR(t_peak, 8.98, 1.0);
  EXPECT_NEAR(peak, 0.01286, 0.15 * 0.01286);
  double e_err = 0;
  for (std::size_t i = 0; i < t.size(); ++i) e_err = std::max(e_err, std::abs(e[i] - interp(rt, re, t[i])));
  EXPECT_LT(e_err, 0.006);
  ::testing::Test::RecordProperty("peak_dissipation", std::to_string(peak));
  ::testing::Test::RecordProperty("t_peak", std::to_string(t_peak));
  fs::remove_all(out);
}
