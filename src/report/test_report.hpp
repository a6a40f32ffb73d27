#pragma once
// The report of an aerodynamic test — the last stage of the FAST chain — and the comparison of
// several tests, as self-contained HTML pages with pictures:
//
//   configuration (manikin, mass properties, reference geometry, flow conditions, grid)
//   a picture of the equipped manikin (three views, body axes)
//   coefficients against α: CFD means with ±1 standard-error bars, and the fitted polynomials
//   fit statistics; the exported aero model (`aero.toml`, read back by the dynamics module)
//   trim (every C_m = 0 root), terminal velocity at sea level and 3,000 m, modes, a root locus in M_q;
//   with rate runs: their rate derivatives, and the modes with them next to the modes with the
//   paper-style estimate (X_q = Z_q = 0, M_q = 0, what a static test exports)
//   force and moment histories of every run
//
//   auto r = fast::report::write_test_report("fast.db", "box", {.out_dir = "box-report"});
//   fast::report::write_comparison_report("fast.db", {"slick", "container", "container-pdb"}, {...});
//
// A test without a trim, or with runs still pending, still gets its report: the missing parts say why.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "aero/aero_test.hpp"
#include "core/units.hpp"
#include "dynamics/analysis.hpp"

namespace fast::report {

struct ReportOptions {
  std::filesystem::path out_dir;  // report.html, aero.toml, pictures, CSV
  int fit_order = 2;              // polynomial order of the fits
  std::string locus_parameter = "Mq_per_s";
  double locus_from = 0.0, locus_to = -1.0;  // in the parameter's unit (1/s for Mq_per_s)
  int locus_steps = 61;
};

// Terminal (trim) speed of the fitted model at one altitude.
struct TerminalVelocity {
  double altitude_m = 0;
  double density_kg_m3 = 0;
  double airspeed_m_s = 0;
  double alpha_deg = 0;  // where the aerodynamic force balances the weight
  bool trimmed = true;   // false: no C_m = 0 in the tested range; taken at the α of smallest |C_m|
};

// How finely the test grid resolves the body, and what that means for the pitching moment: the
// stair-step surface places the body (and so its centre of pressure) only to about ±h/2, i.e.
// C_m to about ±C_N (h/2) / c, with C_N the largest in-plane resultant force coefficient of the runs.
struct GridResolution {
  double cells_per_body_length = 0;  // D / h
  double spacing_m = 0;              // h near the body
  double body_length_m = 0;          // D, longest dimension of the placed configuration
  double cm_uncertainty = 0;         // C_N (h/2) / c
  double cm_min = 0, cm_max = 0;     // of the complete runs
};

struct TestReport {
  std::filesystem::path html;                          // the page
  std::filesystem::path aero_model;                    // exported aero model (empty when no run was complete)
  std::optional<dynamics::DynamicsAnalysis> analysis;  // at sea level (none without a trim)
  // The same trim with the paper-style rate derivatives (X_q = Z_q = 0, M_q = 0, no lateral ones)
  // instead of the CFD ones; only for a test with rate runs, whose modes are then shown side by side.
  std::optional<dynamics::DynamicsAnalysis> paper_analysis;
  std::vector<TerminalVelocity> terminal;    // sea level and 3,000 m (when a trim exists)
  std::vector<std::string> notes;            // caveats written in the report (no trim, pending runs, ...)
  std::optional<GridResolution> resolution;  // when runs are complete
};

// Published belly-to-earth fall rate at low altitude (≈ 120 mph; docs/references.md) used for the
// plausibility remark of the report, m/s.
inline constexpr double kPublishedBellyToEarthSpeed_m_s = 54.5;
// Drag area C_D S = 2 m g / (rho V^2) of the same fall: about 0.44 m^2 (80 kg, sea level; docs/references.md).
inline constexpr double kPublishedBellyToEarthDragArea_m2 = 0.44;
// Where the two values above come from, as summary.json and the report cite it (a path in the project).
inline constexpr const char* kPublishedBellyToEarthSource =
    "widely reported belly-to-earth fall rate (~120 mph), docs/references.md";

// Drag area C_D S = 2 m g / (ρ V²) of a fall at terminal speed V (m²): unlike the speed, it does
// not depend on the mass.
inline double terminal_drag_area_m2(double mass_kg, double density_kg_m3, double speed_m_s) {
  return 2.0 * mass_kg * units::standard_gravity_m_s2 / (density_kg_m3 * speed_m_s * speed_m_s);
}

TestReport write_test_report(const std::filesystem::path& database, const std::string& test,
                             const ReportOptions& options);

// Several tests side by side: coefficient curves and force/moment histories on shared axes (as the
// paper's Figure 4 compares configurations). Returns the page written.
std::filesystem::path write_comparison_report(const std::filesystem::path& database,
                                              const std::vector<std::string>& tests, const ReportOptions& options);

// The picture of a test's configuration (its parts, in body axes: front, side and top views) as SVG.
std::string configuration_picture(const aero::AeroConfiguration& configuration);

}  // namespace fast::report
