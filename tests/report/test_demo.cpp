// `fast demo` end to end with a tiny configuration: the real default manikin (box pose, container),
// three runs of a fake solver whose coefficients follow a known model (write_fake_trim_solver:
// C_Z = −1, C_X = 0, C_m = −0.01 (α − 110°) per degree), the fits, the dynamics and the report.
// summary.json must have its keys (trim, terminal velocity, modes, report) with values that agree
// with the hand solution (trim at 110°, level body, γ0 = −110°, V = √(2 m g / (ρ S))) and with the
// dynamics module's own analysis of the exported model (the same thing `fast dynamics --json` prints).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "../aero/shapes.hpp"
#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "dynamics/aero_model.hpp"
#include "dynamics/analysis.hpp"
#include "dynamics/report.hpp"
#include "report/demo.hpp"

using namespace fast;

namespace {
report::DemoOptions tiny(const std::filesystem::path& dir) {
  report::DemoOptions o;
  o.out_dir = dir / "demo-out";
  o.alpha = "100:120:10";
  o.jobs = 2;
  o.solver = aero_test::write_fake_trim_solver(dir / "bin", 1.0, 110.0, 0.01);
  return o;
}
}  // namespace

TEST(Demo, SummaryKeysAndValuesAgreeWithTheDynamicsModule) {
  const auto dir = aero_test::scratch("demo");
  const report::DemoOptions o = tiny(dir);
  const nlohmann::json s = report::run_demo(o);
  // The file is the returned summary.
  const nlohmann::json file = nlohmann::json::parse(read_file(o.out_dir / "summary.json"));
  EXPECT_EQ(file, s);

  // The keys a user of summary.json reads.
  for (const char* k : {"trim", "terminal_velocity_m_s", "modes", "report"}) ASSERT_TRUE(s.contains(k)) << k;
  for (const char* k : {"alpha_deg", "theta_deg", "gamma_deg"}) ASSERT_TRUE(s["trim"][k].is_number()) << k;
  for (const char* k : {"sea_level", "3000m"}) ASSERT_TRUE(s["terminal_velocity_m_s"][k].is_number()) << k;
  EXPECT_TRUE(std::filesystem::exists(s["report"].get<std::string>()));

  // The hand solution of the fake model.
  EXPECT_NEAR(s["trim"]["alpha_deg"].get<double>(), 110.0, 0.05);
  EXPECT_NEAR(s["trim"]["theta_deg"].get<double>(), 0.0, 0.05);
  EXPECT_NEAR(s["trim"]["gamma_deg"].get<double>(), -110.0, 0.05);
  Config model_file = Config::from_file(s["aero_model"].get<std::string>());
  const double m = model_file.root().section("mass").real("mass_kg");
  const double S = model_file.root().section("reference").real("area_m2");
  EXPECT_GT(m, 84.6);  // the manikin's 84.6 kg and the container
  const double v0 = std::sqrt(2 * m * 9.80665 / (1.2250 * S)), v3 = std::sqrt(2 * m * 9.80665 / (0.9091 * S));
  EXPECT_NEAR(s["terminal_velocity_m_s"]["sea_level"].get<double>(), v0, 0.01 * v0);
  EXPECT_NEAR(s["terminal_velocity_m_s"]["3000m"].get<double>(), v3, 0.01 * v3);
  EXPECT_NEAR(s["plausibility"]["deviation_percent"].get<double>(), 100 * (v0 - 54.5) / 54.5, 1.5);
  // The published values are cited from a page of the project, which exists, not from outside it.
  const std::string source = s["plausibility"]["source"].get<std::string>();
  EXPECT_NE(source.find("docs/references.md"), std::string::npos) << source;
  EXPECT_EQ(source.find("shared/"), std::string::npos) << source;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(FAST_SOURCE_DIR) / "docs" / "references.md"));

  EXPECT_NEAR(s["resolution"]["cells_per_body_length"].get<double>(), 20.0, 1e-9);  // the demo's grid, "20"

  // The dynamics module's own analysis of the exported model: the same trim, speed and modes.
  const dynamics::DynamicsAnalysis a =
      dynamics::analyze_model(dynamics::load_aero_model_file(s["aero_model"].get<std::string>()));
  const nlohmann::json aj = dynamics::analysis_json(a);
  EXPECT_EQ(s["modes"]["longitudinal"], aj["longitudinal"]);
  EXPECT_EQ(s["modes"]["lateral"], aj["lateral"]);
  EXPECT_NEAR(s["terminal_velocity_m_s"]["sea_level"].get<double>(), a.trim.airspeed_m_s, 1e-9);
  EXPECT_NEAR(s["trim"]["alpha_deg"].get<double>(), a.trim.alpha_rad * 180 / 3.141592653589793, 1e-9);

  // The printed summary carries the same numbers.
  const std::string text = report::format_demo_summary(s);
  EXPECT_NE(text.find("alpha0 = 110.0 deg"), std::string::npos) << text;
  EXPECT_NE(text.find(fmt::format("{:.1f} m/s at sea level", s["terminal_velocity_m_s"]["sea_level"].get<double>())),
            std::string::npos)
      << text;

  EXPECT_NE(text.find("20 cells per body length"), std::string::npos) << text;

  // A second `fast demo` in the same folder resumes: nothing is rerun, the same summary.
  const nlohmann::json again = report::run_demo(o);
  EXPECT_EQ(again["trim"], s["trim"]);
}

// `fast demo --full`: pitch-rate runs beside the static ones (a fake solver whose rate derivatives
// are known: C_mq = −0.6, C_Xq = 0.1, C_Zq = −0.3, lateral ones 0). summary.json carries the fitted
// derivatives (the fake's, to the fit's round-off), the modes with that damping (those of the
// dynamics module's analysis of the exported model, what `fast dynamics` prints) and the modes
// with the paper-style damping beside them; the pitch oscillation is more damped with C_mq < 0.
TEST(Demo, FullAddsPitchRateRunsAndTheirDamping) {
  const auto dir = aero_test::scratch("demo-full");
  report::DemoOptions o = tiny(dir);
  o.full = true;
  o.rate_alpha = "110";
  o.solver = aero_test::write_fake_rate_solver(dir / "bin", 1.0, 110.0, 0.01, {0.1, -0.3, -0.6, 0, 0, 0, 0, 0, 0});
  const nlohmann::json s = report::run_demo(o);
  EXPECT_EQ(s["test"]["name"], "demo-full");
  ASSERT_TRUE(s.contains("rate_derivatives")) << s.dump(2);
  const auto& r = s["rate_derivatives"]["values"];
  EXPECT_NEAR(r["Cmq"].get<double>(), -0.6, 0.01);
  EXPECT_NEAR(r["CXq"].get<double>(), 0.1, 0.01);
  EXPECT_NEAR(r["CZq"].get<double>(), -0.3, 0.01);
  const dynamics::DynamicsAnalysis a =
      dynamics::analyze_model(dynamics::load_aero_model_file(s["aero_model"].get<std::string>()));
  const nlohmann::json aj = dynamics::analysis_json(a);
  EXPECT_EQ(s["modes"]["longitudinal"], aj["longitudinal"]);
  ASSERT_TRUE(s.contains("modes_paper_damping"));
  EXPECT_NE(s["modes_paper_damping"]["longitudinal"], s["modes"]["longitudinal"]);
  // the least damped longitudinal mode: its real part is lower with the CFD damping
  auto least_damped = [](const nlohmann::json& modes) {
    double re = -1e300;
    for (const auto& m : modes["modes"]) re = std::max(re, m["eigenvalue"]["re"].get<double>());
    return re;
  };
  EXPECT_LT(least_damped(s["modes"]["longitudinal"]), least_damped(s["modes_paper_damping"]["longitudinal"]));
  const std::string text = report::format_demo_summary(s);
  EXPECT_NE(text.find("Cmq = -0.600"), std::string::npos) << text;
  EXPECT_NE(text.find("(paper-style: M_q = 0)"), std::string::npos) << text;
}
