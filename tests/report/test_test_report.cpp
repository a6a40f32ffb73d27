// The test report and the comparison report, on tests run with a fake solver whose coefficients
// follow a known model (tests/aero/shapes.hpp, write_fake_trim_solver): C_Z = −1, C_X = 0,
// C_m = −0.01 (α − 110°) per degree. Hence, by hand: trim at α0 = 110°, the aerodynamic force is
// q S along −z_b, so the body is level (Θ0 = 0), γ0 = −α0 = −110°, and the terminal speed is
// √(2 m g / (ρ S)) = √(2 · 80 · 9.80665 / (1.225 · 0.6)) = 46.21 m/s at sea level, × √(1.225/0.9091)
// at 3,000 m (US Standard Atmosphere 1976 densities, references.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../aero/shapes.hpp"
#include "aero/aero_test.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "report/test_report.hpp"

using namespace fast;

namespace {
constexpr double kMass = 80, kArea = 0.6, kG = 9.80665;  // the test configuration (shapes.hpp)

struct Workspace {
  std::filesystem::path dir, db, config, solver;
};
Workspace workspace(const std::string& name) {
  Workspace w;
  w.dir = aero_test::scratch(name);
  w.db = w.dir / "fast.db";
  w.config = aero_test::write_configuration(w.dir / "config");
  w.solver = aero_test::write_fake_trim_solver(w.dir / "bin", 1.0, 110.0, 0.01);
  return w;
}
void create_and_run(const Workspace& w, const std::string& name, const std::string& alpha) {
  aero::TestSpec s;
  s.name = name;
  s.manikin = w.config.string();
  s.alpha = alpha;
  s.airspeed_m_s = 40;
  s.reynolds = 1e5;
  aero::create_test(w.db, s);
  aero::RunOptions o;
  o.jobs = 2;
  o.solver.program = w.solver;
  o.runner.poll_s = 0.02;
  const auto r = aero::run_test(w.db, name, o);
  ASSERT_EQ(r.summary.failed, 0);
}
double terminal_speed(double rho) {
  return std::sqrt(2 * kMass * kG / (rho * kArea * 1.0));
}
}  // namespace

TEST(TestReport, TrimTerminalVelocityModesAndPictures) {
  auto w = workspace("report");
  create_and_run(w, "trim", "90:130:10");
  const auto rep = report::write_test_report(w.db, "trim", {.out_dir = w.dir / "out"});
  ASSERT_TRUE(rep.analysis.has_value()) << (rep.notes.empty() ? "" : rep.notes.front());
  EXPECT_NEAR(units::rad_to_deg(rep.analysis->trim.alpha_rad), 110.0, 0.05);
  EXPECT_NEAR(units::rad_to_deg(rep.analysis->trim.theta_rad), 0.0, 0.05);
  EXPECT_NEAR(units::rad_to_deg(rep.analysis->trim.gamma_rad), -110.0, 0.05);
  EXPECT_TRUE(rep.analysis->trim.statically_stable);
  ASSERT_EQ(rep.terminal.size(), 2u);
  EXPECT_NEAR(rep.terminal[0].airspeed_m_s, terminal_speed(1.2250), 0.01 * terminal_speed(1.2250));
  EXPECT_NEAR(rep.terminal[1].airspeed_m_s, terminal_speed(0.9091), 0.01 * terminal_speed(0.9091));
  EXPECT_TRUE(rep.terminal[0].trimmed);
  EXPECT_FALSE(rep.analysis->longitudinal.modes.empty());

  // What the grid resolves: 16 cells per body length (coarse); C_N = 1 by construction, so C_m is
  // uncertain by (h/2)/c = D/(32 c); the runs' C_m span −0.01 (α − 110) over 90..130°: [−0.2, 0.2].
  ASSERT_TRUE(rep.resolution.has_value());
  EXPECT_NEAR(rep.resolution->cells_per_body_length, 16.0, 1e-9);
  EXPECT_NEAR(rep.resolution->cm_uncertainty, rep.resolution->body_length_m / 32 / 1.8,
              2e-3 * rep.resolution->cm_uncertainty);
  EXPECT_NEAR(rep.resolution->cm_min, -0.2, 2e-3);
  EXPECT_NEAR(rep.resolution->cm_max, 0.2, 2e-3);

  // The page: self-contained (no external references), with the pictures and the sections.
  const std::string html = read_file(rep.html);
  for (const char* part : {"<svg", "Trim points", "Terminal velocity", "Longitudinal modes", "Root locus",
                           "Force and moment histories", "Aerodynamic coefficients", "trim"})
    EXPECT_NE(html.find(part), std::string::npos) << part;
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  // Plausibility by hand: the resultant is q S, equal to m g at the trim, so the drag area
  // 2 m g / (ρ V²) is S = 0.600 m², +36 % from the published 0.44 m²; the page names the grid as suspect.
  EXPECT_NE(html.find("= 0.600 m², is +36 % from the published"), std::string::npos);
  EXPECT_NE(html.find("limbs a cell or two thick"), std::string::npos);
  for (const char* f : {"aero.toml", "coefficients.svg", "root_locus.svg"})
    EXPECT_TRUE(std::filesystem::exists(w.dir / "out" / f)) << f;
  EXPECT_EQ(rep.aero_model, w.dir / "out" / "aero.toml");
}

// The trim lies outside the tested range: the report says so and gives the force balance at the α of
// smallest |C_m| (here the resultant force does not depend on α, so the same speed as a trim).
TEST(TestReport, NoTrimInRangeIsExplained) {
  auto w = workspace("report-notrim");
  create_and_run(w, "short", "80:100:10");
  const auto rep = report::write_test_report(w.db, "short", {.out_dir = w.dir / "out"});
  EXPECT_FALSE(rep.analysis.has_value());
  ASSERT_FALSE(rep.notes.empty());
  bool said = false;
  for (const auto& n : rep.notes) said = said || n.find("no trim") != std::string::npos;
  EXPECT_TRUE(said);
  ASSERT_EQ(rep.terminal.size(), 2u);
  EXPECT_FALSE(rep.terminal[0].trimmed);
  EXPECT_NEAR(rep.terminal[0].alpha_deg, 100.0, 0.5);  // C_m = +0.1 there, the smallest in [80, 100]
  EXPECT_NEAR(rep.terminal[0].airspeed_m_s, terminal_speed(1.2250), 0.01 * terminal_speed(1.2250));
  EXPECT_NE(read_file(rep.html).find("No trim"), std::string::npos);
}

TEST(TestReport, ComparisonOfTwoTestsOnSharedAxes) {
  auto w = workspace("report-compare");
  create_and_run(w, "first", "90:110:10");
  create_and_run(w, "second", "100:120:10");
  const auto page = report::write_comparison_report(w.db, {"first", "second"}, {.out_dir = w.dir / "cmp"});
  ASSERT_TRUE(std::filesystem::exists(page));
  const std::string html = read_file(page);
  EXPECT_NE(html.find("first"), std::string::npos);
  EXPECT_NE(html.find("second"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_THROW(report::write_comparison_report(w.db, {"first", "unknown"}, {.out_dir = w.dir / "cmp2"}), InputError);
}

// A test with pitch-rate runs (fake model: C_mq = −0.8, C_Zq = −0.5, the others 0): the report shows the
// CFD rate derivatives and the modes with them next to the paper-style estimate (all rates 0). The
// CFD pitch damping enters the M_q entry of the longitudinal matrix, M_q = ρ V0 S c² C_mq / (4 I_yy),
// which the paper-style matrix has 0, and it damps the pitch oscillation.
TEST(TestReport, RateRunsShowCfdDampingNextToThePaperEstimate) {
  auto w = workspace("report-rates");
  const std::array<double, 9> d = {0, -0.5, -0.8, 0, 0, 0, 0, 0, 0};
  w.solver = aero_test::write_fake_rate_solver(w.dir / "bin", 1.0, 110.0, 0.01, d);
  aero::TestSpec s;
  s.name = "rates";
  s.manikin = w.config.string();
  s.alpha = "90:130:10";
  s.airspeed_m_s = 40;
  s.reynolds = 1e5;
  s.rates = "q=-0.05,0.05";
  s.rate_alpha = "100,110,120";
  aero::create_test(w.db, s);
  aero::RunOptions o;
  o.jobs = 2;
  o.solver.program = w.solver;
  o.runner.poll_s = 0.02;
  ASSERT_EQ(aero::run_test(w.db, "rates", o).summary.failed, 0);
  const auto rep = report::write_test_report(w.db, "rates", {.out_dir = w.dir / "out"});
  ASSERT_TRUE(rep.analysis.has_value()) << (rep.notes.empty() ? "" : rep.notes.front());
  ASSERT_TRUE(rep.paper_analysis.has_value());
  const auto& a = *rep.analysis;
  const double V = a.trim.airspeed_m_s, rho = a.trim.density_kg_m3, c = 1.8, Iyy = a.model.inertia_kg_m2(1, 1);
  EXPECT_NEAR(a.linear.longitudinal.A(2, 2), rho * V * kArea * c * c * -0.8 / (4 * Iyy), 1e-3 * 0.8);
  EXPECT_DOUBLE_EQ(rep.paper_analysis->linear.longitudinal.A(2, 2), 0.0);
  EXPECT_NEAR(units::rad_to_deg(rep.paper_analysis->trim.alpha_rad), units::rad_to_deg(a.trim.alpha_rad), 1e-9);
  // the least damped longitudinal mode: more damped with C_mq < 0
  auto max_re = [](const dynamics::ModalAnalysis& m) {
    double r = -1e300;
    for (const auto& md : m.modes) r = std::max(r, md.eigenvalue.real());
    return r;
  };
  EXPECT_LT(max_re(a.longitudinal), max_re(rep.paper_analysis->longitudinal));
  std::ifstream in(rep.html);
  const std::string html{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_NE(html.find("paper-style estimate"), std::string::npos);
  EXPECT_NE(html.find("Rate derivatives from the rotating-frame runs"), std::string::npos);
  EXPECT_NE(html.find("Cmq"), std::string::npos);
}
