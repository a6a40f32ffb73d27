#include "dynamics/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"

namespace fast::dynamics {

namespace {

using units::rad_to_deg;
constexpr double ft = units::m_per_ft;

bool is_velocity(const std::string& s) {
  return s == "u" || s == "v" || s == "w";
}

// scale factor of a state for printing
double state_scale(const std::string& s, UnitSystem u) {
  return (u == UnitSystem::us && is_velocity(s)) ? 1.0 / ft : 1.0;
}
std::string state_unit(const std::string& s, UnitSystem u) {
  if (is_velocity(s)) return u == UnitSystem::us ? "ft/s" : "m/s";
  if (s == "p" || s == "q" || s == "r") return "rad/s";
  return "rad";
}

std::string opt(const std::optional<double>& v, const char* f = "{:10.4g}") {
  return v ? fmt::format(fmt::runtime(f), *v) : fmt::format("{:>10}", "-");
}

nlohmann::json opt_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string eig(std::complex<double> l) {
  return l.imag() == 0 ? fmt::format("{:.4f}", l.real())
                       : fmt::format("{:.4f} {} {:.4f}i", l.real(), l.imag() < 0 ? '-' : '+', std::abs(l.imag()));
}

}  // namespace

UnitSystem unit_system(const std::string& name) {
  if (name == "si") return UnitSystem::si;
  if (name == "us") return UnitSystem::us;
  throw InputError(ErrorContext{.key = "--units", .value = name, .expected = "si or us"});
}

std::string format_modes(const ModalAnalysis& m, UnitSystem u, const std::string& title, bool units_known) {
  std::string o = fmt::format("{}\n", title);
  const auto n = static_cast<std::size_t>(m.A.rows());
  // state matrix
  o += "  state matrix A (rows d/dt of, columns):\n          ";
  for (std::size_t j = 0; j < n; ++j) o += fmt::format("{:>12}", m.states[j]);
  o += "\n";
  for (std::size_t i = 0; i < n; ++i) {
    o += fmt::format("  {:>8}", m.states[i]);
    for (std::size_t j = 0; j < n; ++j)
      o += fmt::format("{:12.5g}", m.A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) *
                                       state_scale(m.states[i], u) / state_scale(m.states[j], u));
    o += "\n";
  }
  if (units_known) {
    o += "  states: ";
    for (std::size_t i = 0; i < n; ++i)
      o += fmt::format("{}{} [{}]", i ? ", " : "", m.states[i], state_unit(m.states[i], u));
    o += "\n";
  }
  o += "\n";
  // modes
  o += fmt::format("  {:<28} {:>24} {:>10} {:>10} {:>10} {:>10} {:>10}\n", "mode", "eigenvalue, 1/s", "wn rad/s",
                   "zeta", "period s", "t_half s", "t_double s");
  for (const Mode& md : m.modes)
    o += fmt::format("  {:<28} {:>24} {:10.4f} {} {} {} {}\n", md.name,
                     md.oscillatory ? eig(md.eigenvalue) + ", conj." : eig(md.eigenvalue), md.wn_rad_s,
                     opt(md.zeta, "{:10.4f}"), opt(md.period_s, "{:10.3f}"), opt(md.t_half_s, "{:10.3f}"),
                     opt(md.t_double_s, "{:10.3f}"));
  // eigenvectors
  o += "\n  eigenvectors (largest scaled component = 1; magnitude in state units, phase deg):\n  ";
  o += fmt::format("{:<10}", "state");
  for (const Mode& md : m.modes) o += fmt::format(" {:>22}", md.name.substr(0, 22));
  o += "\n";
  for (std::size_t i = 0; i < n; ++i) {
    o += fmt::format("  {:<10}", m.states[i]);
    for (const Mode& md : m.modes)
      o += fmt::format(" {:>12.4g} {:>8.1f}deg", md.magnitude[i] * state_scale(m.states[i], u), md.phase_deg[i]);
    o += "\n";
  }
  return o;
}

std::string format_rate_comparison(const DynamicsAnalysis& w, const DynamicsAnalysis& p) {
  std::string o = fmt::format("Modes with the rate derivatives of [rates]{} next to the paper-style estimate\n",
                              w.model.rates_source.empty() ? "" : " (" + w.model.rates_source + ")");
  o += "(X_q = Z_q = 0, M_q = 0 nominal, no lateral rate derivatives; paper sec. VI.D), same trim\n";
  o += fmt::format("  {:<28} {:>24} {:>8}   {:<28} {:>24} {:>8}\n", "mode ([rates])", "eigenvalue, 1/s", "zeta",
                   "mode (paper-style)", "eigenvalue, 1/s", "zeta");
  const std::pair<const ModalAnalysis*, const ModalAnalysis*> blocks[] = {{&w.longitudinal, &p.longitudinal},
                                                                          {&w.lateral, &p.lateral}};
  for (const auto& [pa, pb] : blocks) {
    const ModalAnalysis &a = *pa, &b = *pb;
    auto cell = [](const Mode* md) {
      if (!md) return fmt::format("{:<28} {:>24} {:>8}", "", "", "");
      return fmt::format("{:<28} {:>24} {}", md->name,
                         md->oscillatory ? eig(md->eigenvalue) + ", conj." : eig(md->eigenvalue),
                         opt(md->zeta, "{:8.4f}"));
    };
    // pair the modes by name (" (unstable)" aside: the rates may change it), then the rest in order
    auto base = [](const std::string& n) { return n.substr(0, n.find(" (")); };
    std::vector<bool> used(b.modes.size(), false);
    std::vector<const Mode*> partner(a.modes.size(), nullptr);
    for (std::size_t i = 0; i < a.modes.size(); ++i)
      for (std::size_t k = 0; k < b.modes.size(); ++k)
        if (!used[k] && base(a.modes[i].name) == base(b.modes[k].name)) {
          partner[i] = &b.modes[k];
          used[k] = true;
          break;
        }
    for (std::size_t i = 0; i < a.modes.size(); ++i)
      for (std::size_t k = 0; k < b.modes.size() && !partner[i]; ++k)
        if (!used[k]) {
          partner[i] = &b.modes[k];
          used[k] = true;
        }
    for (std::size_t i = 0; i < a.modes.size(); ++i)
      o += fmt::format("  {}   {}\n", cell(&a.modes[i]), cell(partner[i]));
    for (std::size_t k = 0; k < b.modes.size(); ++k)
      if (!used[k]) o += fmt::format("  {}   {}\n", cell(nullptr), cell(&b.modes[k]));
  }
  return o + "\n";
}

std::string format_report(const DynamicsAnalysis& a, UnitSystem u) {
  const AeroModel& m = a.model;
  const bool us = u == UnitSystem::us;
  const double L = us ? 1 / ft : 1, V = us ? 1 / ft : 1;
  const char* Lu = us ? "ft" : "m";
  const char* Vu = us ? "ft/s" : "m/s";
  std::string o;
  o += fmt::format("FAST dynamics: model '{}' ({})\n", m.name, m.origin);
  o += fmt::format("  reference      S = {:.4g} {}^2, c = {:.4g} {}, b = {:.4g} {}\n", m.reference.area_m2 * L * L, Lu,
                   m.reference.length_m * L, Lu, m.reference.span_m * L, Lu);
  const Eigen::Matrix3d I = m.inertia_kg_m2 * (us ? units::kg_m2_to_slug_ft2(1.0) : 1.0);
  o += fmt::format("  mass           {:.4g} {}; inertia about the cg, body axes ({}):\n",
                   us ? units::kg_to_slug(m.mass_kg) : m.mass_kg, us ? "slug" : "kg", us ? "slug ft^2" : "kg m^2");
  for (int i = 0; i < 3; ++i)
    o += fmt::format("                 [{:10.4g} {:10.4g} {:10.4g}]\n", I(i, 0), I(i, 1), I(i, 2));
  if (m.constant_density)
    o += fmt::format("  condition      density {:.5g} {} (given), g = {:.5g} {}/s^2\n",
                     us ? units::kg_m3_to_slug_ft3(m.density_kg_m3) : m.density_kg_m3, us ? "slug/ft^3" : "kg/m^3",
                     m.gravity_m_s2 * L, Lu);
  else
    o += fmt::format(
        "  condition      altitude {:.1f} {}, density {:.5g} {} (US Standard Atmosphere 1976), g = {:.5g} {}/s^2\n",
        m.altitude_m * L, Lu, us ? units::kg_m3_to_slug_ft3(m.density_kg_m3) : m.density_kg_m3,
        us ? "slug/ft^3" : "kg/m^3", m.gravity_m_s2 * L, Lu);
  o += fmt::format("  fitted range   alpha [{:.1f}, {:.1f}] deg, beta [{:.1f}, {:.1f}] deg; {} in beta\n",
                   rad_to_deg(m.alpha_min_rad), rad_to_deg(m.alpha_max_rad), rad_to_deg(m.beta_min_rad),
                   rad_to_deg(m.beta_max_rad), a.search.symmetric ? "symmetric" : "NOT symmetric");
  const auto absent = m.absent_coefficients();
  std::string abs_list;
  for (const auto& s : absent) abs_list += (abs_list.empty() ? "" : ", ") + s;
  o += fmt::format("  coefficients   {}; absent (taken as zero): {}\n",
                   m.coefficients[iCX].tabulated || m.coefficients[iCZ].tabulated || m.coefficients[iCm].tabulated
                       ? "tables over (alpha, beta)"
                       : fmt::format("polynomials in (alpha - {:g} {}) and beta", m.alpha_center,
                                     m.alpha_in_degrees ? "deg" : "rad"),
                   abs_list.empty() ? "none" : abs_list);
  std::string given, missing;
  for (int r = 0; r < rate_count; ++r) {
    const RateDerivative& d = m.rates[static_cast<std::size_t>(r)];
    if (d.given)
      given += fmt::format("{}{} = {:g}", given.empty() ? "" : ", ",
                           d.dimensional ? rate_dimensional_keys[static_cast<std::size_t>(r)]
                                         : rate_nondimensional_keys[static_cast<std::size_t>(r)],
                           d.value) +
               (d.by_alpha.empty() ? "" : " (table over alpha)");
    else
      missing +=
          fmt::format("{}{}", missing.empty() ? "" : ", ", rate_nondimensional_keys[static_cast<std::size_t>(r)]);
  }
  o += fmt::format("  rates          given: {}; absent (zero): {}\n\n", given.empty() ? "none" : given,
                   missing.empty() ? "none" : missing);

  // trims
  o += fmt::format("Trim points ({} = 0 over the fitted alpha range)\n",
                   a.search.symmetric ? "Cm(alpha, 0)" : "Cm and Cn");
  o += fmt::format("  {:>2} {:>9} {:>9} {:>9} {:>10} {:>10} {:>9} {:>12} {:>8}\n", "#", "alpha deg", "beta deg",
                   fmt::format("V0 {}", Vu), "gamma deg", "theta deg", "phi deg", "dCm/da /rad", "stable");
  for (std::size_t i = 0; i < a.search.trims.size(); ++i) {
    const TrimPoint& t = a.search.trims[i];
    o += fmt::format("  {:>2} {:9.3f} {:9.3f} {:9.3f} {:10.3f} {:10.3f} {:9.3f} {:12.5g} {:>8}{}\n", i + 1,
                     rad_to_deg(t.alpha_rad), rad_to_deg(t.beta_rad), t.airspeed_m_s * V, rad_to_deg(t.gamma_rad),
                     rad_to_deg(t.theta_rad), rad_to_deg(t.phi_rad), t.dCm_dalpha_per_rad,
                     t.statically_stable ? "yes" : "no", i == a.selected ? "   <- linearized" : "");
  }
  const TrimPoint& t = a.trim;
  o += fmt::format(
      "  linearized trim: U0 = {:.4f}, V = {:.4f}, W0 = {:.4f} {}; CL = {:.5f}, CD = {:.5f}, CY = {:.5f}; "
      "Cn_beta = {:.5g}/rad, Cl_beta = {:.5g}/rad{}\n\n",
      t.velocity_m_s.x() * V, t.velocity_m_s.y() * V, t.velocity_m_s.z() * V, Vu, t.wind.CL, t.wind.CD, t.wind.CY,
      t.dCn_dbeta_per_rad, t.dCl_dbeta_per_rad,
      std::abs(t.residual_Cl) > 1e-9 ? fmt::format("; unbalanced Cl = {:.4g}", t.residual_Cl) : "");

  // derivative tables
  const NondimensionalDerivatives& n = a.linear.nondimensional;
  o += "Non-dimensional coefficients and derivatives at trim (body axes; per rad; rates with qc/2V, pb/2V, rb/2V)\n";
  o += fmt::format("  CX  = {:10.5f}   CX_a = {:10.5f}   CXq = {:10.5f}\n", n.CX, n.CX_alpha, n.CXq);
  o += fmt::format("  CZ  = {:10.5f}   CZ_a = {:10.5f}   CZq = {:10.5f}\n", n.CZ, n.CZ_alpha, n.CZq);
  o += fmt::format("  Cm  = {:10.5f}   Cm_a = {:10.5f}   Cmq = {:10.5f}\n", n.Cm, n.Cm_alpha, n.Cmq);
  o += fmt::format("  CY_b = {:10.5f}  CYp = {:10.5f}   CYr = {:10.5f}\n", n.CY_beta, n.CYp, n.CYr);
  o += fmt::format("  Cl_b = {:10.5f}  Clp = {:10.5f}   Clr = {:10.5f}\n", n.Cl_beta, n.Clp, n.Clr);
  o += fmt::format("  Cn_b = {:10.5f}  Cnp = {:10.5f}   Cnr = {:10.5f}\n\n", n.Cn_beta, n.Cnp, n.Cnr);
  const DimensionalDerivatives& d = a.linear.dimensional;
  // in US units: X_u, Z_w... (1/s) unchanged; X_q, Y_p (velocity) and M_u, L_v (per velocity) scale
  o += fmt::format("Dimensional derivatives ({}; per unit mass or inertia)\n", us ? "US units, ft and s" : "SI");
  o += fmt::format("  Xu = {:10.5f} 1/s   Xw = {:10.5f} 1/s   Xq = {:10.5f} {}/rad\n", d.Xu, d.Xw, d.Xq * V, Vu);
  o += fmt::format("  Zu = {:10.5f} 1/s   Zw = {:10.5f} 1/s   Zq = {:10.5f} {}/rad\n", d.Zu, d.Zw, d.Zq * V, Vu);
  o += fmt::format("  Mu = {:10.5f} rad/({} s)  Mw = {:10.5f} rad/({} s)  Mq = {:10.5f} 1/s\n", d.Mu / V, Lu, d.Mw / V,
                   Lu, d.Mq);
  o += fmt::format("  Yv = {:10.5f} 1/s   Yp = {:10.5f} {}/rad   Yr = {:10.5f} {}/rad\n", d.Yv, d.Yp * V, Vu, d.Yr * V,
                   Vu);
  o += fmt::format(
      "  Lv = {:10.5f} rad/({} s)  Lp = {:10.5f} 1/s   Lr = {:10.5f} 1/s   (primed: {:.5f}, {:.5f}, {:.5f})\n",
      d.Lv / V, Lu, d.Lp, d.Lr, d.Lv_primed / V, d.Lp_primed, d.Lr_primed);
  o += fmt::format(
      "  Nv = {:10.5f} rad/({} s)  Np = {:10.5f} 1/s   Nr = {:10.5f} 1/s   (primed: {:.5f}, {:.5f}, {:.5f})\n\n",
      d.Nv / V, Lu, d.Np, d.Nr, d.Nv_primed / V, d.Np_primed, d.Nr_primed);

  o += format_modes(a.longitudinal, u, "Longitudinal (body axes)");
  o += fmt::format(
      "  paper's approximations of the heave-surge mode: rho V0 S CD / m = {:.4f} 1/s, sqrt(2) g / V0 = {:.4f} "
      "rad/s\n\n",
      a.linear.approximations.heave_subsidence_per_s, a.linear.approximations.phugoid_wn_rad_s);
  o += format_modes(a.lateral, u, "Lateral-directional (body axes)");
  o += "\n";
  o += format_modes(a.coupled, u, "Coupled (numerical Jacobian of the nonlinear equations)");
  o += fmt::format(
      "  analytic blocks vs Jacobian: largest difference {:.2e}, longitudinal-lateral coupling {:.2e} "
      "(relative to the largest element)\n",
      a.linear.block_mismatch, a.linear.coupling);
  return o;
}

std::string format_root_locus(const RootLocus& L) {
  std::string o = fmt::format("Root locus over {}: {} samples from {:g} to {:g}\n", L.parameter, L.samples.size(),
                              L.samples.empty() ? 0.0 : L.samples.front().parameter,
                              L.samples.empty() ? 0.0 : L.samples.back().parameter);
  std::size_t invalid = 0;
  for (const auto& s : L.samples) invalid += s.valid ? 0 : 1;
  if (invalid) o += fmt::format("  {} samples without a trim were skipped\n", invalid);
  if (L.crossings.empty()) o += "  no eigenvalue crosses the imaginary axis in this range\n";
  for (const auto& c : L.crossings)
    o += fmt::format("  {:<13} crossing at {} = {:.6g}: eigenvalue {} ({})\n", c.block, L.parameter, c.parameter,
                     eig(c.eigenvalue), c.destabilizing ? "becomes unstable" : "becomes stable");
  return o;
}

nlohmann::json modes_json(const ModalAnalysis& m) {
  nlohmann::json j;
  j["states"] = m.states;
  nlohmann::json A = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.A.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < m.A.cols(); ++k) row.push_back(m.A(i, k));
    A.push_back(row);
  }
  j["A"] = A;
  j["eigenvalues"] = nlohmann::json::array();
  for (const auto& l : m.eigenvalues) j["eigenvalues"].push_back({{"re", l.real()}, {"im", l.imag()}});
  j["modes"] = nlohmann::json::array();
  for (const Mode& md : m.modes) {
    nlohmann::json vec = nlohmann::json::array();
    for (std::size_t i = 0; i < md.magnitude.size(); ++i)
      vec.push_back({{"state", i < m.states.size() ? m.states[i] : std::to_string(i)},
                     {"magnitude", md.magnitude[i]},
                     {"phase_deg", md.phase_deg[i]}});
    j["modes"].push_back({{"name", md.name},
                          {"eigenvalue", {{"re", md.eigenvalue.real()}, {"im", md.eigenvalue.imag()}}},
                          {"wn_rad_s", md.wn_rad_s},
                          {"zeta", opt_json(md.zeta)},
                          {"period_s", opt_json(md.period_s)},
                          {"t_half_s", opt_json(md.t_half_s)},
                          {"t_double_s", opt_json(md.t_double_s)},
                          {"eigenvector", vec}});
  }
  return j;
}

nlohmann::json analysis_json(const DynamicsAnalysis& a) {
  nlohmann::json j;
  j["model"] = {
      {"name", a.model.name},
      {"file", a.model.origin},
      {"absent_coefficients", a.model.absent_coefficients()},
      {"symmetric_in_beta", a.search.symmetric},
      {"density_kg_m3", a.model.density_kg_m3},
      {"altitude_m", a.model.constant_density ? nlohmann::json(nullptr) : nlohmann::json(a.model.altitude_m)}};
  j["trim"] = nlohmann::json::array();
  for (const TrimPoint& t : a.search.trims)
    j["trim"].push_back({{"alpha_deg", rad_to_deg(t.alpha_rad)},
                         {"beta_deg", rad_to_deg(t.beta_rad)},
                         {"V0_m_s", t.airspeed_m_s},
                         {"gamma_deg", rad_to_deg(t.gamma_rad)},
                         {"theta_deg", rad_to_deg(t.theta_rad)},
                         {"phi_deg", rad_to_deg(t.phi_rad)},
                         {"statically_stable", t.statically_stable},
                         {"dCm_dalpha_per_rad", t.dCm_dalpha_per_rad},
                         {"U0_m_s", t.velocity_m_s.x()},
                         {"W0_m_s", t.velocity_m_s.z()},
                         {"CL", t.wind.CL},
                         {"CD", t.wind.CD},
                         {"residual_Cl", t.residual_Cl}});
  j["selected_trim"] = a.selected;
  const DimensionalDerivatives& d = a.linear.dimensional;
  j["derivatives"]["dimensional"] = {{"Xu", d.Xu},
                                     {"Xw", d.Xw},
                                     {"Xq", d.Xq},
                                     {"Zu", d.Zu},
                                     {"Zw", d.Zw},
                                     {"Zq", d.Zq},
                                     {"Mu", d.Mu},
                                     {"Mw", d.Mw},
                                     {"Mq", d.Mq},
                                     {"Yv", d.Yv},
                                     {"Yp", d.Yp},
                                     {"Yr", d.Yr},
                                     {"Lv", d.Lv},
                                     {"Lp", d.Lp},
                                     {"Lr", d.Lr},
                                     {"Nv", d.Nv},
                                     {"Np", d.Np},
                                     {"Nr", d.Nr},
                                     {"Lv_primed", d.Lv_primed},
                                     {"Lp_primed", d.Lp_primed},
                                     {"Lr_primed", d.Lr_primed},
                                     {"Nv_primed", d.Nv_primed},
                                     {"Np_primed", d.Np_primed},
                                     {"Nr_primed", d.Nr_primed}};
  const NondimensionalDerivatives& n = a.linear.nondimensional;
  j["derivatives"]["nondimensional"] = {{"CX", n.CX},
                                        {"CZ", n.CZ},
                                        {"Cm", n.Cm},
                                        {"CX_alpha", n.CX_alpha},
                                        {"CZ_alpha", n.CZ_alpha},
                                        {"Cm_alpha", n.Cm_alpha},
                                        {"CY_beta", n.CY_beta},
                                        {"Cl_beta", n.Cl_beta},
                                        {"Cn_beta", n.Cn_beta},
                                        {"CXq", n.CXq},
                                        {"CZq", n.CZq},
                                        {"Cmq", n.Cmq},
                                        {"CYp", n.CYp},
                                        {"CYr", n.CYr},
                                        {"Clp", n.Clp},
                                        {"Clr", n.Clr},
                                        {"Cnp", n.Cnp},
                                        {"Cnr", n.Cnr}};
  j["longitudinal"] = modes_json(a.longitudinal);
  j["lateral"] = modes_json(a.lateral);
  j["coupled"] = modes_json(a.coupled);
  j["coupled"]["block_mismatch"] = a.linear.block_mismatch;
  j["coupled"]["coupling"] = a.linear.coupling;
  j["approximations"] = {{"heave_subsidence_per_s", a.linear.approximations.heave_subsidence_per_s},
                         {"phugoid_wn_rad_s", a.linear.approximations.phugoid_wn_rad_s}};
  return j;
}

nlohmann::json root_locus_json(const RootLocus& L) {
  nlohmann::json j;
  j["parameter"] = L.parameter;
  j["blocks"] = L.blocks;
  j["crossings"] = nlohmann::json::array();
  for (const auto& c : L.crossings)
    j["crossings"].push_back({{"block", c.block},
                              {"parameter", c.parameter},
                              {"eigenvalue", {{"re", c.eigenvalue.real()}, {"im", c.eigenvalue.imag()}}},
                              {"destabilizing", c.destabilizing}});
  return j;
}

}  // namespace fast::dynamics
