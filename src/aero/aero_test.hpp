#pragma once
// The wind-tunnel operator: the few calls a command, the report or the demo needs.
//
//   auto t = create_test(db, spec);                  // matrix, placement, template, case folders, rows
//   auto r = run_test(db, "box-coarse", {.jobs = 2}); // resumable; Ctrl-C leaves runs complete or pending
//   auto res = load_results(db, "box-coarse");        // mean coefficients ± standard errors per run
//   auto fits = fit_test(db, "box-coarse", {});       // polynomials in α, β, stored in the database
//   write_aero_model("aero.toml", fits, {});          // the dynamics module's aero-model file
//
// Files: the test folder is <directory of the database>/aero/<test name>/ unless spec.folder is given:
//   template/bodies/<part>.stl    parts in CFD axes (one rotation per test)
//   template/geometry.json        placement and grid (also in the database)
//   runs/<label>/                 one self-contained case directory per run (case_builder.hpp)

#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "aero/averaging.hpp"
#include "aero/case_builder.hpp"
#include "aero/configuration.hpp"
#include "aero/database.hpp"
#include "aero/fit.hpp"
#include "aero/runner.hpp"
#include "aero/test_matrix.hpp"

namespace fast::aero {

struct TestSpec {
  std::string name;
  std::string manikin;              // a manikin of the workspace, or a configuration file (.toml)
  std::string alpha = "60:120:10";  // deg, list or range (test_matrix.hpp)
  std::string beta = "0";           // deg
  // Rate runs (docs/aero.md "Rate runs"): rate lists (test_matrix.hpp syntax), non-dimensional
  // ("q=-0.05,0.05") and/or in rad/s (converted with the reference length c, span b and V); at the α
  // of rate_alpha (a subset of `alpha`; empty: every α) and the β of the matrix nearest 0.
  std::string rates;        // --rates
  std::string rates_rad_s;  // --rates-rad-s
  std::string rate_alpha;   // --rate-alpha
  double airspeed_m_s = 50;
  std::optional<double> reynolds;        // V c / ν with c the reference length; sets ν
  std::optional<double> viscosity_m2_s;  // kinematic; default 1.5e-5 (air, 15 °C) unless reynolds
  double density_kg_m3 = 1.225;
  std::string grid = "coarse";          // coarse | medium | fine | a number of cells per body length
  std::optional<double> alpha_ref_deg;  // default: middle of the α range
  std::optional<double> beta_ref_deg;   // default: middle of the β range
  PlacementOptions placement;           // cells_per_length is set from `grid`
  FlowRunSettings flow;
  AveragingOptions averaging;
  std::filesystem::path folder;  // default <db dir>/aero/<name>
};

struct AeroTest {
  TestRecord record;
  TestGeometry geometry;
  std::vector<RunRecord> runs;
};

// Create a test for `configuration` (nothing is written when a check fails: an existing name, an
// angle outside the grid's range, a bad option). The folder must not exist yet.
AeroTest create_test(const std::filesystem::path& database, const TestSpec& spec,
                     const AeroConfiguration& configuration);
// The same, loading the configuration named by spec.manikin (load_configuration).
AeroTest create_test(const std::filesystem::path& database, const TestSpec& spec);

AeroTest load_test(const std::filesystem::path& database, const std::string& name);
std::vector<TestRecord> list_tests(const std::filesystem::path& database);
// Delete the test's rows and (when remove_files) its folder. InputError when there is no such test.
void delete_test(const std::filesystem::path& database, const std::string& name, bool remove_files = true);

struct RunOptions {
  int jobs = 1;                  // concurrent runs (local executor)
  int threads = 1;               // solver threads per run
  bool rerun_failed = false;     // failed runs are skipped unless asked
  SolverCommand solver;          // the flow solver
  Executor* executor = nullptr;  // another back end (then jobs and solver are unused)
  bool adopt_only = false;       // start nothing: only pick up the batch jobs of earlier runners
  RunnerOptions runner;
};

struct TestRunReport {
  RunnerSummary summary;
  int skipped_done = 0;          // complete runs not run again
  int skipped_failed = 0;        // failed runs left alone (rerun_failed = false)
  int rebuilt = 0;               // run folders that were missing and were rebuilt from the template
  int missing_done_folders = 0;  // complete runs whose folder was deleted (results kept)
};

// The lock file of the runner of the test in `test_folder` (<folder>/runner.lock).
std::filesystem::path runner_lock_file(const std::filesystem::path& test_folder);

// Run every pending (and, on request, failed) run of a test; resumable. One runner per test at a
// time: while a runner holds the test's lock (runner_lock_file(), flock(2), released by the kernel
// when that runner dies, kill -9 included) another run_test() of the test is a RuntimeError naming
// the holder's PID, before anything is changed.
// A complete run whose stored averages are unreliable (the coefficients had not settled) is warned
// about again on every call, from its stored result.
TestRunReport run_test(const std::filesystem::path& database, const std::string& name, const RunOptions& options = {});

// The warning for a run whose coefficients had not settled (its averages are unreliable), one line.
std::string unsettled_warning(const std::string& label);

// (Re)import the results of every complete run whose folder still exists; returns how many rows
// changed (0 when nothing changed since the last import).
int import_results(const std::filesystem::path& database, const std::string& name,
                   const std::optional<AveragingOptions>& averaging = std::nullopt);

struct TestResults {
  TestRecord test;
  TestGeometry geometry;
  std::vector<RunRecord> runs;
  std::map<std::int64_t, ResultRecord> results;  // by run id (complete runs only)
  // Samples of one coefficient (name from coefficient_names()) for fitting.
  std::vector<FitSample> samples(const std::string& coefficient) const;
};
TestResults load_results(const std::filesystem::path& database, const std::string& name);

struct FitSettings {
  int order = 2;
  bool symmetry = true;                    // even/odd in β per coefficient (default_symmetry)
  bool weighted = false;                   // weights 1/σ² from the runs' standard errors
  std::optional<double> alpha_center_deg;  // default: the test's reference α
};

// One rate derivative of the dynamics' [rates] table (its non-dimensional key: CXq, CZq, Cmq, CYp,
// CYr, Clp, Clr, Cnp, Cnr): ∂C/∂r̂ in body axes about the cg, r̂ = p b/2V, q c/2V or r b/2V, at each α
// of the test's rate runs (β = rate_beta_deg), per fit_rate_slope (fit.hpp).
struct RateDerivativeFit {
  std::string key;          // "Cmq"
  std::string coefficient;  // "Cm"
  int axis = 1;             // 0 p, 1 q, 2 r
  std::vector<double> alpha_deg;
  std::vector<RateSlope> at_alpha;
  // Linear in α between the α of the rate runs, held beyond them; the SE the same way (independent
  // errors: √((1−w)²σ₁² + w²σ₂²)). NaN when there is no α.
  RateSlope at(double alpha_deg) const;
};

struct FitSet {
  TestRecord test;
  std::vector<PolynomialFit> fits;  // CX, CY, CZ, Cl, Cm, Cn, CL, CD, CYw
  double alpha_center_deg = 0;
  ReferenceGeometry reference;
  double mass_kg = 0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();
  double alpha_min_deg = 0, alpha_max_deg = 0, beta_min_deg = 0, beta_max_deg = 0;  // of the fitted runs
  std::vector<RateDerivativeFit> rates;  // empty: the test has no complete rate runs
  double rate_beta_deg = 0;
  const PolynomialFit* find(const std::string& coefficient) const;
  const RateDerivativeFit* find_rate(const std::string& key) const;
  // The statically stable C_m(α, 0) = 0 of the fitted C_m in the fitted α range nearest alpha_center
  // (any root when none is stable); nullopt when C_m has no root there.
  std::optional<double> trim_alpha_deg() const;
};

// The rate derivatives of a test's complete rate runs (with the static runs at the same α, β); empty
// when there are none. Needs at least two distinct rates (0 included) per α and axis.
std::vector<RateDerivativeFit> fit_rate_derivatives(const TestResults& results);
// Fit every coefficient of a test's complete runs and store the fits. InputError when no run is done.
FitSet fit_test(const std::filesystem::path& database, const std::string& name, const FitSettings& settings = {});

struct ModelExportOptions {
  std::optional<double> altitude_m;     // [condition] altitude_m (default 0 when no density is given)
  std::optional<double> density_kg_m3;  // [condition] density_kg_m3 instead
  double gravity_m_s2 = 9.80665;
};
// The dynamics aero-model TOML ([reference], [mass], [condition], [coefficients], [rates]). [rates]
// holds the CFD rate derivatives at the trim α of the fit (FitSet::trim_alpha_deg, else alpha_center)
// with its convention stated (axes, reference_point, alpha_deg, source) and every α's values and
// standard errors in comments; without rate runs it is empty (all zero).
std::string aero_model_toml(const FitSet& fits, const ModelExportOptions& options = {});
void write_aero_model(const std::filesystem::path& file, const FitSet& fits, const ModelExportOptions& options = {});

// Everything `fast aero test show --json` prints: test, geometry, runs with status and results, fits.
nlohmann::json test_json(const std::filesystem::path& database, const std::string& name);

}  // namespace fast::aero
