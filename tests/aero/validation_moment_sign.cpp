// The pitching-moment sign through the whole chain with the real flow solver: body axes → CFD axes
// (one rotation per test) → fast-flow's forces and moments about the cg → body-axis coefficients.
// A flat plate 1.0 × 0.6 × 0.16 m broadside to the wind (α = 90°) carries its normal force at its
// centre by symmetry. With the cg 0.2 m toward the head (+x_b) of the plate centre the force, along
// −z_b (C_Z < 0), acts 0.2 m behind the cg: M_y = −x F_z = −(−0.2 m)(C_Z q S), so by hand
// C_m = 0.2 C_Z / c = 0.2 C_Z with c = 1 m (head down, negative, as docs/conventions.md defines
// C_m); with the cg 0.2 m toward the feet the sign flips. The ratio C_m / (0.2 C_Z) does not depend
// on how well the coarse grid resolves the plate's drag. Needs fast-flow beside this executable;
// 10 cells per plate length, 3 flow lengths (≈ 5 s of CPU per run, 4 runs in the two tests).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "aero/aero_test.hpp"
#include "aero/runner.hpp"
#include "core/validation_record.hpp"
#include "shapes.hpp"

using namespace fast;

namespace {
std::filesystem::path flow_solver() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  buf[n] = 0;
  return std::filesystem::path(buf).parent_path() / "fast-flow";
}

// Closed plate [x0, x0 + 1] × [−0.3, 0.3] × [−0.08, 0.08] m in body axes (the cg at the origin).
std::filesystem::path write_plate(const std::filesystem::path& dir, const std::string& name, double x0) {
  mesh::TriangleMesh<frame::Body> m;
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(k & 1 ? x0 + 1.0 : x0, k & 2 ? 0.3 : -0.3, k & 4 ? 0.08 : -0.08);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  m.tags.assign(m.triangles.size(), m.tag_index("plate"));
  std::filesystem::create_directories(dir);
  mesh::write_stl(dir / (name + ".stl"), m);
  std::ofstream f(dir / (name + ".toml"));
  f << "name = \"" << name << "\"\n[reference]\narea_m2 = 0.6\nlength_m = 1.0\nspan_m = 0.6\n"
    << "[mass]\nmass_kg = 80.0\ninertia_kg_m2 = [[3, 0, 0], [0, 7, 0], [0, 0, 9]]\n"
    << "[[part]]\nname = \"plate\"\nmesh = \"" << name << ".stl\"\n";
  return dir / (name + ".toml");
}
// The plate tests' common settings: 50 m/s, Re 1e5, 10 cells per plate length, 3 flow lengths.
aero::TestSpec plate_test(const std::string& name, const std::filesystem::path& config, const std::string& alpha) {
  aero::TestSpec s;
  s.name = name;
  s.manikin = config.string();
  s.alpha = alpha;
  s.airspeed_m_s = 50;
  s.reynolds = 1e5;
  s.grid = "10";
  s.flow.flow_lengths = 3;
  return s;
}

// Runs of the real solver, two at a time.
aero::RunOptions plate_run_options(const std::filesystem::path& solver) {
  aero::RunOptions o;
  o.jobs = 2;
  o.solver.program = solver;
  return o;
}
}  // namespace

TEST(AeroValidation, PitchingMomentSignOfAnOffCentrePlateWithTheRealSolver) {
  const auto solver = flow_solver();
  if (!std::filesystem::exists(solver)) GTEST_SKIP() << "fast-flow not built beside this test (" << solver << ")";
  const auto dir = aero_test::scratch("moment-sign");
  const auto db = dir / "fast.db";
  // cg 0.2 m toward the head of the plate centre (plate over x ∈ [−0.7, 0.3]) and toward the feet.
  const std::pair<const char*, double> cases[] = {{"cg-forward", -0.7}, {"cg-aft", -0.3}};
  for (const auto& [name, x0] : cases)
    aero::create_test(db, plate_test(name, write_plate(dir / "config", name, x0), "90"));
  const aero::RunOptions o = plate_run_options(solver);
  for (const auto& [name, x0] : cases) {
    const auto r = aero::run_test(db, name, o);
    ASSERT_EQ(r.summary.succeeded, 1) << name;
    const auto res = aero::load_results(db, name);
    ASSERT_EQ(res.results.size(), 1u);
    const auto& m = res.results.begin()->second;
    const double CZ = m.mean[2], Cm = m.mean[4], CX = m.mean[0];
    const double arm = -(x0 + 0.5);  // cg minus plate centre along x_b: +0.2 or −0.2 m
    const double expected = arm * CZ / 1.0;
    EXPECT_LT(CZ, -0.5) << name;  // the normal force points out of the back (−z_b)
    EXPECT_LT(std::abs(CX), 0.05 * std::abs(CZ)) << name;
    EXPECT_NEAR(Cm / expected, 1.0, 0.05) << name << ": C_m " << Cm << ", C_Z " << CZ;
    validation::record({.section = "aero",
                        .case_name = std::string("off-centre plate at alpha 90, ") + name,
                        .quantity = "C_m / (arm C_Z / c)",
                        .value = Cm / expected,
                        .reference = 1.0,
                        .tolerance = 0.05,
                        .source = "statics: normal force at the centre of a symmetric plate",
                        .grid = "10 cells per plate length, 3 flow lengths",
                        .passed = std::abs(Cm / expected - 1) < 0.05});
  }
}

// The plate centred on the cg and inclined 30° from broadside (α = 60°: head upstream, 120°: feet
// upstream; grid reference 90°, so the free stream is 30° off the CFD x axis). A flat plate's centre
// of pressure lies toward its upstream edge, ≈ 0.4 c from it at this incidence (0.1 c ahead of the
// centre), so C_m(60°) > 0 > C_m(120°): broadside is statically stable. This failed (C_m(60°) =
// −0.066) while the side faces of the case were free slip and blocked the free stream's lateral
// component (docs/validation/aero.md).
TEST(AeroValidation, InclinedPlateCentreOfPressureLiesTowardTheUpstreamEdge) {
  const auto solver = flow_solver();
  if (!std::filesystem::exists(solver)) GTEST_SKIP() << "fast-flow not built beside this test (" << solver << ")";
  const auto dir = aero_test::scratch("moment-slope");
  const auto db = dir / "fast.db";
  aero::TestSpec s = plate_test("inclined", write_plate(dir / "config", "centred", -0.5), "60,120");
  s.alpha_ref_deg = 90;
  aero::create_test(db, s);
  ASSERT_EQ(aero::run_test(db, "inclined", plate_run_options(solver)).summary.succeeded, 2);
  const auto res = aero::load_results(db, "inclined");
  for (const auto& r : res.runs) {
    const auto& m = res.results.at(r.id);
    const double CN = std::hypot(m.mean[0], m.mean[2]);
    const double x_cp = m.mean[4] / CN;  // centre of pressure ahead of the plate centre, in c (C_m = x_cp C_N)
    const double upstream = r.alpha_deg < 90 ? 1.0 : -1.0;  // +x_b (head) upstream at 60°
    EXPECT_GT(upstream * x_cp, 0.03) << r.label << ": C_m " << m.mean[4] << ", C_N " << CN;
    EXPECT_LT(upstream * x_cp, 0.2) << r.label;
    validation::record({.section = "aero",
                        .case_name = "inclined plate, " + r.label,
                        .quantity = "x_cp ahead of centre / c",
                        .value = upstream * x_cp,
                        .reference = 0.1,
                        .tolerance = 0.07,
                        .source = "flat plate centre of pressure ≈ 0.4 c from the upstream edge at 30° from broadside",
                        .grid = "10 cells per plate length, 3 flow lengths",
                        .passed = upstream * x_cp > 0.03 && upstream * x_cp < 0.2});
  }
}

// The local back end on 2 MPI ranks (fast aero test run --ranks 2): the broadside plate's
// coefficients are those of the one-rank run (the solver on blocks equals the whole grid to
// round-off, its subgrid model and body included), and the run's summary says 2 ranks.
TEST(AeroValidation, APlateTestOnTwoMpiRanksGivesTheOneRankCoefficients) {
  const auto solver = flow_solver();
  if (!std::filesystem::exists(solver)) GTEST_SKIP() << "fast-flow not built beside this test (" << solver << ")";
  if (!aero::find_program("mpirun")) GTEST_SKIP() << "no mpirun";
  const auto dir = aero_test::scratch("two-ranks");
  const auto db = dir / "fast.db";
  std::map<int, std::array<double, 6>> coefficients;
  for (const int ranks : {1, 2}) {
    const std::string name = "ranks" + std::to_string(ranks);
    aero::create_test(db, plate_test(name, write_plate(dir / "config", name, -0.5), "90"));
    aero::RunOptions o = plate_run_options(solver);
    o.solver.ranks = ranks;
    o.solver.mpiexec = {"mpirun", "--allow-run-as-root", "--oversubscribe"};
    const auto r = aero::run_test(db, name, o);
    ASSERT_EQ(r.summary.succeeded, 1) << name;
    const auto res = aero::load_results(db, name);
    ASSERT_EQ(res.results.size(), 1u);
    for (int k = 0; k < 6; ++k) coefficients[ranks][static_cast<std::size_t>(k)] = res.results.begin()->second.mean[k];
    std::ifstream summary(std::filesystem::path(res.test.folder) / "runs" / res.runs.front().label / "output" /
                          "summary.json");
    const std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"ranks\": " + std::to_string(ranks)), std::string::npos) << text.substr(0, 400);
  }
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_NEAR(coefficients[2][k], coefficients[1][k], 1e-10 * (std::abs(coefficients[1][k]) + 1e-3))
        << "coefficient " << k << ": " << coefficients[1][k] << " on one rank";
  EXPECT_LT(coefficients[1][2], -0.5);  // the plate's normal force is there
}
