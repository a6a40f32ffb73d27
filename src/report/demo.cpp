#include "report/demo.hpp"

#include <fmt/format.h>

#include "aero/aero_test.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/signals.hpp"
#include "core/units.hpp"
#include "dynamics/report.hpp"
#include "manikin/store.hpp"
#include "report/test_report.hpp"

namespace fast::report {

namespace fs = std::filesystem;
using units::rad_to_deg;

namespace {
constexpr const char* kManikin = "demo-jumper";
constexpr const char* kTest = "demo";
constexpr const char* kFullTest = "demo-full";  // with pitch-rate runs (--full)

nlohmann::json opt_number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json run_demo(const DemoOptions& o) {
  install_stop_handlers();
  fs::create_directories(o.out_dir);
  const fs::path db_file = o.out_dir / "fast.db";

  // 1. The manikin (kept when it exists: a rerun resumes).
  {
    db::Database db = manikin::open_manikin_database(db_file);
    bool have = false;
    for (const auto& row : manikin::list_manikins(db)) have = have || row.name == kManikin;
    if (!have) {
      manikin::ManikinSpec spec;
      spec.name = kManikin;
      spec.body.stature_m = o.stature_m;
      spec.body.mass_kg = o.mass_kg;
      spec.body.sex = manikin::Sex::male;
      spec.pose = o.pose;
      if (!o.equipment.empty()) spec.equipment = {manikin::find_equipment(o.equipment)};
      log::info("demo: manikin '{}': {} m, {} kg, male, pose {}, with {}", kManikin, o.stature_m, o.mass_kg, o.pose,
                o.equipment.empty() ? "no equipment" : o.equipment);
      manikin::save_manikin(db, spec);
    } else {
      log::info("demo: reusing manikin '{}' of {}", kManikin, db_file.string());
    }
  }

  // 2. The aerodynamic test (kept when it exists).
  const char* test_name = o.full ? kFullTest : kTest;
  bool have_test = false;
  for (const auto& t : aero::list_tests(db_file)) have_test = have_test || t.name == test_name;
  if (!have_test) {
    aero::TestSpec spec;
    spec.name = test_name;
    if (o.full) spec.rates = o.rates, spec.rate_alpha = o.rate_alpha;
    spec.manikin = kManikin;
    spec.alpha = o.alpha;
    spec.beta = "0";
    spec.airspeed_m_s = o.airspeed_m_s;
    spec.reynolds = o.reynolds;
    spec.grid = o.grid;
    spec.flow.flow_lengths = o.flow_lengths;
    auto t = aero::create_test(db_file, spec);
    log::info("demo: test '{}': {} runs, about {} cells each", test_name, t.runs.size(), t.geometry.estimated_cells());
  } else {
    log::info("demo: resuming test '{}'", test_name);
  }

  // 3. The CFD runs.
  aero::RunOptions ro;
  ro.jobs = o.jobs;
  ro.threads = o.threads;
  if (!o.solver.empty()) ro.solver.program = o.solver;
  aero::run_test(db_file, test_name, ro);
  if (stop_requested())
    throw RuntimeError("interrupted: every run is complete or resumable; run the same `fast demo` again to continue");

  // 4. Fits, dynamics and the report.
  TestReport rep = write_test_report(db_file, test_name, {.out_dir = o.out_dir / (o.full ? "report-full" : "report")});

  nlohmann::json s;
  s["manikin"] = {{"name", kManikin}, {"stature_m", o.stature_m}, {"mass_kg", o.mass_kg},
                  {"sex", "male"},    {"pose", o.pose},           {"equipment", o.equipment}};
  s["test"] = {{"name", test_name},      {"alpha_deg", o.alpha}, {"beta_deg", 0}, {"airspeed_m_s", o.airspeed_m_s},
               {"reynolds", o.reynolds}, {"grid", o.grid}};
  s["database"] = db_file.string();
  s["aero_model"] = rep.aero_model.string();
  s["report"] = rep.html.string();
  s["notes"] = rep.notes;
  if (rep.resolution) {
    const auto& g = *rep.resolution;
    s["resolution"] = {{"cells_per_body_length", g.cells_per_body_length},
                       {"spacing_m", g.spacing_m},
                       {"body_length_m", g.body_length_m},
                       {"cm_uncertainty", g.cm_uncertainty},
                       {"cm_range", {g.cm_min, g.cm_max}}};
  }
  if (rep.analysis) {
    const auto& a = *rep.analysis;
    s["trim"] = {{"alpha_deg", rad_to_deg(a.trim.alpha_rad)},
                 {"theta_deg", rad_to_deg(a.trim.theta_rad)},
                 {"gamma_deg", rad_to_deg(a.trim.gamma_rad)},
                 {"statically_stable", a.trim.statically_stable}};
    s["terminal_velocity_m_s"] = {{"sea_level", opt_number(rep.terminal.at(0).airspeed_m_s)},
                                  {"3000m", opt_number(rep.terminal.at(1).airspeed_m_s)}};
    s["modes"] = {{"longitudinal", dynamics::modes_json(a.longitudinal)}, {"lateral", dynamics::modes_json(a.lateral)}};
    if (rep.paper_analysis) {  // --full: the rate derivatives from CFD, and the modes without them
      nlohmann::json rates;
      for (std::size_t k = 0; k < dynamics::rate_count; ++k)
        rates[dynamics::rate_nondimensional_keys[k]] = a.model.rates[k].value;
      s["rate_derivatives"] = {
          {"values", rates}, {"rates", o.rates}, {"rate_alpha_deg", o.rate_alpha}, {"source", a.model.rates_source}};
      const auto& pa = *rep.paper_analysis;
      s["modes_paper_damping"] = {{"longitudinal", dynamics::modes_json(pa.longitudinal)},
                                  {"lateral", dynamics::modes_json(pa.lateral)}};
    }
    const double v = rep.terminal.at(0).airspeed_m_s;
    s["plausibility"] = {
        {"published_belly_to_earth_m_s", kPublishedBellyToEarthSpeed_m_s},
        {"deviation_percent", 100.0 * (v - kPublishedBellyToEarthSpeed_m_s) / kPublishedBellyToEarthSpeed_m_s},
        {"source", kPublishedBellyToEarthSource}};
    // the mass-independent drag area at the trim (sea level) against the published one
    const double drag_area_m2 = terminal_drag_area_m2(a.model.mass_kg, rep.terminal.at(0).density_kg_m3, v);
    s["plausibility"]["mass_kg"] = a.model.mass_kg;
    s["plausibility"]["drag_area_m2"] = drag_area_m2;
    s["plausibility"]["published_drag_area_m2"] = kPublishedBellyToEarthDragArea_m2;
    s["plausibility"]["drag_area_deviation_percent"] =
        100.0 * (drag_area_m2 - kPublishedBellyToEarthDragArea_m2) / kPublishedBellyToEarthDragArea_m2;
  } else {
    s["trim"] = nullptr;
    s["modes"] = nullptr;
    if (rep.terminal.size() == 2) {
      // No trim in the tested range: the force balance at the α of smallest |C_m| (not an equilibrium).
      s["terminal_velocity_m_s"] = {{"sea_level", opt_number(rep.terminal[0].airspeed_m_s)},
                                    {"3000m", opt_number(rep.terminal[1].airspeed_m_s)},
                                    {"alpha_deg", rep.terminal[0].alpha_deg},
                                    {"trimmed", false}};
      const double v = rep.terminal[0].airspeed_m_s;
      s["plausibility"] = {
          {"published_belly_to_earth_m_s", kPublishedBellyToEarthSpeed_m_s},
          {"deviation_percent", 100.0 * (v - kPublishedBellyToEarthSpeed_m_s) / kPublishedBellyToEarthSpeed_m_s},
          {"source", kPublishedBellyToEarthSource}};
    } else {
      s["terminal_velocity_m_s"] = {{"sea_level", nullptr}, {"3000m", nullptr}};
    }
  }
  write_file_atomic(o.out_dir / "summary.json", s.dump(2) + "\n");
  return s;
}

std::string format_demo_summary(const nlohmann::json& s) {
  std::string out = "FAST demo\n";
  out += fmt::format("  manikin      {} ({} m, {} kg, {}, pose {}, {})\n", s["manikin"]["name"].get<std::string>(),
                     s["manikin"]["stature_m"].get<double>(), s["manikin"]["mass_kg"].get<double>(),
                     s["manikin"]["sex"].get<std::string>(), s["manikin"]["pose"].get<std::string>(),
                     s["manikin"]["equipment"].get<std::string>());
  out += fmt::format("  CFD test     {}: alpha {} deg, beta 0, {} m/s, Re {:.3g}, grid {}\n",
                     s["test"]["name"].get<std::string>(), s["test"]["alpha_deg"].get<std::string>(),
                     s["test"]["airspeed_m_s"].get<double>(), s["test"]["reynolds"].get<double>(),
                     s["test"]["grid"].get<std::string>());
  if (!s["trim"].is_null()) {
    out += fmt::format("  trim         alpha0 = {:.1f} deg, Theta0 = {:.1f} deg, gamma0 = {:.1f} deg ({})\n",
                       s["trim"]["alpha_deg"].get<double>(), s["trim"]["theta_deg"].get<double>(),
                       s["trim"]["gamma_deg"].get<double>(),
                       s["trim"]["statically_stable"].get<bool>() ? "statically stable" : "statically unstable");
    auto v = [&](const char* k) {
      const auto& x = s["terminal_velocity_m_s"][k];
      return x.is_null() ? std::string("—") : fmt::format("{:.1f} m/s", x.get<double>());
    };
    out +=
        fmt::format("  terminal V   {} at sea level, {} at 3,000 m (published belly-to-earth: {:.1f} m/s, {:+.0f} %)\n",
                    v("sea_level"), v("3000m"), s["plausibility"]["published_belly_to_earth_m_s"].get<double>(),
                    s["plausibility"]["deviation_percent"].get<double>());
    if (s["plausibility"].contains("drag_area_m2"))
      out += fmt::format(
          "  drag area    C_D S = {:.3f} m^2 at the trim for {:.1f} kg (published belly-to-earth: {:.2f} m^2, {:+.0f} "
          "%)\n",
          s["plausibility"]["drag_area_m2"].get<double>(), s["plausibility"]["mass_kg"].get<double>(),
          s["plausibility"]["published_drag_area_m2"].get<double>(),
          s["plausibility"]["drag_area_deviation_percent"].get<double>());
    const bool full = s.contains("rate_derivatives");
    if (full) {
      const auto& r = s["rate_derivatives"]["values"];
      out += fmt::format("  damping      from CFD ({} at alpha {} deg): Cmq = {:.3f}, CXq = {:.3f}, CZq = {:.3f}\n",
                         s["rate_derivatives"]["rates"].get<std::string>(),
                         s["rate_derivatives"]["rate_alpha_deg"].get<std::string>(), r["Cmq"].get<double>(),
                         r["CXq"].get<double>(), r["CZq"].get<double>());
    }
    auto modes = [&](const nlohmann::json& set, const std::string& tag) {
      for (const char* block : {"longitudinal", "lateral"}) {
        for (const auto& m : set[block]["modes"]) {
          std::string ev = fmt::format("{:.4g}", m["eigenvalue"]["re"].get<double>());
          double im = m["eigenvalue"]["im"].get<double>();
          if (im != 0) ev += fmt::format(" ± {:.4g}i", std::abs(im));
          out += fmt::format("  {:<12} {:<28} {} 1/s{}\n", block, m["name"].get<std::string>(), ev, tag);
          block = "";
        }
      }
    };
    modes(s["modes"], full ? " (CFD damping)" : "");
    if (full) modes(s["modes_paper_damping"], " (paper-style: M_q = 0)");
  } else {
    out += "  trim         none found in the tested range (see the report's notes)\n";
    const auto& tv = s["terminal_velocity_m_s"];
    if (tv.contains("alpha_deg"))
      out += fmt::format(
          "  force balance {:.1f} m/s at sea level, {:.1f} m/s at 3,000 m, at alpha = {:.0f} deg (no trim: "
          "published belly-to-earth {:.1f} m/s, {:+.0f} %)\n",
          tv["sea_level"].get<double>(), tv["3000m"].get<double>(), tv["alpha_deg"].get<double>(),
          s["plausibility"]["published_belly_to_earth_m_s"].get<double>(),
          s["plausibility"]["deviation_percent"].get<double>());
  }
  if (s.contains("resolution")) {
    const auto& g = s["resolution"];
    out += fmt::format(
        "  grid         {:.0f} cells per body length (h = {:.3g} m): C_m only to about ±{:.2g}; C_m of the runs "
        "in [{:.3g}, {:.3g}]\n",
        g["cells_per_body_length"].get<double>(), g["spacing_m"].get<double>(), g["cm_uncertainty"].get<double>(),
        g["cm_range"][0].get<double>(), g["cm_range"][1].get<double>());
  }
  for (const auto& n : s["notes"]) out += "  note: " + n.get<std::string>() + "\n";
  out += "  report       " + s["report"].get<std::string>() + "\n";
  return out;
}

}  // namespace fast::report
