#include "report/test_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "aero/coefficients.hpp"
#include "aero/configuration.hpp"
#include "aero/results_import.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/plot.hpp"
#include "core/units.hpp"
#include "dynamics/aero_model.hpp"
#include "dynamics/atmosphere.hpp"
#include "dynamics/report.hpp"
#include "dynamics/root_locus.hpp"
#include "mesh/render_svg.hpp"
#include "report/html.hpp"

namespace fast::report {

namespace fs = std::filesystem;
using units::rad_to_deg;

namespace {

std::string num(double x, int digits = 4) {
  if (!std::isfinite(x)) return "—";
  return fmt::format("{:.{}g}", x, digits);
}

fs::path run_folder(const aero::TestRecord& t, const aero::RunRecord& r) {
  fs::path p(r.case_dir);
  return p.is_absolute() ? p : fs::path(t.folder) / p;
}

// Index of a coefficient in coefficient_names() (CX … CYw).
std::size_t coefficient_index(const std::string& name) {
  const auto& names = aero::coefficient_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (name == names[i]) return i;
  throw std::invalid_argument("unknown coefficient " + name);
}

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};

// One panel of a coefficient against α: CFD means with error bars (one series per β), fit lines.
void coefficient_panel(plot::Panel& p, const std::string& name, const aero::TestResults& res, const aero::FitSet* fits,
                       const std::string& label_prefix = "", int color0 = 0) {
  const std::size_t k = coefficient_index(name);
  std::map<double, std::vector<std::pair<double, std::pair<double, double>>>> by_beta;  // β → (α, (mean, se))
  for (const auto& r : res.runs) {
    auto it = res.results.find(r.id);
    if (it == res.results.end() || r.is_rate_run()) continue;  // static coefficients only
    by_beta[r.beta_deg].push_back({r.alpha_deg, {it->second.mean[k], it->second.standard_error[k]}});
  }
  int color = color0;
  const aero::PolynomialFit* fit = fits ? fits->find(name) : nullptr;
  for (auto& [beta, pts] : by_beta) {
    std::sort(pts.begin(), pts.end());
    std::vector<double> a, v, e;
    for (const auto& [al, ms] : pts) {
      a.push_back(al);
      v.push_back(ms.first);
      e.push_back(std::isfinite(ms.second) ? ms.second : 0.0);
    }
    const std::string c = kColors[color % 7];
    std::string lab = label_prefix + (by_beta.size() > 1 ? fmt::format("CFD, β = {}°", beta) : "CFD");
    p.scatter(a, v, lab).y_error(e).color(c);
    if (fit && !a.empty()) {
      std::vector<double> fa, fv;
      const double lo = a.front(), hi = a.back();
      for (int i = 0; i <= 60; ++i) {
        double al = lo + (hi - lo) * i / 60.0;
        fa.push_back(al);
        fv.push_back(fit->evaluate(al, beta));
      }
      p.line(fa, fv, label_prefix + "fit").color(c);
    }
    ++color;
  }
  p.x_label("α, deg").y_label(name).title(name + "(α)");
  if (name == "Cm") p.hline(0.0);
}

std::string coefficient_figure(const aero::TestResults& res, const aero::FitSet* fits) {
  plot::Figure fig(2, 3, 400, 300);
  const char* names[6] = {"CX", "CZ", "Cm", "CL", "CD", "Cn"};
  for (int i = 0; i < 6; ++i) coefficient_panel(fig.panel(i / 3, i % 3), names[i], res, fits);
  return fig.svg();
}

// Coefficient histories of every complete run (C_D and C_m against solver time).
std::string history_figure(const std::vector<std::pair<std::string, aero::CoefficientHistory>>& runs,
                           const std::vector<double>& window_start) {
  plot::Figure fig(1, 2, 560, 320);
  auto& d = fig.panel(0, 0).title("Drag coefficient history").x_label("t, s").y_label("C_D");
  auto& m = fig.panel(0, 1).title("Pitching-moment coefficient history").x_label("t, s").y_label("C_m");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& [label, h] = runs[i];
    const std::string c = kColors[i % 7];
    d.line(h.t, h.values[coefficient_index("CD")], label).color(c).line_width(1.0);
    m.line(h.t, h.values[coefficient_index("Cm")], label).color(c).line_width(1.0);
    if (i < window_start.size() && std::isfinite(window_start[i])) {
      d.vline(window_start[i]);
    }
  }
  m.hline(0.0);
  return fig.svg();
}

std::vector<std::pair<std::string, aero::CoefficientHistory>> load_histories(const aero::TestResults& res,
                                                                             std::vector<double>* window_start) {
  std::vector<std::pair<std::string, aero::CoefficientHistory>> out;
  for (const auto& r : res.runs) {
    if (r.status != aero::RunStatus::done) continue;
    const fs::path dir = run_folder(res.test, r);
    try {
      const auto d = aero::read_run_descriptor(dir);
      out.emplace_back(fmt::format("α = {}°, β = {}°", r.alpha_deg, r.beta_deg),
                       aero::read_coefficient_history(dir / d.output_dir / "forces.csv", d));
      if (window_start) {
        auto it = res.results.find(r.id);
        window_start->push_back(it != res.results.end() ? it->second.window_start_s : NAN);
      }
    } catch (const Error& e) {
      log::warn("report: no history for run {}: {}", r.label, e.what());
    }
  }
  return out;
}

std::vector<std::vector<std::string>> trim_rows(const dynamics::TrimSearch& s) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& t : s.trims)
    rows.push_back({num(rad_to_deg(t.alpha_rad)), num(rad_to_deg(t.beta_rad)), num(t.airspeed_m_s),
                    num(rad_to_deg(t.gamma_rad)), num(rad_to_deg(t.theta_rad)), num(t.wind.CL), num(t.wind.CD),
                    num(t.dCm_dalpha_per_rad), t.statically_stable ? "stable" : "unstable"});
  return rows;
}

std::vector<std::vector<std::string>> mode_rows(const dynamics::ModalAnalysis& m) {
  std::vector<std::vector<std::string>> rows;
  auto opt = [](const std::optional<double>& v) { return v ? num(*v) : std::string("—"); };
  for (const auto& md : m.modes)
    rows.push_back({md.name,
                    num(md.eigenvalue.real()) + (md.oscillatory ? " ± " + num(md.eigenvalue.imag()) + "i" : ""),
                    num(md.wn_rad_s), opt(md.zeta), opt(md.period_s), opt(md.t_half_s), opt(md.t_double_s)});
  return rows;
}

const std::vector<std::string> kModeHeader = {"mode",      "eigenvalue, 1/s", "ω_n, rad/s", "ζ",
                                              "period, s", "t½, s",           "t×2, s"};

}  // namespace

std::string configuration_picture(const aero::AeroConfiguration& c) {
  // One mesh, one tag per part (the segment tags of the body are merged into the part's name).
  mesh::TriangleMesh<frame::Body> all;
  for (const auto& part : c.parts) {
    mesh::TriangleMesh<frame::Body> m = part.mesh;
    m.tag_names = {part.name};
    std::fill(m.tags.begin(), m.tags.end(), 0);
    if (m.tags.size() != m.triangles.size()) m.tags.assign(m.triangles.size(), 0);
    all.append(m);
  }
  // Body axes: x toward the head, y right hand, z out of the chest.
  std::vector<mesh::View> views = {
      {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::UnitX(), "front (looking at the chest)"},
      {Eigen::Vector3d(0, -1, 0), Eigen::Vector3d::UnitX(), "right side"},
      {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitX(), "back"}};
  mesh::RenderOptions o;
  o.width_px = 960;
  o.height_px = 440;
  o.light = Eigen::Vector3d(0.6, -0.3, 0.3);
  o.tag_colors = {{"manikin", "#d8b08c"}};
  return mesh::render_svg(all, views, o);
}

TestReport write_test_report(const fs::path& database, const std::string& test, const ReportOptions& options) {
  TestReport out;
  const fs::path dir = options.out_dir.empty() ? fs::path(test + "-report") : options.out_dir;
  fs::create_directories(dir);
  const aero::TestResults res = aero::load_results(database, test);
  const aero::TestRecord& t = res.test;

  HtmlPage page("FAST aerodynamic test “" + t.name + "”");

  // --- configuration -------------------------------------------------------------------------
  int done = 0, failed = 0, pending = 0;
  for (const auto& r : res.runs) {
    if (r.status == aero::RunStatus::done)
      ++done;
    else if (r.status == aero::RunStatus::failed)
      ++failed;
    else
      ++pending;
  }
  std::optional<aero::AeroConfiguration> config;
  try {
    config = aero::load_configuration(t.manikin, database);
  } catch (const Error& e) {
    out.notes.push_back(
        fmt::format("the configuration '{}' could not be loaded for the picture: {}", t.manikin, e.what()));
  }
  page.heading("Configuration");
  std::vector<std::pair<std::string, std::string>> kv = {
      {"manikin / configuration", t.manikin},
      {"angles of attack, deg", fmt::format("{}", fmt::join(t.alpha_deg, ", "))},
      {"sideslip angles, deg", fmt::format("{}", fmt::join(t.beta_deg, ", "))},
      {"airspeed", num(t.airspeed_m_s) + " m/s"},
      {"density", num(t.density_kg_m3) + " kg/m³"},
      {"kinematic viscosity", num(t.viscosity_m2_s) + " m²/s"},
      {"Reynolds number (V c / ν)", num(t.reynolds, 3)},
      {"reference angles (CFD x axis)", fmt::format("α = {}°, β = {}°", t.alpha_ref_deg, t.beta_ref_deg)},
      {"grid cells (estimated)", fmt::format("{}", res.geometry.estimated_cells())},
      {"runs", fmt::format("{} complete, {} failed, {} pending", done, failed, pending)},
      {"created", t.created_at}};
  if (config) {
    kv.insert(kv.begin() + 1, {"mass", num(config->mass_kg) + " kg"});
    kv.insert(kv.begin() + 2,
              {"reference S, c, b", fmt::format("{} m², {} m, {} m", num(config->reference.area_m2),
                                                num(config->reference.length_m), num(config->reference.span_m))});
    const Eigen::Matrix3d& I = config->inertia_kg_m2;
    kv.insert(kv.begin() + 3,
              {"inertia about the cg (body axes), kg m²",
               fmt::format("Ixx {}, Iyy {}, Izz {}, Ixz {}", num(I(0, 0)), num(I(1, 1)), num(I(2, 2)), num(-I(0, 2)))});
  }
  page.key_values(kv);
  if (config) {
    std::string pic = configuration_picture(*config);
    write_file_atomic(dir / "configuration.svg", pic);
    page.figure(pic,
                "The configuration in body axes (x toward the head, y toward the right hand, z out of the chest); "
                "each part a colour.");
  }
  if (failed > 0) {
    std::string why;
    for (const auto& r : res.runs)
      if (r.status == aero::RunStatus::failed) why += fmt::format("{} ({}); ", r.label, r.reason);
    out.notes.push_back("failed runs: " + why);
  }
  if (pending > 0)
    out.notes.push_back(
        fmt::format("{} runs are not complete; run `fast aero test run {}` to finish them", pending, t.name));
  // runs whose averages are unreliable, from their stored results (warned when they ended, and again here)
  for (const auto& r : res.runs)
    if (auto it = res.results.find(r.id); it != res.results.end() && !it->second.window_reliable) {
      out.notes.push_back(aero::unsettled_warning(r.label));
      log::warn("{}", aero::unsettled_warning(r.label));
    }

  // --- coefficients and fits -----------------------------------------------------------------
  std::optional<aero::FitSet> fits;
  if (done > 0) {
    try {
      fits = aero::fit_test(database, test, {.order = options.fit_order});
    } catch (const Error& e) {
      out.notes.push_back(std::string("no fit: ") + e.what());
    }
  }
  page.heading("Aerodynamic coefficients");
  page.paragraph(
      "Body-axis coefficients C_X, C_Z, C_m (about the cg) and wind-axis C_L, C_D against the angle of attack: "
      "markers are the CFD means over each run's averaging window with ±1 standard error (batch means); "
      "lines are the least-squares polynomial fits exported to the dynamics module.");
  std::string coeff_svg = coefficient_figure(res, fits ? &*fits : nullptr);
  write_file_atomic(dir / "coefficients.svg", coeff_svg);
  page.figure(coeff_svg);
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& r : res.runs) {
      auto it = res.results.find(r.id);
      std::vector<std::string> row = {r.label, num(r.alpha_deg), num(r.beta_deg),
                                      std::string(aero::to_string(r.status))};
      for (const char* c : {"CX", "CZ", "Cm", "CL", "CD"}) {
        std::size_t k = coefficient_index(c);
        row.push_back(it == res.results.end() ? "—"
                                              : num(it->second.mean[k]) + " ± " + num(it->second.standard_error[k], 2));
      }
      row.push_back(num(r.wall_s, 3));
      rows.push_back(row);
    }
    page.table({"run", "α, deg", "β, deg", "status", "C_X", "C_Z", "C_m", "C_L", "C_D", "wall, s"}, rows, "Runs");
  }
  if (fits) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& f : fits->fits) {
      std::string terms;
      for (const auto& term : f.terms)
        terms += fmt::format("{}{}·a^{}·β^{} ", term.coefficient >= 0 ? "+" : "", num(term.coefficient),
                             term.alpha_power, term.beta_power);
      rows.push_back(
          {f.name, fmt::format("{}", f.samples), num(f.r_squared), num(f.rmse, 3), num(f.loo_rmse, 3), terms});
    }
    page.table({"coefficient", "runs", "R²", "RMSE", "leave-one-out RMSE",
                fmt::format("terms (a = α − {}°, degrees)", fits->alpha_center_deg)},
               rows, "Fits");
    out.aero_model = dir / "aero.toml";
    aero::write_aero_model(out.aero_model, *fits, {.altitude_m = 0.0});
    page.paragraph("Aero model for `fast dynamics`: " + out.aero_model.filename().string() + " (sea level; " +
                   "`--set condition.altitude_m=…` for another altitude).");
  }

  // --- dynamics ------------------------------------------------------------------------------
  page.heading("Free fall: trim, terminal velocity and modes");
  if (!out.aero_model.empty()) {
    try {
      dynamics::AeroModel model = dynamics::load_aero_model_file(out.aero_model.string());
      dynamics::DynamicsAnalysis a = dynamics::analyze_model(model);
      page.table(
          {"α0, deg", "β0, deg", "V0, m/s", "γ0, deg", "Θ0, deg", "C_L", "C_D", "dC_m/dα, 1/rad", "static stability"},
          trim_rows(a.search), "Trim points at sea level (C_m = 0); the first stable one is linearized");
      for (double alt : {0.0, 3000.0}) {
        dynamics::AeroModel m2 =
            dynamics::load_aero_model_file(out.aero_model.string(), {fmt::format("condition.altitude_m={}", alt)});
        dynamics::DynamicsAnalysis a2 = dynamics::analyze_model(m2, a.trim.alpha_rad);
        out.terminal.push_back({alt, a2.trim.density_kg_m3, a2.trim.airspeed_m_s, rad_to_deg(a2.trim.alpha_rad), true});
      }
      page.table({"altitude, m", "density, kg/m³", "terminal velocity, m/s"},
                 {{"0", num(out.terminal[0].density_kg_m3), num(out.terminal[0].airspeed_m_s)},
                  {"3000", num(out.terminal[1].density_kg_m3), num(out.terminal[1].airspeed_m_s)}},
                 "Terminal velocity of the linearized trim (US Standard Atmosphere 1976)");
      const double v0 = out.terminal[0].airspeed_m_s;
      const double dev = 100.0 * (v0 - kPublishedBellyToEarthSpeed_m_s) / kPublishedBellyToEarthSpeed_m_s;
      const double drag_area_m2 = terminal_drag_area_m2(model.mass_kg, out.terminal[0].density_kg_m3, v0);
      const double area_dev =
          100.0 * (drag_area_m2 - kPublishedBellyToEarthDragArea_m2) / kPublishedBellyToEarthDragArea_m2;
      std::string plaus = fmt::format(
          "Plausibility: the published belly-to-earth fall rate at low altitude is about {:.1f} m/s (≈ 120 mph) for a "
          "typical jumper of about 80 kg; this model ({:.1f} kg) gives {:.1f} m/s at sea level ({:+.0f} %). The "
          "mass-independent drag area at the trim, C_D S = 2 m g / (ρ V²) = {:.3f} m², is {:+.0f} % from the published "
          "≈ {:.2f} m² (source: {}).",
          kPublishedBellyToEarthSpeed_m_s, model.mass_kg, v0, dev, drag_area_m2, area_dev,
          kPublishedBellyToEarthDragArea_m2, kPublishedBellyToEarthSource);
      if (std::abs(area_dev) > 5)
        plaus +=
            " The grid is the first suspect for the difference (see the grid-resolution note below): limbs a cell or "
            "two thick are under-resolved by the stair-step surface, and their drag with them; the Reynolds number "
            "of the test and the averaging window are the others.";
      page.paragraph(plaus);
      const bool cfd_rates = fits && !fits->rates.empty();
      const std::string with = cfd_rates ? ", CFD rate derivatives" : "";
      page.table(kModeHeader, mode_rows(a.longitudinal),
                 "Longitudinal modes (states u, w, q, θ; body axes" + with + ")");
      page.table(kModeHeader, mode_rows(a.lateral), "Lateral-directional modes (states v, p, r, φ" + with + ")");
      if (cfd_rates) {
        // The rate derivatives of the rate runs, and the modes without them: the paper's estimate
        // (sec. VI.D: X_q ≈ Z_q ≈ 0, M_q = 0 nominal; no lateral rate derivatives), which is what a
        // test without rate runs exports.
        std::vector<std::vector<std::string>> rows;
        const double at = model.rates_alpha_deg.value_or(fits->alpha_center_deg);
        for (const auto& r : fits->rates) {
          const aero::RateSlope v = r.at(at);
          std::string by_alpha;
          for (std::size_t k = 0; k < r.alpha_deg.size(); ++k)
            by_alpha += fmt::format("{}{}°: {} ± {}", k ? "; " : "", num(r.alpha_deg[k]), num(r.at_alpha[k].slope),
                                    num(r.at_alpha[k].standard_error, 2));
          const auto idx = static_cast<dynamics::RateIndex>(
              std::find(dynamics::rate_nondimensional_keys.begin(), dynamics::rate_nondimensional_keys.end(), r.key) -
              dynamics::rate_nondimensional_keys.begin());
          rows.push_back({r.key, num(v.slope) + " ± " + num(v.standard_error, 2),
                          num(model.dimensional_rate(idx, a.trim.airspeed_m_s, a.trim.density_kg_m3, a.trim.alpha_rad)),
                          dynamics::rate_dimensional_keys[static_cast<std::size_t>(idx)], by_alpha});
        }
        page.table({"derivative", fmt::format("at α = {}°", num(at)), "dimensional at the trim", "unit key",
                    "by α of the rate runs (± 1 SE)"},
                   rows,
                   fmt::format("Rate derivatives from the rotating-frame runs (body axes, about the cg, per "
                               "p̂ = pb/2V, q̂ = qc/2V, r̂ = rb/2V; β = {}°)",
                               num(fits->rate_beta_deg)));
        dynamics::DynamicsAnalysis pa =
            dynamics::analyze_model(dynamics::with_paper_rate_estimate(model), a.trim.alpha_rad);
        page.table(kModeHeader, mode_rows(pa.longitudinal),
                   "Longitudinal modes with the paper-style estimate instead (X_q = Z_q = 0, M_q = 0 nominal)");
        page.table(kModeHeader, mode_rows(pa.lateral),
                   "Lateral-directional modes with the paper-style estimate instead (no rate derivatives)");
        out.paper_analysis = std::move(pa);
      }
      page.html("<details><summary>Full dynamics output (derivatives, matrices, eigenvectors)</summary><pre>" +
                escape(dynamics::format_report(a, dynamics::UnitSystem::si)) + "</pre></details>");
      // Root locus.
      try {
        dynamics::RootLocus locus = dynamics::model_root_locus(model, options.locus_parameter, options.locus_from,
                                                               options.locus_to, options.locus_steps, a.trim.alpha_rad);
        const fs::path svg = dir / "root_locus.svg";
        dynamics::plot_root_locus(locus, svg, options.locus_parameter);
        write_file_atomic(dir / "root_locus.csv", dynamics::root_locus_csv(locus));
        std::string caption = fmt::format("Root locus as {} goes from {} to {}.", options.locus_parameter,
                                          options.locus_from, options.locus_to);
        for (const auto& c : locus.crossings)
          caption +=
              fmt::format(" The {} block crosses the imaginary axis at {} = {:.4g} ({}).", c.block,
                          options.locus_parameter, c.parameter, c.destabilizing ? "destabilizing" : "stabilizing");
        page.figure(read_file(svg), caption);
      } catch (const Error& e) {
        out.notes.push_back(std::string("no root locus: ") + e.what());
      }
      out.analysis = std::move(a);
    } catch (const Error& e) {
      out.notes.push_back(std::string("no trim analysis: ") + e.what());
      // Without a trim, the speed at which the aerodynamic force balances the weight, at the angle of
      // attack where |C_m| is smallest: a check of the drag level, not an equilibrium.
      try {
        dynamics::AeroModel model = dynamics::load_aero_model_file(out.aero_model.string());
        const dynamics::TrimSearch search = dynamics::find_trims(model);
        std::size_t best = 0;
        for (std::size_t i = 0; i < search.Cm.size(); ++i)
          if (std::abs(search.Cm[i]) < std::abs(search.Cm[best])) best = i;
        const double alpha = search.alpha_rad.at(best);
        std::vector<std::vector<std::string>> rows;
        for (double alt : {0.0, 3000.0}) {
          dynamics::AeroModel m2 =
              dynamics::load_aero_model_file(out.aero_model.string(), {fmt::format("condition.altitude_m={}", alt)});
          const dynamics::TrimPoint p = dynamics::trim_at(m2, alpha, 0.0);
          out.terminal.push_back({alt, p.density_kg_m3, p.airspeed_m_s, rad_to_deg(alpha), false});
          rows.push_back({num(alt), num(p.density_kg_m3), num(p.airspeed_m_s)});
        }
        page.table({"altitude, m", "density, kg/m³", "speed, m/s"}, rows,
                   fmt::format("No trim: speed at which the aerodynamic force balances the weight at α = {:.1f}° "
                               "(smallest |C_m| in the tested range) — a check of the drag level, not an equilibrium",
                               rad_to_deg(alpha)));
        const double v0 = out.terminal[0].airspeed_m_s;
        page.paragraph(
            fmt::format("The published belly-to-earth fall rate at low altitude is about {:.1f} m/s; this "
                        "balance gives {:.1f} m/s at sea level ({:+.0f} %).",
                        kPublishedBellyToEarthSpeed_m_s, v0,
                        100.0 * (v0 - kPublishedBellyToEarthSpeed_m_s) / kPublishedBellyToEarthSpeed_m_s));
      } catch (const Error& e2) {
        out.notes.push_back(std::string("no force balance either: ") + e2.what());
      }
    }
  } else {
    page.paragraph("No complete runs yet: no fit, no trim.");
  }

  // --- histories -------------------------------------------------------------------------------
  std::vector<double> starts;
  auto hist = load_histories(res, &starts);
  if (!hist.empty()) {
    page.heading("Force and moment histories");
    std::string svg = history_figure(hist, starts);
    write_file_atomic(dir / "histories.svg", svg);
    page.figure(svg,
                "Coefficient histories of each run against solver time; grey vertical lines mark the start of the "
                "automatically chosen averaging windows (MSER-5).");
  }

  // --- what the grid resolves ---------------------------------------------------------------------
  if (!res.results.empty()) {
    GridResolution g;
    g.spacing_m = res.geometry.grid[1].spacing;
    g.body_length_m = res.geometry.body_length;
    g.cells_per_body_length = g.body_length_m / g.spacing_m;
    double cn = 0;
    g.cm_min = std::numeric_limits<double>::infinity();
    g.cm_max = -g.cm_min;
    const std::size_t kx = coefficient_index("CX"), kz = coefficient_index("CZ"), km = coefficient_index("Cm");
    for (const auto& [id, r] : res.results) {
      cn = std::max(cn, std::hypot(r.mean[kx], r.mean[kz]));
      g.cm_min = std::min(g.cm_min, r.mean[km]);
      g.cm_max = std::max(g.cm_max, r.mean[km]);
    }
    const double c = config ? config->reference.length_m : 1.0;
    g.cm_uncertainty = cn * 0.5 * g.spacing_m / c;
    const double largest = std::max(std::abs(g.cm_min), std::abs(g.cm_max));
    out.notes.push_back(fmt::format(
        "grid resolution: {:.0f} cells per body length (h = {:.3g} m near the body, D = {:.3g} m): the stair-step "
        "surface "
        "places the body, and so its centre of pressure, only to about ±h/2 = {:.2g} m, i.e. C_m to about ±{:.2g} "
        "(C_N h / 2c with C_N = {:.2f}); the runs' C_m lie in [{:.3g}, {:.3g}], a centre of pressure at most {:.2g} m "
        "({:.1f} cells) from the cg",
        g.cells_per_body_length, g.spacing_m, g.body_length_m, 0.5 * g.spacing_m, g.cm_uncertainty, cn, g.cm_min,
        g.cm_max, cn > 0 ? largest * c / cn : 0.0, cn > 0 ? largest * c / cn / g.spacing_m : 0.0));
    out.resolution = g;
  }

  if (!out.notes.empty()) {
    page.heading("Notes");
    for (const auto& n : out.notes) page.note(n);
  }
  out.html = dir / "report.html";
  page.write(out.html);
  return out;
}

fs::path write_comparison_report(const fs::path& database, const std::vector<std::string>& tests,
                                 const ReportOptions& options) {
  if (tests.size() < 2) throw InputError("a comparison needs at least two tests");
  const fs::path dir = options.out_dir.empty() ? fs::path("comparison-report") : options.out_dir;
  fs::create_directories(dir);
  HtmlPage page("FAST comparison: " + fmt::format("{}", fmt::join(tests, ", ")));
  std::vector<aero::TestResults> all;
  std::vector<std::optional<aero::FitSet>> fits;
  for (const auto& name : tests) {
    all.push_back(aero::load_results(database, name));
    try {
      fits.push_back(aero::fit_test(database, name, {.order = options.fit_order}));
    } catch (const Error&) {
      fits.emplace_back();
    }
  }
  // Pictures side by side.
  std::vector<std::string> pics, caps;
  for (const auto& r : all) {
    try {
      pics.push_back(configuration_picture(aero::load_configuration(r.test.manikin, database)));
      caps.push_back(r.test.name + " (" + r.test.manikin + ")");
    } catch (const Error&) {
    }
  }
  if (!pics.empty()) {
    page.heading("Configurations");
    page.figure_row(pics, caps);
  }
  // Coefficients on shared axes.
  page.heading("Coefficients");
  plot::Figure fig(2, 3, 400, 300);
  const char* names[6] = {"CX", "CZ", "Cm", "CL", "CD", "Cn"};
  for (int i = 0; i < 6; ++i)
    for (std::size_t k = 0; k < all.size(); ++k)
      coefficient_panel(fig.panel(i / 3, i % 3), names[i], all[k], fits[k] ? &*fits[k] : nullptr,
                        all[k].test.name + ": ", static_cast<int>(k));
  page.figure(fig.svg(), "Each test in its own colour: CFD means ±1 standard error and fits.");
  // Histories on shared axes: drag and pitching moment (dimensional, as the paper's Figure 4).
  page.heading("Force and moment histories");
  plot::Figure h(1, 2, 560, 320);
  auto& d = h.panel(0, 0).title("Drag").x_label("t, s").y_label("D, N");
  auto& m = h.panel(0, 1).title("Pitching moment about the cg").x_label("t, s").y_label("M, N m");
  for (std::size_t k = 0; k < all.size(); ++k) {
    auto hist = load_histories(all[k], nullptr);
    std::optional<aero::AeroConfiguration> c;
    try {
      c = aero::load_configuration(all[k].test.manikin, database);
    } catch (const Error&) {
    }
    const double q = dynamic_pressure(all[k].test.density_kg_m3, all[k].test.airspeed_m_s);
    const double S = c ? c->reference.area_m2 : 1.0, cref = c ? c->reference.length_m : 1.0;
    for (std::size_t i = 0; i < hist.size(); ++i) {
      std::vector<double> D = hist[i].second.values[coefficient_index("CD")],
                          M = hist[i].second.values[coefficient_index("Cm")];
      for (auto& x : D) x *= q * S;
      for (auto& x : M) x *= q * S * cref;
      const std::string col = kColors[k % 7];
      std::string lab = i == 0 ? all[k].test.name : "";
      d.line(hist[i].second.t, D, lab).color(col).line_width(1.0).dashed(i > 0);
      m.line(hist[i].second.t, M, lab).color(col).line_width(1.0).dashed(i > 0);
    }
  }
  page.figure(h.svg(), "Every run of each test (solid: the first run, dashed: the others).");
  // Trim side by side.
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (!fits[k]) {
      rows.push_back({all[k].test.name, "no complete runs", "", "", ""});
      continue;
    }
    const fs::path model_file = dir / (all[k].test.name + "-aero.toml");
    aero::write_aero_model(model_file, *fits[k], {.altitude_m = 0.0});
    try {
      auto a = dynamics::analyze_model(dynamics::load_aero_model_file(model_file.string()));
      rows.push_back({all[k].test.name, num(rad_to_deg(a.trim.alpha_rad)), num(a.trim.airspeed_m_s),
                      num(rad_to_deg(a.trim.theta_rad)), a.trim.statically_stable ? "stable" : "unstable"});
    } catch (const Error& e) {
      rows.push_back({all[k].test.name, "no trim", "", "", e.what()});
    }
  }
  page.heading("Trim");
  page.table({"test", "α0, deg", "V0 (sea level), m/s", "Θ0, deg", "static stability"}, rows);
  const fs::path html = dir / "report.html";
  page.write(html);
  return html;
}

}  // namespace fast::report
