// The aero model file: reading (polynomials, tables), evaluation, symmetry, rate derivatives, and
// every bad input of the issue as a one-line InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/units.hpp"
#include "dynamics/aero_model.hpp"
#include "dynamics/atmosphere.hpp"
#include "fixtures.hpp"

using namespace fast::dynamics;
using fast::units::deg_to_rad;

namespace {
// The error message of loading `text` with `overrides`; fails the test when no InputError is thrown.
std::string load_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    fixtures::load(text, overrides);
  } catch (const fast::InputError& e) {
    const std::string w = e.what();
    EXPECT_EQ(w.find('\n'), std::string::npos) << "message is not one line: " << w;
    return w;
  }
  ADD_FAILURE() << "no InputError for overrides " << (overrides.empty() ? "" : overrides[0]);
  return {};
}
std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}
}  // namespace

TEST(AeroModel, ReadsTheIssueExample) {
  const AeroModel m = fixtures::load(fixtures::issue_model);
  EXPECT_DOUBLE_EQ(m.reference.area_m2, 0.6);
  EXPECT_DOUBLE_EQ(m.reference.length_m, 1.8);
  EXPECT_DOUBLE_EQ(m.mass_kg, 90.0);
  EXPECT_DOUBLE_EQ(m.inertia_kg_m2(0, 2), -0.4);
  EXPECT_DOUBLE_EQ(m.density_kg_m3, standard_atmosphere(3000).density_kg_m3);
  EXPECT_FALSE(m.constant_density);
  // Cm(alpha = 110 deg) = 0.02 - 0.003 * 10
  EXPECT_NEAR(m.coefficients_at(deg_to_rad(110), 0).Cm, -0.01, 1e-12);
  // CZ(alpha = 90 deg) = -0.9 + 0.0001 * 100
  EXPECT_NEAR(m.coefficients_at(deg_to_rad(90), 0).CZ, -0.89, 1e-12);
  // CY = -0.01 beta (deg)
  EXPECT_NEAR(m.coefficients_at(deg_to_rad(100), deg_to_rad(5)).CY, -0.05, 1e-12);
  EXPECT_TRUE(m.absent_coefficients().empty());
  EXPECT_TRUE(m.symmetric_in_beta());
}

TEST(AeroModel, DerivativesMatchThePolynomials) {
  const AeroModel m = fixtures::load(fixtures::issue_model);
  const double a = deg_to_rad(107), per_deg = 180 / std::numbers::pi;
  // dCZ/dalpha = 2 * 0.0001 * (alpha - 100) per deg
  EXPECT_NEAR(m.alpha_derivatives(a, 0).CZ, 2 * 0.0001 * 7 * per_deg, 1e-7);
  EXPECT_NEAR(m.alpha_derivatives(a, 0).Cm, -0.003 * per_deg, 1e-7);
  EXPECT_NEAR(m.beta_derivatives(a, 0).Cn, 0.001 * per_deg, 1e-7);
}

TEST(AeroModel, AbsentCoefficientsAreZeroAndReported) {
  std::string t = replace(fixtures::issue_model, "Cl = [[0, 1, -0.002]]\n", "");
  t = replace(t, "CY = [[0, 1, -0.01]]\n", "");
  const AeroModel m = fixtures::load(t);
  EXPECT_EQ(m.absent_coefficients(), (std::vector<std::string>{"CY", "Cl"}));
  EXPECT_EQ(m.coefficients_at(1.9, 0.2).Cl, 0.0);
}

TEST(AeroModel, AsymmetryDetected) {
  const AeroModel m = fixtures::load(fixtures::issue_model, {"coefficients.Cn=[[0, 0, 0.001], [0, 1, 0.001]]"});
  EXPECT_FALSE(m.symmetric_in_beta());
  const AeroModel e = fixtures::load(fixtures::issue_model, {"coefficients.CX=[[0, 1, 0.001]]"});  // CX odd in beta
  EXPECT_FALSE(e.symmetric_in_beta());
}

TEST(AeroModel, RateDerivativesDimensionalAndNot) {
  const AeroModel m = fixtures::load(fixtures::issue_model, {"rates.Mq_per_s=-0.5", "rates.Clp=-0.4"});
  const double V = 50, rho = 1.0;
  EXPECT_DOUBLE_EQ(m.dimensional_rate(rMq, V, rho), -0.5);
  // L_p = rho V S b^2 C_lp / (4 I_xx)
  EXPECT_NEAR(m.dimensional_rate(rLp, V, rho), rho * V * 0.6 * 1.7 * 1.7 * -0.4 / (4 * 12.0), 1e-12);
  EXPECT_NEAR(m.nondimensional_rate(rLp, V, rho), -0.4, 1e-12);
  // C_mq equivalent of M_q: M_q 4 I_yy / (rho V S c^2)
  EXPECT_NEAR(m.nondimensional_rate(rMq, V, rho), -0.5 * 4 * 13.5 / (rho * V * 0.6 * 1.8 * 1.8), 1e-12);
  // in the force/moment: pitching moment I_yy M_q q
  const auto [F, M] =
      m.force_moment(fast::Vec3<fast::frame::Body>(0, 0, 0), fast::Vec3<fast::frame::Body>(0, 0.1, 0), rho);
  EXPECT_NEAR(M.y(), 13.5 * -0.5 * 0.1, 1e-12);
  EXPECT_NEAR(F.norm(), 0.0, 1e-15);
}

TEST(AeroModel, ForceMomentFromCoefficients) {
  const AeroModel m = fixtures::load(fixtures::issue_model);
  const double a = deg_to_rad(105), V = 40, rho = m.density_kg_m3;
  const auto [F, M] = m.force_moment(fast::body_velocity({V, a, 0}), {}, rho);
  const double q = 0.5 * rho * V * V;
  const auto c = m.coefficients_at(a, 0);
  EXPECT_NEAR(F.x(), q * 0.6 * c.CX, 1e-9);
  EXPECT_NEAR(F.z(), q * 0.6 * c.CZ, 1e-9);
  EXPECT_NEAR(M.y(), q * 0.6 * 1.8 * c.Cm, 1e-9);
}

TEST(AeroModel, TableFormInterpolatesAndMatchesPolynomialAtNodes) {
  const std::string t = R"(
[reference]
area_m2 = 0.5
length_m = 1.0
span_m = 1.0
[mass]
mass_kg = 80.0
inertia_kg_m2 = [[8.0, 0.0, 0.0], [0.0, 8.0, 0.0], [0.0, 0.0, 8.0]]
[condition]
density_kg_m3 = 1.2
[coefficients]
form = "table"
alpha = [80, 90, 100, 110]
beta = [-10, 0, 10]
CZ = [[-1.0, -1.1, -1.0], [-1.1, -1.2, -1.1], [-1.0, -1.1, -1.0], [-0.9, -1.0, -0.9]]
Cm = [[0.1, 0.1, 0.1], [0.0, 0.0, 0.0], [-0.1, -0.1, -0.1], [-0.2, -0.2, -0.2]]
)";
  const AeroModel m = fixtures::load(t);
  EXPECT_TRUE(m.constant_density);
  EXPECT_NEAR(m.coefficients_at(deg_to_rad(100), 0).CZ, -1.1, 1e-12);  // a node
  EXPECT_NEAR(m.coefficients_at(deg_to_rad(95), 0).Cm, -0.05, 1e-12);  // linear data: exact
  EXPECT_NEAR(m.coefficients_at(deg_to_rad(200), 0).Cm, -0.2, 1e-12);  // clamped beyond the grid
  EXPECT_NEAR(m.alpha_min_rad, deg_to_rad(80), 1e-12);
  EXPECT_NEAR(m.beta_max_rad, deg_to_rad(10), 1e-12);
  EXPECT_EQ(m.absent_coefficients(), (std::vector<std::string>{"CX", "CY", "Cl", "Cn"}));
  // beta-independent table: a plain array per coefficient
  const AeroModel one = fixtures::load(
      replace(replace(replace(t, "beta = [-10, 0, 10]\n", ""),
                      "CZ = [[-1.0, -1.1, -1.0], [-1.1, -1.2, -1.1], [-1.0, -1.1, -1.0], [-0.9, -1.0, -0.9]]",
                      "CZ = [-1.1, -1.2, -1.1, -1.0]"),
              "Cm = [[0.1, 0.1, 0.1], [0.0, 0.0, 0.0], [-0.1, -0.1, -0.1], [-0.2, -0.2, -0.2]]",
              "Cm = [0.1, 0.0, -0.1, -0.2]"));
  EXPECT_NEAR(one.coefficients_at(deg_to_rad(90), deg_to_rad(7)).CZ, -1.2, 1e-12);
}

TEST(AeroModel, TableOfThePolynomialExampleGivesTheSameCoefficients) {
  // the wide table example samples smooth functions every 5 deg; compare with the functions
  const AeroModel m = fixtures::example("parachutist-wide");
  for (double a_deg : {100.0, 112.5, 113.0, 127.0}) {
    const double a = deg_to_rad(a_deg);
    EXPECT_NEAR(m.coefficients_at(a, 0).Cm, -0.2406 * std::sin(a - deg_to_rad(113)), 2e-5) << a_deg;
    EXPECT_NEAR(m.coefficients_at(a, 0).CZ, -1.031 * std::sin(a), 2e-4) << a_deg;
  }
}

TEST(AeroModel, InertiaChecks) {
  EXPECT_EQ(inertia_problem(Eigen::Vector3d(1, 2, 2.5).asDiagonal()), "");
  EXPECT_NE(inertia_problem(Eigen::Vector3d(1, 2, 3.5).asDiagonal()).find("triangle"), std::string::npos);
  EXPECT_NE(inertia_problem(Eigen::Vector3d(1, -2, 2).asDiagonal()).find("positive definite"), std::string::npos);
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a(0, 1) = 0.1;
  EXPECT_NE(inertia_problem(a).find("symmetric"), std::string::npos);
}

TEST(AeroModel, BadInputsAreOneLineInputErrors) {
  const std::string& m = fixtures::issue_model;
  // a missing required key / table
  EXPECT_NE(load_error(replace(m, "area_m2 = 0.6\n", "")).find("area_m2"), std::string::npos);
  EXPECT_NE(load_error(replace(m, "mass_kg = 90.0\n", "")).find("mass_kg"), std::string::npos);
  // non-positive mass or area
  EXPECT_NE(load_error(m, {"mass.mass_kg=0"}).find("mass_kg"), std::string::npos);
  EXPECT_NE(load_error(m, {"reference.area_m2=-0.6"}).find("area_m2"), std::string::npos);
  // inertia not positive definite, or violating the triangle inequality
  EXPECT_NE(load_error(m, {"mass.inertia_kg_m2=[[12.0, 0.0, 0.0], [0.0, -13.5, 0.0], [0.0, 0.0, 2.5]]"})
                .find("positive definite"),
            std::string::npos);
  EXPECT_NE(load_error(m, {"mass.inertia_kg_m2=[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]]"}).find("triangle"),
            std::string::npos);
  // a polynomial term with a negative (or fractional) power
  EXPECT_NE(load_error(m, {"coefficients.Cm=[[-1, 0, 0.02]]"}).find("powers"), std::string::npos);
  EXPECT_NE(load_error(m, {"coefficients.CX=[[0, 1.5, 0.02]]"}).find("powers"), std::string::npos);
  // terms of the wrong shape, unknown keys, both density and altitude, both rate forms
  EXPECT_NE(load_error(m, {"coefficients.Cm=[[0, 0.02]]"}).find("Cm"), std::string::npos);
  EXPECT_NE(load_error(m, {"coefficients.Cq=[[0, 0, 1]]"}).find("Cq"), std::string::npos);
  EXPECT_NE(load_error(m, {"condition.density_kg_m3=1.2"}).find("not both"), std::string::npos);
  EXPECT_NE(load_error(m, {"rates.Cmq=-2"}).find("not both"), std::string::npos);
  EXPECT_NE(load_error(m, {"coefficients.alpha_unit=\"grad\""}).find("alpha_unit"), std::string::npos);
  EXPECT_NE(load_error(m, {"coefficients.alpha_range=[120, 80]"}).find("alpha_range"), std::string::npos);
  EXPECT_NE(load_error(m, {"condition.altitude_m=90000"}).find("altitude_m"), std::string::npos);
  // the message names the file and line where it can
  EXPECT_NE(load_error(m, {"reference.area_m2=0"}).find("area_m2"), std::string::npos);
  // [rates] states its convention: body axes about the cg are the only one read
  EXPECT_NE(load_error(m, {"rates.axes=\"wind\""}).find("rates.axes"), std::string::npos);
  EXPECT_NE(load_error(m, {"rates.reference_point=\"nose\""}).find("reference_point"), std::string::npos);
}

// Rate derivatives tabulated in α ([rates] alpha_table_deg): linear between the nodes, held beyond,
// in the force model (at the current α) and in the linear model (at the trim α); a scalar where no
// array is given; errors for an array without a grid or of the wrong length.
TEST(AeroModel, RateTablesOverAlpha) {
  const std::string base = replace(fixtures::issue_model, "Mq_per_s = 0.0\n", "");
  const AeroModel m = load_aero_model(fast::Config::from_string(
      base, "m.toml", {"rates.alpha_table_deg=[90, 110]", "rates.Cmq=[-1.0, -3.0]", "rates.Clp=-0.4"}));
  ASSERT_EQ(m.rates_alpha_rad.size(), 2u);
  const double V = 50, rho = 1.2;
  auto cmq = [&](double a_deg) { return m.nondimensional_rate(rMq, V, rho, a_deg * std::numbers::pi / 180); };
  EXPECT_NEAR(cmq(100), -2.0, 1e-12);
  EXPECT_NEAR(cmq(95), -1.5, 1e-12);
  EXPECT_NEAR(cmq(80), -1.0, 1e-12);   // held below
  EXPECT_NEAR(cmq(130), -3.0, 1e-12);  // and above
  EXPECT_NEAR(m.nondimensional_rate(rLp, V, rho, 2.0), -0.4, 1e-12);
  // M_q = ρ V S c² C_mq / (4 I_yy) at α = 105°
  EXPECT_NEAR(m.dimensional_rate(rMq, V, rho, 105 * std::numbers::pi / 180),
              rho * V * 0.6 * 1.8 * 1.8 * -2.5 / (4 * 13.5), 1e-12);
  // the pitching moment of a pitch rate at α = 100°: q S c C_mq (q c / 2V)
  const double a = 100 * std::numbers::pi / 180, q = 0.3;
  using fast::Vec3;
  using fast::frame::Body;
  const auto [f0, m0] = m.force_moment(fast::body_velocity({V, a, 0}), Vec3<Body>(0, 0, 0), rho);
  const auto [f1, m1] = m.force_moment(fast::body_velocity({V, a, 0}), Vec3<Body>(0, q, 0), rho);
  EXPECT_NEAR(m1.y() - m0.y(), 0.5 * rho * V * V * 0.6 * 1.8 * -2.0 * q * 1.8 / (2 * V), 1e-9);
  EXPECT_NE(load_error(base, {"rates.Cmq=[-1.0, -3.0]"}).find("alpha_table_deg"), std::string::npos);
  EXPECT_NE(load_error(base, {"rates.alpha_table_deg=[90, 110]", "rates.Cmq=[-1.0, -3.0, 2.0]"}).find("Cmq"),
            std::string::npos);
  EXPECT_NE(load_error(fixtures::issue_model, {"rates.alpha_table_deg=[110, 90]"}).find("alpha_table_deg"),
            std::string::npos);
}

// The convention keys of [rates] written by fast aero fit for CFD rate derivatives.
TEST(AeroModel, RatesConventionKeysAreKept) {
  fast::Config cfg = fast::Config::from_string(fixtures::issue_model, "m.toml",
                                               {"rates.axes=\"body\"", "rates.reference_point=\"cg\"",
                                                "rates.alpha_deg=105.5", "rates.source=\"rotating-frame CFD runs\""});
  const AeroModel a = load_aero_model(cfg);
  ASSERT_TRUE(a.rates_alpha_deg.has_value());
  EXPECT_DOUBLE_EQ(*a.rates_alpha_deg, 105.5);
  EXPECT_EQ(a.rates_source, "rotating-frame CFD runs");
  const AeroModel b = load_aero_model(fast::Config::from_string(fixtures::issue_model, "m.toml"));
  EXPECT_FALSE(b.rates_alpha_deg.has_value());
}

TEST(AeroModel, ParametersForStudies) {
  const AeroModel m = fixtures::load(fixtures::issue_model);
  EXPECT_DOUBLE_EQ(with_parameter(m, "Mq_per_s", -0.3).dimensional_rate(rMq, 50, 1), -0.3);
  EXPECT_DOUBLE_EQ(with_parameter(m, "mass_kg", 100).mass_kg, 100);
  EXPECT_DOUBLE_EQ(with_parameter(m, "altitude_m", 5000).density_kg_m3, standard_atmosphere(5000).density_kg_m3);
  EXPECT_DOUBLE_EQ(with_parameter(m, "Ixz_kg_m2", 0.5).inertia_kg_m2(2, 0), -0.5);
  const AeroModel d = with_parameter(m, "delta_Cm_alpha_per_rad", -1.0);
  EXPECT_NEAR(d.coefficients_at(0.1, 0).Cm - m.coefficients_at(0.1, 0).Cm, -0.1, 1e-12);
  EXPECT_THROW(with_parameter(m, "no_such", 1), fast::InputError);
  EXPECT_THROW(with_parameter(m, "mass_kg", -1), fast::InputError);
  EXPECT_THROW(with_parameter(m, "Izz_kg_m2", 100), fast::InputError);  // triangle inequality
}
