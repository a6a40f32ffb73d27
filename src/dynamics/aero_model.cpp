#include "dynamics/aero_model.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "dynamics/atmosphere.hpp"

namespace fast::dynamics {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

// Index of the interval [x[k], x[k+1]] holding x (clamped), for an ascending grid of >= 2 nodes.
std::size_t interval(const std::vector<double>& xs, double x) {
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t k = it == xs.begin() ? 0 : static_cast<std::size_t>(it - xs.begin()) - 1;
  return std::min(k, xs.size() - 2);
}

// Slope at node k of the data (xs, ys) by three-point finite differences (one-sided at the ends).
double node_slope(const std::vector<double>& xs, const std::vector<double>& ys, std::size_t k) {
  const std::size_t n = xs.size();
  if (k == 0) return (ys[1] - ys[0]) / (xs[1] - xs[0]);
  if (k == n - 1) return (ys[n - 1] - ys[n - 2]) / (xs[n - 1] - xs[n - 2]);
  const double h0 = xs[k] - xs[k - 1], h1 = xs[k + 1] - xs[k];
  const double d0 = (ys[k] - ys[k - 1]) / h0, d1 = (ys[k + 1] - ys[k]) / h1;
  return (h1 * d0 + h0 * d1) / (h0 + h1);  // slope of the parabola through the three nodes
}

// C1 cubic Hermite interpolation of (xs, ys) at x, clamped to the grid; one node: constant.
double hermite(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.size() == 1) return ys[0];
  x = std::clamp(x, xs.front(), xs.back());
  const std::size_t k = interval(xs, x);
  const double h = xs[k + 1] - xs[k], t = (x - xs[k]) / h;
  const double m0 = node_slope(xs, ys, k) * h, m1 = node_slope(xs, ys, k + 1) * h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * ys[k] + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * ys[k + 1] + (t3 - t2) * m1;
}

double& component(BodyCoefficients& c, int i) {
  switch (i) {
    case iCX:
      return c.CX;
    case iCY:
      return c.CY;
    case iCZ:
      return c.CZ;
    case iCl:
      return c.Cl;
    case iCm:
      return c.Cm;
    default:
      return c.Cn;
  }
}

// Reference length of a rate derivative (c for the pitch ones, b for the lateral ones).
double rate_length(const AeroModel& m, RateIndex r) {
  return (r == rXq || r == rZq || r == rMq) ? m.reference.length_m : m.reference.span_m;
}
// Mass or moment of inertia that a dimensional rate derivative is "per".
double rate_inertia(const AeroModel& m, RateIndex r) {
  switch (r) {
    case rXq:
    case rZq:
    case rYp:
    case rYr:
      return m.mass_kg;
    case rMq:
      return m.inertia_kg_m2(1, 1);
    case rLp:
    case rLr:
      return m.inertia_kg_m2(0, 0);
    default:
      return m.inertia_kg_m2(2, 2);
  }
}

std::vector<double> to_rad(std::vector<double> v, double unit_per_rad) {
  for (double& x : v) x /= unit_per_rad;
  return v;
}

void require_ascending(const Section& s, const std::string& key, const std::vector<double>& v, std::size_t min_size) {
  if (v.size() < min_size) s.fail(key, fmt::format("an ascending array of at least {} numbers", min_size));
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1]))
      s.fail(key, "a strictly ascending array", fmt::format("element {} is not above element {}", i + 1, i));
}

}  // namespace

// --- evaluation -----------------------------------------------------------------------------------

double CoefficientTable::value(double alpha, double beta) const {
  const auto nb = static_cast<std::size_t>(values.cols());
  std::vector<double> along_beta(nb), column(alpha_rad.size());
  for (std::size_t j = 0; j < nb; ++j) {
    for (std::size_t i = 0; i < alpha_rad.size(); ++i)
      column[i] = values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    along_beta[j] = hermite(alpha_rad, column, alpha);
  }
  return hermite(beta_rad, along_beta, beta);
}

double Coefficient::value(double alpha_rad, double beta_rad, double unit_per_rad, double alpha_center_unit) const {
  if (!present) return 0.0;
  if (tabulated) return table.value(alpha_rad, beta_rad);
  const double x = alpha_rad * unit_per_rad - alpha_center_unit, y = beta_rad * unit_per_rad;
  double sum = 0;
  for (const PolynomialTerm& t : terms) sum += t.coefficient * std::pow(x, t.alpha_power) * std::pow(y, t.beta_power);
  return sum;
}

BodyCoefficients AeroModel::coefficients_at(double alpha, double beta) const {
  // an angle outside the fitted range may be inside it one turn away (ranges beyond +-180 deg)
  if (alpha < alpha_min_rad && alpha + two_pi <= alpha_max_rad) alpha += two_pi;
  if (alpha > alpha_max_rad && alpha - two_pi >= alpha_min_rad) alpha -= two_pi;
  const double unit = alpha_in_degrees ? 1.0 / units::rad_per_deg : 1.0;
  BodyCoefficients c;
  for (int i = 0; i < 6; ++i)
    component(c, i) = coefficients[static_cast<std::size_t>(i)].value(alpha, beta, unit, alpha_center) +
                      delta_alpha_slope_per_rad[static_cast<std::size_t>(i)] * (alpha - slope_center_alpha_rad) +
                      delta_beta_slope_per_rad[static_cast<std::size_t>(i)] * beta;
  return c;
}

namespace {
constexpr double diff_step = 1e-5;  // rad
BodyCoefficients difference(const BodyCoefficients& p, const BodyCoefficients& m, double h) {
  return {(p.CX - m.CX) / h, (p.CY - m.CY) / h, (p.CZ - m.CZ) / h,
          (p.Cl - m.Cl) / h, (p.Cm - m.Cm) / h, (p.Cn - m.Cn) / h};
}
}  // namespace

BodyCoefficients AeroModel::alpha_derivatives(double a, double b) const {
  return difference(coefficients_at(a + diff_step, b), coefficients_at(a - diff_step, b), 2 * diff_step);
}
BodyCoefficients AeroModel::beta_derivatives(double a, double b) const {
  return difference(coefficients_at(a, b + diff_step), coefficients_at(a, b - diff_step), 2 * diff_step);
}

std::vector<std::string> AeroModel::absent_coefficients() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < 6; ++i)
    if (!coefficients[i].present) out.emplace_back(coefficient_names[i]);
  return out;
}

bool AeroModel::symmetric_in_beta() const {
  const double bmax = std::min(-beta_min_rad, beta_max_rad);
  if (bmax < 0) return false;
  for (int ia = 0; ia <= 24; ++ia) {
    const double a = alpha_min_rad + (alpha_max_rad - alpha_min_rad) * ia / 24.0;
    for (double f : {0.0, 0.03, 0.1, 0.3, 0.7, 1.0}) {
      const double b = f * bmax;
      const BodyCoefficients p = coefficients_at(a, b), m = coefficients_at(a, -b);
      auto same = [](double x, double y) { return std::abs(x - y) <= 1e-9 * (1 + std::abs(x) + std::abs(y)); };
      if (!same(p.CX, m.CX) || !same(p.CZ, m.CZ) || !same(p.Cm, m.Cm) || !same(p.CY, -m.CY) || !same(p.Cl, -m.Cl) ||
          !same(p.Cn, -m.Cn))
        return false;
    }
  }
  return true;
}

bool AeroModel::in_fitted_range(double a, double b) const {
  constexpr double tol = 1e-9;
  const bool alpha_ok = (a >= alpha_min_rad - tol && a <= alpha_max_rad + tol) ||
                        (a + two_pi >= alpha_min_rad - tol && a + two_pi <= alpha_max_rad + tol) ||
                        (a - two_pi >= alpha_min_rad - tol && a - two_pi <= alpha_max_rad + tol);
  return alpha_ok && b >= beta_min_rad - tol && b <= beta_max_rad + tol;
}

double RateDerivative::value_at(const std::vector<double>& grid, double alpha) const {
  if (by_alpha.empty() || by_alpha.size() != grid.size() || !std::isfinite(alpha)) return value;
  if (alpha <= grid.front()) return by_alpha.front();
  if (alpha >= grid.back()) return by_alpha.back();
  std::size_t k = 1;
  while (grid[k] < alpha) ++k;
  const double w = (alpha - grid[k - 1]) / (grid[k] - grid[k - 1]);
  return (1 - w) * by_alpha[k - 1] + w * by_alpha[k];
}

double AeroModel::dimensional_rate(RateIndex r, double V, double rho, double alpha) const {
  const RateDerivative& d = rates[static_cast<std::size_t>(r)];
  if (!d.given) return 0.0;
  if (d.dimensional) return d.value;
  const double len = rate_length(*this, r);
  return rho * V * reference.area_m2 * len * len * d.value_at(rates_alpha_rad, alpha) / (4.0 * rate_inertia(*this, r)) /
         ((r == rXq || r == rZq || r == rYp || r == rYr) ? len : 1.0);
}

double AeroModel::nondimensional_rate(RateIndex r, double V, double rho, double alpha) const {
  const RateDerivative& d = rates[static_cast<std::size_t>(r)];
  if (!d.given) return 0.0;
  if (!d.dimensional) return d.value_at(rates_alpha_rad, alpha);
  const double len = rate_length(*this, r);
  const double per = rho * V * reference.area_m2 * len * len / (4.0 * rate_inertia(*this, r)) /
                     ((r == rXq || r == rZq || r == rYp || r == rYr) ? len : 1.0);
  return per > 0 ? d.value / per : 0.0;
}

std::pair<Vec3<frame::Body>, Vec3<frame::Body>> AeroModel::force_moment(const Vec3<frame::Body>& velocity,
                                                                        const Vec3<frame::Body>& omega,
                                                                        double rho) const {
  const AeroAngles a = aero_angles(velocity);
  const double qbar = dynamic_pressure(rho, a.airspeed);
  const BodyCoefficients c = coefficients_at(a.alpha, a.beta);
  auto [force, moment] = body_force_moment(c, qbar, reference);
  // rate terms: dimensional ones are independent of V; non-dimensional ones scale with rho V
  const double p = omega.x(), q = omega.y(), r = omega.z();
  auto rate = [&](RateIndex i) {
    return rates[static_cast<std::size_t>(i)].given &&
                   (rates[static_cast<std::size_t>(i)].dimensional || a.airspeed > 0)
               ? dimensional_rate(i, a.airspeed, rho, a.alpha) * rate_inertia(*this, i)
               : 0.0;
  };
  force += Vec3<frame::Body>(rate(rXq) * q, rate(rYp) * p + rate(rYr) * r, rate(rZq) * q);
  moment += Vec3<frame::Body>(rate(rLp) * p + rate(rLr) * r, rate(rMq) * q, rate(rNp) * p + rate(rNr) * r);
  return {force, moment};
}

// --- checks ---------------------------------------------------------------------------------------

std::string inertia_problem(const Eigen::Matrix3d& I) {
  if (!I.allFinite()) return "non-finite element";
  const double scale = I.cwiseAbs().maxCoeff();
  if (!((I - I.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * std::max(scale, 1e-300)))
    return "the tensor is not symmetric";
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  const Eigen::Vector3d p = es.eigenvalues();
  if (!(p.minCoeff() > 0))
    return fmt::format("not positive definite (principal moments {:.6g}, {:.6g}, {:.6g} kg m^2)", p(0), p(1), p(2));
  for (int i = 0; i < 3; ++i)
    if (p(i) > p((i + 1) % 3) + p((i + 2) % 3) + 1e-9 * scale)
      return fmt::format(
          "principal moments {:.6g}, {:.6g}, {:.6g} kg m^2 violate the triangle inequality "
          "(no rigid body has one moment larger than the sum of the other two)",
          p(0), p(1), p(2));
  return {};
}

// --- reading --------------------------------------------------------------------------------------

AeroModel load_aero_model(const Config& cfg) {
  AeroModel m;
  const Section root = cfg.root();
  m.origin = cfg.origin();

  const Section info = root.section("info");
  m.name = info.text("name", {.def = std::filesystem::path(cfg.origin()).stem().string()});
  info.text("description", {.def = ""});
  info.text("source", {.def = ""});

  // reference geometry (required, positive)
  const Section ref = root.section("reference", Required::yes);
  const RealSpec positive{.min = 0.0, .min_open = true};
  m.reference.area_m2 = ref.real("area_m2", positive);
  m.reference.length_m = ref.real("length_m", positive);
  m.reference.span_m = ref.real("span_m", positive);

  // mass properties
  const Section mass = root.section("mass", Required::yes);
  m.mass_kg = mass.real("mass_kg", positive);
  m.inertia_kg_m2 = mass.matrix("inertia_kg_m2", 3, 3);
  if (const std::string why = inertia_problem(m.inertia_kg_m2); !why.empty())
    mass.fail("inertia_kg_m2", "a symmetric positive-definite inertia tensor about the cg, kg m^2", why);

  // flight condition: density from the standard atmosphere at altitude_m, or given
  const Section cond = root.section("condition");
  if (cond.has("density_kg_m3")) {
    if (cond.has("altitude_m")) cond.fail("density_kg_m3", "either altitude_m or density_kg_m3, not both");
    m.constant_density = true;
    m.density_kg_m3 = cond.real("density_kg_m3", positive);
  } else {
    m.altitude_m = cond.real("altitude_m", {.def = 0.0, .min = 0.0, .max = atmosphere_max_altitude_m});
    m.density_kg_m3 = standard_atmosphere(m.altitude_m).density_kg_m3;
  }
  m.gravity_m_s2 = cond.real("gravity_m_s2", {.def = units::standard_gravity_m_s2, .min = 0.0, .min_open = true});

  // coefficients
  const Section co = root.section("coefficients", Required::yes);
  m.alpha_in_degrees = co.text("alpha_unit", {.def = "deg", .choices = {"deg", "rad"}}) == "deg";
  const double unit = m.alpha_in_degrees ? 1.0 / units::rad_per_deg : 1.0;  // alpha_unit per rad
  const bool table = co.text("form", {.def = "polynomial", .choices = {"polynomial", "table"}}) == "table";
  std::vector<double> alpha_grid, beta_grid;
  if (table) {
    alpha_grid = co.reals("alpha");
    require_ascending(co, "alpha", alpha_grid, 2);
    if (co.has("beta")) {
      beta_grid = co.reals("beta");
      require_ascending(co, "beta", beta_grid, 1);
    } else {
      beta_grid = {0.0};
    }
  } else {
    m.alpha_center = co.real("alpha_center", {.def = 0.0});
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const std::string key = coefficient_names[i];
    Coefficient& c = m.coefficients[i];
    if (!co.has(key)) continue;
    c.present = true;
    if (table) {
      c.tabulated = true;
      c.table.alpha_rad = to_rad(alpha_grid, unit);
      c.table.beta_rad = to_rad(beta_grid, unit);
      const auto na = static_cast<int>(alpha_grid.size()), nb = static_cast<int>(beta_grid.size());
      if (co.has("beta")) {
        c.table.values = co.matrix(key, na, nb);
      } else {
        const std::vector<double> v = co.reals(key, alpha_grid.size());
        c.table.values = Eigen::Map<const Eigen::VectorXd>(v.data(), na);
      }
      if (!c.table.values.allFinite()) co.fail(key, "finite numbers");
    } else {
      const Eigen::MatrixXd t = co.matrix(key, 0, 3);
      for (Eigen::Index r = 0; r < t.rows(); ++r) {
        const double ip = t(r, 0), jp = t(r, 1);
        if (!(ip >= 0 && jp >= 0 && ip == std::floor(ip) && jp == std::floor(jp) && ip <= 30 && jp <= 30))
          co.fail(key, "terms [i, j, c] with whole powers 0 <= i, j <= 30 of (alpha - alpha_center) and beta",
                  fmt::format("term {} has powers ({}, {})", r + 1, ip, jp));
        c.terms.push_back({static_cast<int>(ip), static_cast<int>(jp), t(r, 2)});
      }
    }
  }

  // the fitted (alpha, beta) box
  const double full = std::numbers::pi * unit;
  const std::vector<double> alpha_def =
      table ? std::vector<double>{alpha_grid.front(), alpha_grid.back()} : std::vector<double>{-full, full};
  const std::vector<double> beta_def = table && beta_grid.size() > 1
                                           ? std::vector<double>{beta_grid.front(), beta_grid.back()}
                                           : std::vector<double>{-0.5 * full, 0.5 * full};
  const std::vector<double> ar = co.reals("alpha_range", 2, {}, alpha_def);
  const std::vector<double> br = co.reals("beta_range", 2, {}, beta_def);
  if (!(ar[0] < ar[1])) co.fail("alpha_range", "[low, high] with low < high");
  if (!(br[0] <= 0 && br[1] >= 0 && br[0] < br[1]))
    co.fail("beta_range", "[low, high] with low <= 0 <= high, low < high");
  if (ar[1] - ar[0] > 2 * full + 1e-9) co.fail("alpha_range", "a range of at most one turn");
  m.alpha_min_rad = ar[0] / unit;
  m.alpha_max_rad = ar[1] / unit;
  m.beta_min_rad = br[0] / unit;
  m.beta_max_rad = br[1] / unit;

  // rate derivatives: each one dimensional or non-dimensional, not both; absent ones are zero
  const Section rates = root.section("rates");
  // the convention of the table, stated in the file: body axes, about the cg (the only one read)
  rates.text("axes", {.def = std::string("body"), .choices = {"body"}});
  rates.text("reference_point", {.def = std::string("cg"), .choices = {"cg"}});
  m.rates_alpha_deg = rates.optional_real("alpha_deg", {.min = -360.0, .max = 360.0});
  m.rates_source = rates.text("source", {.def = std::string("")});
  if (rates.has("alpha_table_deg")) {
    const auto grid = rates.reals("alpha_table_deg", 0, {.min = -360.0, .max = 360.0});
    if (grid.size() < 2 || !std::is_sorted(grid.begin(), grid.end()) ||
        std::adjacent_find(grid.begin(), grid.end()) != grid.end())
      rates.fail("alpha_table_deg", "a strictly ascending array of at least two angles, deg");
    for (double a : grid) m.rates_alpha_rad.push_back(units::deg_to_rad(a));
  }
  for (std::size_t i = 0; i < rate_count; ++i) {
    RateDerivative& d = m.rates[i];
    const bool dim = rates.has(rate_dimensional_keys[i]), nondim = rates.has(rate_nondimensional_keys[i]);
    if (dim && nondim)
      rates.fail(rate_nondimensional_keys[i],
                 fmt::format("either {} or {}, not both", rate_dimensional_keys[i], rate_nondimensional_keys[i]));
    if (nondim) {
      const toml::node* n = rates.raw(rate_nondimensional_keys[i]);
      if (n && n->is_array()) {
        // tabulated in α: one value per alpha_table_deg
        if (m.rates_alpha_rad.empty())
          rates.fail(rate_nondimensional_keys[i], "a number, or an array with alpha_table_deg given");
        d.by_alpha = rates.reals(rate_nondimensional_keys[i], m.rates_alpha_rad.size());
        d.dimensional = false;
        d.given = true;
        d.value = d.value_at(m.rates_alpha_rad,
                             m.rates_alpha_deg ? units::deg_to_rad(*m.rates_alpha_deg) : m.rates_alpha_rad.front());
      } else {
        d = {rates.real(rate_nondimensional_keys[i]), false, true};
      }
    } else {
      d = {rates.real(rate_dimensional_keys[i], {.def = 0.0}), true, dim};
    }
  }

  cfg.finish();
  return m;
}

AeroModel load_aero_model_file(const std::string& path, const std::vector<std::string>& overrides) {
  return load_aero_model(Config::from_file(path, overrides));
}

// --- parameters -----------------------------------------------------------------------------------

std::vector<std::string> parameter_names() {
  std::vector<std::string> n;
  for (const char* k : rate_dimensional_keys) n.emplace_back(k);
  for (const char* k : rate_nondimensional_keys) n.emplace_back(k);
  for (const char* k :
       {"altitude_m", "density_kg_m3", "mass_kg", "gravity_m_s2", "Ixx_kg_m2", "Iyy_kg_m2", "Izz_kg_m2", "Ixz_kg_m2"})
    n.emplace_back(k);
  for (const char* c : coefficient_names) {
    n.push_back(fmt::format("delta_{}_alpha_per_rad", c));
    n.push_back(fmt::format("delta_{}_beta_per_rad", c));
  }
  return n;
}

namespace {
[[noreturn]] void unknown_parameter(const std::string& name) {
  std::string list;
  for (const auto& n : parameter_names()) list += (list.empty() ? "" : ", ") + n;
  throw InputError(ErrorContext{.key = "--param", .value = name, .expected = "one of " + list});
}
}  // namespace

double parameter_value(const AeroModel& m, const std::string& name) {
  for (std::size_t i = 0; i < rate_count; ++i) {
    if (name == rate_dimensional_keys[i])
      return m.dimensional_rate(static_cast<RateIndex>(i), 0.0, 0.0) * (m.rates[i].dimensional ? 1 : 0);
    if (name == rate_nondimensional_keys[i]) return m.rates[i].dimensional ? 0.0 : m.rates[i].value;
  }
  if (name == "altitude_m") return m.altitude_m;
  if (name == "density_kg_m3") return m.density_kg_m3;
  if (name == "mass_kg") return m.mass_kg;
  if (name == "gravity_m_s2") return m.gravity_m_s2;
  if (name == "Ixx_kg_m2") return m.inertia_kg_m2(0, 0);
  if (name == "Iyy_kg_m2") return m.inertia_kg_m2(1, 1);
  if (name == "Izz_kg_m2") return m.inertia_kg_m2(2, 2);
  if (name == "Ixz_kg_m2") return -m.inertia_kg_m2(0, 2);
  for (std::size_t i = 0; i < 6; ++i) {
    if (name == fmt::format("delta_{}_alpha_per_rad", coefficient_names[i])) return m.delta_alpha_slope_per_rad[i];
    if (name == fmt::format("delta_{}_beta_per_rad", coefficient_names[i])) return m.delta_beta_slope_per_rad[i];
  }
  unknown_parameter(name);
}

AeroModel with_parameter(const AeroModel& base, const std::string& name, double value) {
  AeroModel m = base;
  auto bad = [&](const std::string& expected) {
    throw InputError(ErrorContext{.key = name, .value = fmt::format("{}", value), .expected = expected});
  };
  if (!std::isfinite(value)) bad("a finite number");
  for (std::size_t i = 0; i < rate_count; ++i) {
    if (name == rate_dimensional_keys[i]) {
      m.rates[i] = {value, true, true};
      return m;
    }
    if (name == rate_nondimensional_keys[i]) {
      m.rates[i] = {value, false, true};
      return m;
    }
  }
  auto set_inertia = [&](int r, int c, double v) {
    m.inertia_kg_m2(r, c) = v;
    m.inertia_kg_m2(c, r) = v;
    if (const std::string why = inertia_problem(m.inertia_kg_m2); !why.empty()) bad("a valid inertia tensor: " + why);
  };
  if (name == "altitude_m") {
    m.altitude_m = value;
    m.constant_density = false;
    m.density_kg_m3 = standard_atmosphere(value).density_kg_m3;
  } else if (name == "density_kg_m3") {
    if (!(value > 0)) bad("a density > 0 kg/m^3");
    m.constant_density = true;
    m.density_kg_m3 = value;
  } else if (name == "mass_kg") {
    if (!(value > 0)) bad("a mass > 0 kg");
    m.mass_kg = value;
  } else if (name == "gravity_m_s2") {
    if (!(value > 0)) bad("gravity > 0 m/s^2");
    m.gravity_m_s2 = value;
  } else if (name == "Ixx_kg_m2") {
    set_inertia(0, 0, value);
  } else if (name == "Iyy_kg_m2") {
    set_inertia(1, 1, value);
  } else if (name == "Izz_kg_m2") {
    set_inertia(2, 2, value);
  } else if (name == "Ixz_kg_m2") {
    set_inertia(0, 2, -value);
  } else {
    for (std::size_t i = 0; i < 6; ++i) {
      if (name == fmt::format("delta_{}_alpha_per_rad", coefficient_names[i])) {
        m.delta_alpha_slope_per_rad[i] = value;
        return m;
      }
      if (name == fmt::format("delta_{}_beta_per_rad", coefficient_names[i])) {
        m.delta_beta_slope_per_rad[i] = value;
        return m;
      }
    }
    unknown_parameter(name);
  }
  return m;
}

}  // namespace fast::dynamics
