#pragma once
// The aerodynamic model of a free-falling body: reference geometry, mass properties, flight
// condition, six body-axis coefficients over (alpha, beta), and rate derivatives.
//
// Read strictly from a TOML file through fast::Config (docs/aero-model.md lists every key):
//   fast::Config cfg = fast::Config::from_file("model.toml", overrides);
//   fast::dynamics::AeroModel model = fast::dynamics::load_aero_model(cfg);   // calls cfg.finish()
// The aerodynamics module writes these files from CFD fits; the format is the contract between them.
//
// Coefficients are either polynomials  C = sum_k c_k (alpha - alpha_center)^i_k beta^j_k  (alpha,
// beta in `alpha_unit`) or tables over an (alpha, beta) grid interpolated by C1 cubic Hermite
// splines (clamped outside the grid). Body axes, moments about the cg: forces q S C_X..C_Z, rolling
// and yawing moments q S b C_l, C_n, pitching moment q S c C_m (core/frames.hpp).

#include <Eigen/Core>
#include <array>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/frames.hpp"

namespace fast {
class Config;
class Section;
}  // namespace fast

namespace fast::dynamics {

// Index of a coefficient in AeroModel::coefficients.
enum CoefficientIndex { iCX = 0, iCY, iCZ, iCl, iCm, iCn };
inline constexpr std::array<const char*, 6> coefficient_names = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};

// One term c * (alpha - alpha_center)^alpha_power * beta^beta_power.
struct PolynomialTerm {
  int alpha_power = 0;
  int beta_power = 0;
  double coefficient = 0;
};

// A tabulated coefficient: values(i, j) at (alpha_rad[i], beta_rad[j]); grids strictly ascending.
// One beta node means "independent of beta".
struct CoefficientTable {
  std::vector<double> alpha_rad;
  std::vector<double> beta_rad;
  Eigen::MatrixXd values;  // n_alpha x n_beta
  double value(double alpha, double beta) const;
};

// One of the six coefficients. Absent coefficients are identically zero.
struct Coefficient {
  bool present = false;
  bool tabulated = false;
  std::vector<PolynomialTerm> terms;  // polynomial form
  CoefficientTable table;             // table form
  double value(double alpha_rad, double beta_rad, double unit_per_rad, double alpha_center_unit) const;
};

// Rate derivatives. Each is given either dimensional (SI, "per unit mass or inertia":
// X_q = (1/m) dX/dq in m/s per rad/s; M_q = (1/I_yy) dM/dq in 1/s; L_p = (1/I_xx) dL/dp; N_r =
// (1/I_zz) dN/dr ...) or non-dimensional (C_mq = dC_m/d(q c / 2V), C_lp = dC_l/d(p b / 2V), ...).
enum RateIndex { rXq = 0, rZq, rMq, rYp, rYr, rLp, rLr, rNp, rNr };
inline constexpr int rate_count = 9;
// Key names in the [rates] table: dimensional and non-dimensional forms of each derivative.
inline constexpr std::array<const char*, rate_count> rate_dimensional_keys = {
    "Xq_m_s", "Zq_m_s", "Mq_per_s", "Yp_m_s", "Yr_m_s", "Lp_per_s", "Lr_per_s", "Np_per_s", "Nr_per_s"};
inline constexpr std::array<const char*, rate_count> rate_nondimensional_keys = {"CXq", "CZq", "Cmq", "CYp", "CYr",
                                                                                 "Clp", "Clr", "Cnp", "Cnr"};

struct RateDerivative {
  double value = 0;         // in the units of its key (a table's value at [rates] alpha_deg, else its first)
  bool dimensional = true;  // false: non-dimensional
  bool given = false;       // false: absent, zero
  // Non-dimensional only: the values at AeroModel::rates_alpha_rad ([rates] alpha_table_deg), linear
  // in α between them and held beyond; empty: `value` at every α.
  std::vector<double> by_alpha;
  // The value at α (rad); `value` when there is no table or α is NaN.
  double value_at(const std::vector<double>& alpha_grid_rad, double alpha_rad) const;
};

struct AeroModel {
  std::string name;             // [info] name, or the file name
  std::string origin;           // the file it was read from
  ReferenceGeometry reference;  // S (m^2), c (m), b (m)

  double mass_kg = 0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Identity();  // about the cg, body axes (tensor form)

  // Flight condition. With density_kg_m3 given the density is constant (also in the 6-DOF fall);
  // otherwise it comes from the US Standard Atmosphere 1976 at altitude_m.
  double altitude_m = 0;
  bool constant_density = false;
  double density_kg_m3 = 0;  // at altitude_m (or the given constant)
  double gravity_m_s2 = 9.80665;

  // Coefficients and the (alpha, beta) box they are valid on (the fitted range), rad.
  bool alpha_in_degrees = true;  // alpha_unit
  double alpha_center = 0;       // in alpha_unit
  std::array<Coefficient, 6> coefficients;
  double alpha_min_rad = -std::numbers::pi, alpha_max_rad = std::numbers::pi;
  double beta_min_rad = -0.5 * std::numbers::pi, beta_max_rad = 0.5 * std::numbers::pi;

  std::array<RateDerivative, rate_count> rates;
  // What the [rates] table says about itself (docs/aero-model.md): body axes about the cg are the only
  // convention read; the α they were taken at and their provenance are kept for reports.
  std::optional<double> rates_alpha_deg;  // [rates] alpha_deg
  std::vector<double> rates_alpha_rad;    // [rates] alpha_table_deg (empty: scalar derivatives)
  std::string rates_source;               // [rates] source ("" when not said)

  // Extra slopes added by parameter studies (root loci): C += d_alpha (alpha - slope_center_alpha)
  // + d_beta beta, per rad. Zero for a model read from a file.
  std::array<double, 6> delta_alpha_slope_per_rad{};
  std::array<double, 6> delta_beta_slope_per_rad{};
  double slope_center_alpha_rad = 0;

  // Static coefficients at (alpha, beta), rad.
  BodyCoefficients coefficients_at(double alpha_rad, double beta_rad) const;
  // d(coefficients)/d(alpha) and d/d(beta), per rad (central differences of coefficients_at).
  BodyCoefficients alpha_derivatives(double alpha_rad, double beta_rad) const;
  BodyCoefficients beta_derivatives(double alpha_rad, double beta_rad) const;
  // Names of the coefficients that are absent (identically zero).
  std::vector<std::string> absent_coefficients() const;
  // True when CX, CZ, Cm are even and CY, Cl, Cn odd in beta (checked over the alpha range).
  bool symmetric_in_beta() const;
  bool in_fitted_range(double alpha_rad, double beta_rad) const;

  // Dimensional value (SI, per mass or inertia as documented above) of a rate derivative at
  // airspeed V and density rho; and its non-dimensional value.
  // A derivative tabulated in α is taken at alpha_rad (NaN: its `value`).
  double dimensional_rate(RateIndex r, double airspeed_m_s, double density_kg_m3,
                          double alpha_rad = std::numeric_limits<double>::quiet_NaN()) const;
  double nondimensional_rate(RateIndex r, double airspeed_m_s, double density_kg_m3,
                             double alpha_rad = std::numeric_limits<double>::quiet_NaN()) const;

  // Aerodynamic force and moment (N, N m; body axes, about the cg) at body velocity relative to
  // the air `velocity_m_s`, angular rate `omega_rad_s` and density `rho`.
  std::pair<Vec3<frame::Body>, Vec3<frame::Body>> force_moment(const Vec3<frame::Body>& velocity_m_s,
                                                               const Vec3<frame::Body>& omega_rad_s,
                                                               double density_kg_m3) const;
};

// Read a model from a Config (every key declared with its default and range; cfg.finish() is
// called, so unknown keys are errors). InputError for every bad value (one line, file:line).
AeroModel load_aero_model(const Config& cfg);
// Convenience: from a file, with `--set` overrides.
AeroModel load_aero_model_file(const std::string& path, const std::vector<std::string>& overrides = {});

// Check a mass-property set: mass > 0, inertia symmetric, positive definite, principal moments
// satisfying the triangle inequality. Returns an empty string when valid, else the reason.
std::string inertia_problem(const Eigen::Matrix3d& inertia_kg_m2);

// Parameters a study may vary (root loci): any rate key of [rates] (dimensional or not), altitude_m,
// density_kg_m3, mass_kg, gravity_m_s2, Ixx_kg_m2, Iyy_kg_m2, Izz_kg_m2, Ixz_kg_m2 (the product of
// inertia, tensor element -Ixz), and delta_<C>_alpha_per_rad / delta_<C>_beta_per_rad (an extra
// slope of coefficient C about `slope_center_alpha_rad`). InputError for an unknown name.
AeroModel with_parameter(const AeroModel& model, const std::string& name, double value);
// The list of parameter names with_parameter accepts (for help texts and messages).
std::vector<std::string> parameter_names();
// Current value of a parameter of the model.
double parameter_value(const AeroModel& model, const std::string& name);

}  // namespace fast::dynamics
