// Rate runs through the whole chain with a fake solver whose coefficients follow a known linear
// model in the rates (tests/aero/shapes.hpp, write_fake_rate_solver): create (matrix, labels, the
// written [frame] of case.toml), run, the rate derivatives fitted back, the exported [rates] read by
// the dynamics module; bad rate options refused with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "aero/aero_test.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "dynamics/aero_model.hpp"
#include "dynamics/analysis.hpp"
#include "shapes.hpp"

using namespace fast;
using namespace fast::aero;

namespace {
// The fake model: C_Z = −1, C_m = −0.01 (α − 95°), and these rate derivatives, in the order of the
// dynamics' [rates] keys CXq, CZq, Cmq, CYp, CYr, Clp, Clr, Cnp, Cnr.
constexpr std::array<double, 9> kTrue = {0.1, -0.5, -0.8, 0.05, 0.2, -0.4, 0.1, -0.05, -0.3};
constexpr double kTrimDeg = 95;

struct RateWorkspace {
  aero_test::Workspace w;
  std::filesystem::path solver;
};
RateWorkspace rate_workspace(const std::string& name) {
  RateWorkspace r{aero_test::workspace(name, 1.0), {}};
  r.solver = aero_test::write_fake_rate_solver(r.w.dir / "bin", 1.0, kTrimDeg, 0.01, kTrue);
  return r;
}
TestSpec rate_spec(const aero_test::Workspace& w, const std::string& name) {
  TestSpec s;
  s.name = name;
  s.manikin = w.config.string();
  s.alpha = "70:110:10";  // α_ref = 90°
  s.beta = "0";
  s.airspeed_m_s = 40;
  s.reynolds = 1e5;
  s.rates = "q=-0.05,0.05;p=-0.1,0.1";
  s.rates_rad_s = "r=2";  // r̂ = r b / 2V = 2 · 0.7 / 80 = 0.0175
  s.rate_alpha = "80,100";
  return s;
}
std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST(RateRuns, CreateWritesTheRotatingFrameAboutTheCg) {
  auto r = rate_workspace("rate-create");
  const AeroTest t = create_test(r.w.db, rate_spec(r.w, "rates"));
  // 5 static runs + 2 α × (2 q + 2 p + 1 r) rate runs, all with distinct labels.
  ASSERT_EQ(t.runs.size(), 15u);
  std::set<std::string> labels;
  int rate_runs = 0;
  for (const auto& run : t.runs) {
    labels.insert(run.label);
    rate_runs += run.is_rate_run();
  }
  EXPECT_EQ(labels.size(), 15u);
  EXPECT_EQ(rate_runs, 10);
  EXPECT_TRUE(labels.count("a+080.0_b+000.0_q+0.050"));
  EXPECT_TRUE(labels.count("a+100.0_b+000.0_p-0.100"));
  EXPECT_TRUE(labels.count("a+100.0_b+000.0_r+0.018") == 0);  // 0.0175 needs more than three decimals
  EXPECT_TRUE(labels.count("a+100.0_b+000.0_r+0.017500"));

  // At α_ref = 90°, β = 0 the test rotation body → CFD is x_c = −z_b, y_c = x_b, z_c = −y_b
  // (docs/conventions.md): a pitch rate q about +y_b is Ω = (0, 0, −q) in CFD axes, with
  // q = q̂ 2V/c = 0.05 · 80 / 1.8 rad/s. The body is fixed in the grid for every run of the test, so
  // the run at α = 100° has the same Ω. Centre: the cg, the moment reference point.
  const double q = 0.05 * 2 * 40 / 1.8;
  for (const char* label : {"a+080.0_b+000.0_q+0.050", "a+100.0_b+000.0_q+0.050"}) {
    const auto file = std::filesystem::path(t.record.folder) / "runs" / label / "case.toml";
    Config cfg = Config::from_file(file);
    Section frame = cfg.root().section("frame");
    ASSERT_TRUE(frame.present()) << label;
    const auto omega = frame.reals("rotation_rad_s", 3);
    EXPECT_NEAR(omega[0], 0, 1e-12) << label;
    EXPECT_NEAR(omega[1], 0, 1e-12) << label;
    EXPECT_NEAR(omega[2], -q, 1e-9) << label;
    const auto center = frame.reals("center_m", 3);
    const auto ref = cfg.root().sections("body").at(0).reals("reference_point_m", 3);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(center[k], ref[k]);
      EXPECT_NEAR(center[k], t.geometry.cg().v[static_cast<Eigen::Index>(k)], 1e-9);
    }
  }
  // A roll rate p about +x_b = +y_c: Ω = (0, p, 0), p = p̂ 2V/b; r about +z_b = −x_c: Ω = (−r, 0, 0).
  {
    Config cfg =
        Config::from_file(std::filesystem::path(t.record.folder) / "runs" / "a+080.0_b+000.0_p-0.100" / "case.toml");
    const auto omega = cfg.root().section("frame").reals("rotation_rad_s", 3);
    EXPECT_NEAR(omega[1], -0.1 * 80 / 0.7, 1e-9);
    EXPECT_NEAR(omega[0], 0, 1e-12);
    Config cr =
        Config::from_file(std::filesystem::path(t.record.folder) / "runs" / "a+080.0_b+000.0_r+0.017500" / "case.toml");
    EXPECT_NEAR(cr.root().section("frame").reals("rotation_rad_s", 3)[0], -2.0, 1e-9);  // the rad/s given
  }
  // A static run has no [frame].
  EXPECT_EQ(read(std::filesystem::path(t.record.folder) / "runs" / "a+080.0_b+000.0" / "case.toml").find("[frame]"),
            std::string::npos);
  // The database keeps the rates.
  for (const auto& run : load_test(r.w.db, "rates").runs)
    if (run.label == "a+080.0_b+000.0_q-0.050") {
      EXPECT_DOUBLE_EQ(run.rate_hat[1], -0.05);
      EXPECT_DOUBLE_EQ(run.rate_hat[0], 0);
    }
  // show --json carries them with the rad/s.
  const auto j = test_json(r.w.db, "rates");
  int shown = 0;
  for (const auto& run : j["runs"])
    if (run.contains("rate_hat")) {
      ++shown;
      if (run["label"] == "a+080.0_b+000.0_r+0.017500") {
        EXPECT_NEAR(run["body_rates_rad_s"][2].get<double>(), 2.0, 1e-12);
      }
    }
  EXPECT_EQ(shown, 10);
}

TEST(RateRuns, BadRateOptionsAreOneLineErrorsAndWriteNothing) {
  auto r = rate_workspace("rate-bad");
  struct Bad {
    std::string rates, rates_rad_s, rate_alpha, key, says;
  };
  const std::vector<Bad> bad = {
      {"q-0.05", "", "", "--rates", "has no '='"},
      {"x=0.05", "", "", "--rates", "'x' is not an axis"},
      {"q=0.05;q=0.1", "", "", "--rates", "axis q is given twice"},
      {"q=0", "", "", "--rates", "no non-zero rate"},
      {"q=abc", "", "", "--rates", "'abc' is not a number"},
      {"q=2", "", "", "--rates", "|value| <= 1"},
      {"", "q=100", "", "--rates-rad-s", "|value| <= 1"},
      {"q=0.05", "", "85", "--rate-alpha", "one of the test's angles of attack"},
      {"", "", "80", "--rate-alpha", "--rates or --rates-rad-s"},
      {"q=0.05", "q=1", "", "--rates-rad-s", "axis q is in both"},
  };
  for (const auto& b : bad) {
    TestSpec s = rate_spec(r.w, "bad");
    s.rates = b.rates;
    s.rates_rad_s = b.rates_rad_s;
    s.rate_alpha = b.rate_alpha;
    try {
      create_test(r.w.db, s);
      ADD_FAILURE() << "accepted: " << b.rates << " | " << b.rates_rad_s << " | " << b.rate_alpha;
    } catch (const fast::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(b.key), std::string::npos) << m;
      EXPECT_NE(m.find(b.says), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
  EXPECT_TRUE(list_tests(r.w.db).empty());
  EXPECT_FALSE(std::filesystem::exists(r.w.dir / "aero" / "bad"));
}

TEST(RateRuns, FitBackTheKnownDerivativesAndExportThem) {
  auto r = rate_workspace("rate-fit");
  const AeroTest t = create_test(r.w.db, rate_spec(r.w, "rates"));
  // a rate run's folder deleted by hand is rebuilt from the template with its [frame]
  const auto gone = std::filesystem::path(t.record.folder) / "runs" / "a+080.0_b+000.0_q+0.050";
  const std::string before = read(gone / "case.toml");
  std::filesystem::remove_all(gone);
  RunOptions o;
  o.jobs = 2;
  o.solver.program = r.solver;
  o.runner.poll_s = 0.02;
  const auto report = run_test(r.w.db, "rates", o);
  ASSERT_EQ(report.summary.succeeded, 15);
  EXPECT_EQ(report.rebuilt, 1);
  const std::string after = read(gone / "case.toml");
  EXPECT_EQ(after.substr(after.find("[grid]")), before.substr(before.find("[grid]")));  // same case (header aside)
  // run again: all complete, nothing runs (resumable like the static runs)
  EXPECT_EQ(run_test(r.w.db, "rates", o).skipped_done, 15);

  const FitSet f = fit_test(r.w.db, "rates", {});
  // The static fit uses the 5 static runs only (a rate run at α = 80° would pull C_m off its line).
  EXPECT_EQ(f.find("Cm")->samples, 5u);
  ASSERT_EQ(f.rates.size(), 9u);
  for (std::size_t k = 0; k < 9; ++k) {
    const RateDerivativeFit* d = f.find_rate(dynamics::rate_nondimensional_keys[k]);
    ASSERT_NE(d, nullptr) << k;
    ASSERT_EQ(d->alpha_deg, (std::vector<double>{80, 100})) << d->key;
    for (const auto& s : d->at_alpha) {
      // the averaging's standard errors are those of a 20 Hz wobble: small but not zero
      EXPECT_GT(s.standard_error, 0) << d->key;
      EXPECT_LT(s.standard_error, 0.05) << d->key;
      EXPECT_NEAR(s.slope, kTrue[k], 3 * s.standard_error + 1e-9) << d->key;
    }
  }
  // show --json lists them too, from the stored results
  const auto j = test_json(r.w.db, "rates");
  ASSERT_EQ(j["rate_derivatives"].size(), 9u);
  for (const auto& d : j["rate_derivatives"])
    if (d["key"] == "Cmq") {
      EXPECT_EQ(d["rate"], "q");
      EXPECT_NEAR(d["by_alpha"][0]["value"].get<double>(), -0.8, 0.01);
    }
  // Trim of the fitted C_m: 95° (C_m linear, exactly representable by the quadratic fit), to the
  // averages' bias: the wobble's mean over the averaging window is not quite 0 (≈ 1e-5 in C_m).
  ASSERT_TRUE(f.trim_alpha_deg().has_value());
  EXPECT_NEAR(*f.trim_alpha_deg(), kTrimDeg, 0.01);

  // Export → the dynamics module reads the CFD rates, at the trim, with the convention stated.
  const auto model_file = r.w.dir / "aero.toml";
  write_aero_model(model_file, f);
  const std::string text = read(model_file);
  EXPECT_NE(text.find("axes = \"body\""), std::string::npos);
  EXPECT_NE(text.find("reference_point = \"cg\""), std::string::npos);
  EXPECT_NE(text.find("q^ = q c/2V"), std::string::npos);
  const dynamics::AeroModel m = dynamics::load_aero_model_file(model_file.string());
  ASSERT_TRUE(m.rates_alpha_deg.has_value());
  EXPECT_NEAR(*m.rates_alpha_deg, *f.trim_alpha_deg(), 1e-9);
  EXPECT_NE(m.rates_source.find("rates"), std::string::npos);
  EXPECT_NE(text.find("alpha_table_deg = [80, 100]"), std::string::npos);  // rate runs at two α: tables
  ASSERT_EQ(m.rates_alpha_rad.size(), 2u);
  for (std::size_t k = 0; k < 9; ++k) {
    EXPECT_TRUE(m.rates[k].given);
    EXPECT_FALSE(m.rates[k].dimensional);
    ASSERT_EQ(m.rates[k].by_alpha.size(), 2u);
    EXPECT_NEAR(m.rates[k].value, kTrue[k], 0.02) << dynamics::rate_nondimensional_keys[k];
    // the table's value at the trim is the fit's value there
    EXPECT_NEAR(m.rates[k].value, f.rates[k].at(*f.trim_alpha_deg()).slope, 1e-12);
  }
  // The analysis uses them: the pitch damping M_q = ρ V S c² C_mq / (4 I_yy) at the trim speed.
  const dynamics::DynamicsAnalysis a = dynamics::analyze_model(m);
  const double V = a.trim.airspeed_m_s, rho = m.density_kg_m3;
  const double Mq = rho * V * 0.6 * 1.8 * 1.8 * m.rates[dynamics::rMq].value / (4 * m.inertia_kg_m2(1, 1));
  EXPECT_LT(Mq, 0);
  EXPECT_NEAR(a.linear.longitudinal.A(2, 2), Mq, 1e-9 * std::abs(Mq));  // the M_q entry of [u, w, q, θ]
}
