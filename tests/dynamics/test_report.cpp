// Report and JSON: the keys the issue requires, nulls where undefined, US units conversion.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "dynamics/report.hpp"
#include "fixtures.hpp"

using namespace fast::dynamics;

TEST(Report, JsonHasTheRequiredKeys) {
  const DynamicsAnalysis a = analyze_model(fixtures::example("parachutist"));
  const nlohmann::json j = analysis_json(a);
  ASSERT_TRUE(j["trim"].is_array());
  for (const char* k : {"alpha_deg", "beta_deg", "V0_m_s", "gamma_deg", "theta_deg", "statically_stable"})
    EXPECT_TRUE(j["trim"][0].contains(k)) << k;
  EXPECT_NEAR(j["trim"][0]["alpha_deg"].get<double>(), fast::units::rad_to_deg(a.trim.alpha_rad), 1e-12);
  for (const char* block : {"longitudinal", "lateral"}) {
    const auto& b = j[block];
    for (const char* k : {"states", "A", "eigenvalues", "modes"}) EXPECT_TRUE(b.contains(k)) << block << k;
    EXPECT_EQ(b["A"].size(), 4u);
    EXPECT_TRUE(b["eigenvalues"][0].contains("re"));
    EXPECT_TRUE(b["eigenvalues"][0].contains("im"));
    for (const auto& m : b["modes"]) {
      for (const char* k : {"name", "eigenvalue", "wn_rad_s", "zeta", "period_s", "t_half_s", "t_double_s"})
        EXPECT_TRUE(m.contains(k)) << k;
      // undefined quantities are null: a stable mode has no doubling time
      if (m["eigenvalue"]["re"].get<double>() < 0) {
        EXPECT_TRUE(m["t_double_s"].is_null());
      }
      if (m["eigenvalue"]["im"].get<double>() == 0) {
        EXPECT_TRUE(m["period_s"].is_null());
      }
    }
  }
}

TEST(Report, TablesAndUsUnits) {
  const DynamicsAnalysis a = analyze_model(fixtures::example("parachutist"));
  const std::string si = format_report(a, UnitSystem::si), us = format_report(a, UnitSystem::us);
  EXPECT_NE(si.find("Trim points"), std::string::npos);
  EXPECT_NE(si.find("Longitudinal"), std::string::npos);
  EXPECT_NE(si.find("pitch oscillation"), std::string::npos);
  EXPECT_NE(us.find("ft/s"), std::string::npos);
  // V0 in ft/s in the trim table: 52.5 m/s = 172.3 ft/s (references.md)
  EXPECT_NE(us.find(fmt::format("{:9.3f}", a.trim.airspeed_m_s / fast::units::m_per_ft)), std::string::npos);
  EXPECT_EQ(unit_system("us"), UnitSystem::us);
  EXPECT_THROW(unit_system("cgs"), fast::InputError);
}

// The modes with a model's rate derivatives next to the paper-style estimate's (all rates 0): the
// estimate's model has no rate derivative, the same trim, and the table pairs the modes by name.
TEST(Report, RateComparisonPairsTheModesByName) {
  const AeroModel m = fixtures::example("parachutist");  // Clp = -0.30, Cnr = -0.15
  ASSERT_TRUE(has_rate_derivatives(m));
  const AeroModel paper = with_paper_rate_estimate(m);
  EXPECT_FALSE(has_rate_derivatives(paper));
  const DynamicsAnalysis a = analyze_model(m), p = analyze_model(paper, a.trim.alpha_rad);
  EXPECT_DOUBLE_EQ(p.trim.alpha_rad, a.trim.alpha_rad);
  EXPECT_DOUBLE_EQ(p.linear.lateral.A(1, 1), 0.0);  // L'_p = 0 without C_lp and C_np
  EXPECT_LT(a.linear.lateral.A(1, 1), 0.0);
  const std::string t = format_rate_comparison(a, p);
  std::size_t n = 0;
  for (std::size_t pos = 0; (pos = t.find('\n', pos)) != std::string::npos; ++pos) ++n;
  EXPECT_EQ(n, 4 + a.longitudinal.modes.size() + a.lateral.modes.size());  // 3 heading lines + a blank one
  // the roll subsidence of both on one line
  const auto line =
      t.substr(t.find("roll subsidence"), t.find('\n', t.find("roll subsidence")) - t.find("roll subsidence"));
  EXPECT_NE(line.find("roll subsidence", 5), std::string::npos) << line;
}
