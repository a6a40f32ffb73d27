// Validation of flow past immersed bodies through the example cases of
// examples/validation/, run as fast-flow runs them with --set overrides at coarse resolution:
//   sphere Re 100 (steady): C_d = 1.087, Johnson & Patel, J. Fluid Mech. 378 (1999) 19 (Fornberg
//     1988: 1.085); recirculation length behind the rear point L_r / D = 0.88 (Johnson & Patel 1999)
//   circular cylinder Re 100 (periodic shedding, quasi-2-D): C_d = 1.33-1.35, St = 0.164-0.166
//     (2-D DNS, e.g. Park, Kwon & Choi 1998; Williamson 1996: St 0.164) — references.md
//   sphere Re 300 (planar-symmetric wake, shedding later): mean C_d = 0.656, C_l = 0.069 (Johnson &
//     Patel 1999)
//   cylinder Re 3900, Vreman LES: C_d = 1.04 (LES, Kravchenko & Moin 2000), 0.99 +- 0.05 (exp.);
//     St = 0.208-0.215 (Parnaudeau et al. 2008)
// The finer runs are in scripts/validation/bodies.sh (results in docs/validation/bodies.md).
//
// Tolerances are those of the coarse grids used here (stair-step bodies, 12.5-16 cells per
// diameter), not the targets of the issue (sphere drag within 5 % at <= 40 cells/D, cylinder St
// within 3 %), which the script checks at its finer resolutions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/statistics.hpp"
#include "core/validation_record.hpp"
#include "flow/run.hpp"
#include "run_example.hpp"

using namespace fast::flow;
using fast::flow::test::run_example;
namespace fs = std::filesystem;

namespace {

// The sphere cases on a smaller domain than the examples' (x from -4 to 10 D, sides at +-4 D:
// blockage 1.2 %), cell size h (m, D = 1 m) near the sphere, to time.end_s = t_end (s).
std::vector<std::string> small_sphere_domain(const std::string& h, const std::string& t_end) {
  return {"grid.x.spacing_m=" + h, "grid.y.spacing_m=" + h, "grid.z.spacing_m=" + h, "grid.x.min_m=-4.0",
          "grid.x.max_m=10.0",     "grid.y.min_m=-4.0",     "grid.y.max_m=4.0",      "grid.z.min_m=-4.0",
          "grid.z.max_m=4.0",      "time.end_s=" + t_end};
}

// Column `name` of forces.csv with its time column.
std::pair<std::vector<double>, std::vector<double>> force_history(const fs::path& out, const std::string& name) {
  const auto t = fast::read_csv(out / "forces.csv");
  std::vector<double> time, y;
  for (const auto& r : t.rows) {
    time.push_back(r[t.column("t")]);
    y.push_back(r[t.column(name)]);
  }
  // The last step is shortened to land on time.end_s; the force of such a short step carries a part
  // of the forcing that does not scale with the step (C_d ~ 700 seen for a 1e-5 D/U step), so a
  // final step shorter than half the previous one is left out.
  const std::size_t n = time.size();
  if (n > 3 && time[n - 1] - time[n - 2] < 0.5 * (time[n - 2] - time[n - 3])) {
    time.pop_back();
    y.pop_back();
  }
  return {time, y};
}

// Mean recirculation length behind the body from the wake-centreline probe: the distance from the
// probe start (the rear point / base of the body) to the first point where the streamwise velocity,
// averaged over the samples at t >= t0, changes from negative to positive (linear interpolation).
// NaN when there is no reverse flow.
double recirculation_length(const fs::path& probe, double t0) {
  const auto t = fast::read_csv(probe);
  std::vector<double> x, sum;
  std::vector<int> count;
  const double first_step = t.rows.front()[t.column("step")];
  for (const auto& r : t.rows)
    if (r[t.column("step")] == first_step) x.push_back(r[t.column("x")]);
  sum.assign(x.size(), 0.0);
  count.assign(x.size(), 0);
  std::size_t i = 0;
  double step = -1;
  for (const auto& r : t.rows) {
    if (r[t.column("step")] != step) step = r[t.column("step")], i = 0;
    if (r[t.column("t")] >= t0 && i < x.size()) sum[i] += r[t.column("u")], ++count[i];
    ++i;
  }
  std::vector<double> u(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) u[k] = count[k] ? sum[k] / count[k] : NAN;
  if (!(u[0] < 0)) return NAN;
  for (std::size_t k = 0; k + 1 < x.size(); ++k)
    if (u[k] < 0 && u[k + 1] >= 0) return x[k] - u[k] * (x[k + 1] - x[k]) / (u[k + 1] - u[k]) - x.front();
  return NAN;
}

void record(const std::string& case_name, const std::string& quantity, double value, double reference, double tolerance,
            const std::string& source, const std::string& grid) {
  fast::validation::record({.section = "bodies",
                            .case_name = case_name,
                            .quantity = quantity,
                            .value = value,
                            .reference = reference,
                            .tolerance = tolerance,
                            .unit = "",
                            .source = source,
                            .grid = grid,
                            .passed = std::abs(value - reference) <= tolerance});
}

}  // namespace

// Sphere at Re 100, 12.5 cells per diameter, a smaller domain than the example's (x from -4 to 10 D,
// sides at +-4 D: blockage 1.2 %), up to t = 20 D/U (the drag changes by < 0.5 % after t = 15).
// Stair-step sphere at this resolution (docs/validation/bodies.md): the drag is
// checked within 6 % of Johnson & Patel's 1.087, the recirculation length (0.88 D) within 0.2 D.
TEST(BodiesValidation, SphereRe100Drag) {
  const fs::path out = fs::temp_directory_path() / "fast_validation_sphere_re100";
  const std::string h = "0.08";
  run_example("sphere-re100", out, small_sphere_domain(h, "20.0"));
  const auto [t, fx] = force_history(out, "sphere_Fx");
  const double q_area = 0.5 * 1.0 * 1.0 * std::numbers::pi / 4;  // rho U^2 / 2 times the frontal area, N
  const auto s = fast::stats::series_statistics(t, fx, 15.0);
  const double cd = s.mean / q_area;
  const double lr = recirculation_length(out / "probes/wake_centreline.csv", 15.0);
  const std::string grid = "12.5 cells/D, domain 14 x 8 x 8 D, t = 20 D/U";
  record("sphere-re100", "C_d", cd, 1.087, 0.06 * 1.087, "Johnson & Patel, JFM 378 (1999)", grid);
  record("sphere-re100", "L_r/D", lr, 0.88, 0.2, "Johnson & Patel, JFM 378 (1999)", grid);
  ::testing::Test::RecordProperty("C_d", std::to_string(cd));
  ::testing::Test::RecordProperty("L_r", std::to_string(lr));
  EXPECT_NEAR(cd, 1.087, 0.06 * 1.087);
  EXPECT_NEAR(lr, 0.88, 0.2);
  // steady at Re 100: the lateral force is small against the drag
  const auto [t2, fy] = force_history(out, "sphere_Fy");
  const auto sy = fast::stats::series_statistics(t2, fy, 15.0);
  EXPECT_LT(std::abs(sy.mean) / q_area, 0.02);
  fs::remove_all(out);
}

// The same sphere with the sharp-interface method ([immersed] method = "sharp") at 12 cells per
// diameter: issue 16 asks for C_d within 3 % of Johnson & Patel's 1.087 there (the stair-step method
// needs 20 cells/D for that, docs/validation/immersed-order.md). The surface integral of pressure
// and viscous stress over the triangles (forces_surface.csv) is the second, independent estimate:
// it converges more slowly (its viscous part under-resolves the boundary layer at this grid) and is
// checked within 10 %.
TEST(BodiesValidation, SphereRe100DragSharpInterface) {
  const fs::path out = fs::temp_directory_path() / "fast_validation_sphere_re100_sharp";
  const std::string h = std::to_string(1.0 / 12);
  auto args = small_sphere_domain(h, "20.0");
  args.push_back("immersed.method=sharp");
  args.push_back("forces.surface_check=true");
  run_example("sphere-re100", out, args);
  const auto [t, fx] = force_history(out, "sphere_Fx");
  const double q_area = 0.5 * 1.0 * 1.0 * std::numbers::pi / 4;
  const double cd = fast::stats::series_statistics(t, fx, 15.0).mean / q_area;
  const auto surface = fast::read_csv(out / "forces_surface.csv");
  std::vector<double> ts, fs_x;
  for (const auto& r : surface.rows) {
    ts.push_back(r[surface.column("t")]);
    fs_x.push_back(r[surface.column("sphere_Fx_pressure")] + r[surface.column("sphere_Fx_viscous")]);
  }
  const double cd_surface = fast::stats::series_statistics(ts, fs_x, 15.0).mean / q_area;
  const double lr = recirculation_length(out / "probes/wake_centreline.csv", 15.0);
  const std::string grid = "sharp interface, 12 cells/D, domain 14 x 8 x 8 D, t = 20 D/U";
  record("sphere-re100-sharp", "C_d", cd, 1.087, 0.03 * 1.087, "Johnson & Patel, JFM 378 (1999)", grid);
  record("sphere-re100-sharp", "C_d (surface integral)", cd_surface, 1.087, 0.10 * 1.087,
         "Johnson & Patel, JFM 378 (1999)", grid);
  record("sphere-re100-sharp", "L_r/D", lr, 0.88, 0.2, "Johnson & Patel, JFM 378 (1999)", grid);
  EXPECT_NEAR(cd, 1.087, 0.03 * 1.087);
  EXPECT_NEAR(cd_surface, 1.087, 0.10 * 1.087);
  EXPECT_NEAR(lr, 0.88, 0.2);
  fs::remove_all(out);
}

// Cylinder at Re 100, quasi-2-D (one spanwise cell), 12.5 cells per diameter, the example's domain
// (blockage 2 %). Shedding grows from the seeded noise and is periodic after t ~ 60 D/U; statistics
// over t = 70..110 (about 6 periods). Measured: C_d = 1.364 (+1.8 %), St = 0.169 (+2.6 %). Checked:
// St within 5 % of 0.165 and C_d within 5 % of 1.34 at this resolution (the 3 % target on St is
// the script's, at finer grids).
TEST(BodiesValidation, CylinderRe100DragAndStrouhal) {
  const fs::path out = fs::temp_directory_path() / "fast_validation_cylinder_re100";
  const std::string h = "0.08";
  run_example("cylinder-re100", out, {"grid.x.spacing_m=" + h, "grid.y.spacing_m=" + h, "time.end_s=110.0"});
  const auto [t, fx] = force_history(out, "cylinder_Fx");
  const auto [t2, fy] = force_history(out, "cylinder_Fy");
  const double q_area = 0.5 * 1.0 * 1.0 * 1.0;  // rho U^2 / 2 times D times the span (1 m), N
  const double t0 = 70.0;
  const auto sx = fast::stats::series_statistics(t, fx, t0);
  const auto sy = fast::stats::series_statistics(t2, fy, t0);
  const double cd = sx.mean / q_area;
  const double st = sy.dominant_frequency_hz * 1.0 / 1.0;  // f D / U
  const double cl_rms = sy.stddev / q_area;
  const std::string grid = "12.5 cells/D, 1 spanwise cell, t = 70..110 D/U";
  record("cylinder-re100", "C_d", cd, 1.34, 0.05 * 1.34, "2-D DNS, Park, Kwon & Choi 1998 (references.md)", grid);
  record("cylinder-re100", "St", st, 0.165, 0.05 * 0.165, "Park, Kwon & Choi 1998; Williamson 1996", grid);
  ::testing::Test::RecordProperty("C_d", std::to_string(cd));
  ::testing::Test::RecordProperty("St", std::to_string(st));
  ::testing::Test::RecordProperty("C_l_rms", std::to_string(cl_rms));
  EXPECT_NEAR(cd, 1.34, 0.05 * 1.34);
  EXPECT_NEAR(st, 0.165, 0.05 * 0.165);
  // the lift oscillates (shedding established), with an amplitude of the published order
  // (C_l rms ~ 0.23 in 2-D DNS at Re 100) and a mean near zero
  EXPECT_GT(cl_rms, 0.1);
  EXPECT_LT(std::abs(sy.mean) / q_area, 0.05);
  fs::remove_all(out);
}

// Sphere at Re 300, 10 cells per diameter, the smaller domain of the Re 100 test (blockage 1.2 %), to
// t = 40 D/U, drag averaged over t = 25..40: the wake is not yet shedding there, but the drag of the
// symmetry-broken wake is already that of the periodic one to a few per cent (docs/validation/
// bodies.md). Checked: C_d within 8 % of 0.656, and
// the axisymmetric wake, unstable above Re ~ 210, has broken its symmetry: a lateral force
// |C_l| > 0.01 (growing toward Johnson & Patel's 0.069 later).
TEST(BodiesValidation, SphereRe300DragAndSymmetryBreaking) {
  const fs::path out = fs::temp_directory_path() / "fast_validation_sphere_re300";
  const std::string h = "0.1";
  run_example("sphere-re300", out, small_sphere_domain(h, "40.0"));
  const double q_area = 0.5 * 1.0 * 1.0 * std::numbers::pi / 4;
  const double t0 = 25.0;
  const auto [t, fx] = force_history(out, "sphere_Fx");
  const auto [ty, fy] = force_history(out, "sphere_Fy");
  const auto [tz, fz] = force_history(out, "sphere_Fz");
  const double cd = fast::stats::series_statistics(t, fx, t0).mean / q_area;
  const double cl =
      std::hypot(fast::stats::series_statistics(ty, fy, t0).mean, fast::stats::series_statistics(tz, fz, t0).mean) /
      q_area;
  const std::string grid = "10 cells/D, domain 14 x 8 x 8 D, t = 25..40 D/U";
  record("sphere-re300", "C_d", cd, 0.656, 0.08 * 0.656, "Johnson & Patel, JFM 378 (1999)", grid);
  ::testing::Test::RecordProperty("C_d", std::to_string(cd));
  ::testing::Test::RecordProperty("C_l", std::to_string(cl));
  EXPECT_NEAR(cd, 0.656, 0.08 * 0.656);
  EXPECT_GT(cl, 0.01);
  EXPECT_LT(cl, 0.1);
  fs::remove_all(out);
}

// Cylinder at Re 3900, the Vreman LES on a very coarse grid: 8 cells per diameter, 8 spanwise cells
// over pi D, to t = 50 D/U with the automatic averaging window (MSER-5, from t ~ 23). Measured: C_d =
// 1.017, St = 0.219. Checked: C_d within 10 % of 1.015 (the middle of 0.99-1.04) and St within 10 % of
// 0.21 — a wake that sheds at the turbulent wake's frequency with its drag; the finer run of
// scripts/validation/bodies.sh gives the grid-converged numbers.
TEST(BodiesValidation, CylinderRe3900LesDragAndStrouhal) {
  const fs::path out = fs::temp_directory_path() / "fast_validation_cylinder_re3900";
  run_example("cylinder-re3900", out,
              {"grid.x.spacing_m=0.125", "grid.y.spacing_m=0.125", "grid.z.cells=8", "time.end_s=50.0"});
  const auto j = nlohmann::json::parse(fast::read_file(out / "summary.json"));
  const auto& f = j.at("forces").at("bodies").at("cylinder");
  const double q_area = 0.5 * 1.0 * 1.0 * std::numbers::pi;  // rho U^2 / 2 times D times the span (pi D), N
  const double cd = f.at("Fx").at("mean").get<double>() / q_area;
  const double st = f.at("Fy").at("dominant_frequency_hz").get<double>();  // f D / U with D = U = 1
  const std::string grid = "8 cells/D, 8 spanwise cells over pi D, Vreman, t <= 50 D/U";
  record("cylinder-re3900", "C_d", cd, 1.015, 0.1 * 1.015, "Kravchenko & Moin 2000 (LES 1.04); Norberg (exp. 0.99)",
         grid);
  record("cylinder-re3900", "St", st, 0.21, 0.1 * 0.21, "Parnaudeau et al. 2008 (0.208-0.215)", grid);
  ::testing::Test::RecordProperty("C_d", std::to_string(cd));
  ::testing::Test::RecordProperty("St", std::to_string(st));
  EXPECT_NEAR(cd, 1.015, 0.1 * 1.015);
  EXPECT_NEAR(st, 0.21, 0.1 * 0.21);
  fs::remove_all(out);
}
