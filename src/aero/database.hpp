#pragma once
// The aero tables of the workspace database (the same SQLite file as the manikins), through the
// team's wrapper core/database.hpp. Schema module "aero" (versioned migrations, WAL, transactions):
//
//   aero_tests    one row per test: name (unique), manikin, configuration snapshot (JSON: mass
//                 properties, reference geometry, parts), grid (JSON), α and β lists (JSON, deg),
//                 airspeed, density, kinematic viscosity, Reynolds number, reference angles (deg),
//                 settings (JSON: flow run settings, averaging), the test folder, created_at.
//   aero_runs     one row per (test, α, β, rates): label, case folder, inflow vector (JSON, m/s, CFD axes),
//                 non-dimensional body rates p_hat, q_hat, r_hat (p b/2V, q c/2V, r b/2V; all 0 for a
//                 static run; schema v3, older databases migrate with 0),
//                 status pending|running|done|failed, reason of the last failure or interruption,
//                 attempts, solver version, started_at, finished_at, wall_s.
//   aero_results  one row per run: mean and standard error (column NAME_se) of CX, CY, CZ, Cl, Cm, Cn
//                 and wind_CL, wind_CD, wind_CY (SQL names ignore case, so Cl and CL need different names); averaging
//                 window (start, end, automatic, reliable), samples, dominant frequency (Hz) of the drag coefficient
//                 C_D; a digest of the inputs (forces file + averaging options), so that an identical import changes
//                 nothing.
//   aero_fits     one row per (test, coefficient): order, symmetry, weighted, α centre, terms (JSON
//                 [[i, j, c, se], …]), R², RMSE, LOO RMSE, samples.
// Deleting a test deletes its runs, results and fits (foreign keys, ON DELETE CASCADE).
// A database held by another writer beyond the busy timeout is a RuntimeError "database is locked by
// another process …"; the transaction is rolled back and nothing is lost.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/database.hpp"

namespace fast::aero {

enum class RunStatus { pending, running, done, failed };
const char* to_string(RunStatus s);
RunStatus run_status_from_string(const std::string& s);

struct TestRecord {
  std::int64_t id = 0;
  std::string name;
  std::string manikin;
  std::string configuration_json;  // snapshot of the configuration the test was made for
  std::string grid_json;           // grid and placement
  std::string settings_json;       // flow run settings and averaging options
  std::vector<double> alpha_deg;
  std::vector<double> beta_deg;
  double airspeed_m_s = 0;
  double density_kg_m3 = 0;
  double viscosity_m2_s = 0;  // kinematic
  double reynolds = 0;        // V c / ν, c the reference length
  double alpha_ref_deg = 0;
  double beta_ref_deg = 0;
  std::string folder;      // the test folder (case template and run folders)
  std::string created_at;  // ISO 8601 UTC
};

struct RunRecord {
  std::int64_t id = 0;
  std::int64_t test_id = 0;
  std::string label;
  double alpha_deg = 0;
  double beta_deg = 0;
  std::array<double, 3> inflow_m_s{};  // free stream, CFD axes
  std::string case_dir;
  RunStatus status = RunStatus::pending;
  std::string reason;
  int attempts = 0;
  std::string solver_version;
  std::string started_at, finished_at;
  double wall_s = 0;
  std::string job;                   // the back end's handle of the latest attempt ("slurm:123"), empty for local runs
  std::array<double, 3> rate_hat{};  // p̂, q̂, r̂ (non-dimensional body rates); all 0: a static run
  bool is_rate_run() const { return rate_hat[0] != 0 || rate_hat[1] != 0 || rate_hat[2] != 0; }
};

// Mean coefficients of one run with their standard errors, in the order of coefficient_names().
struct ResultRecord {
  std::int64_t run_id = 0;
  std::array<double, 9> mean{};
  std::array<double, 9> standard_error{};
  double window_start_s = 0, window_end_s = 0;
  bool window_automatic = true;
  bool window_reliable = true;
  std::int64_t samples = 0;
  double dominant_frequency_hz = 0;  // NaN stored as NULL
  std::string digest;                // of the imported inputs
};

struct FitRecord {
  std::string coefficient;
  int order = 2;
  std::string symmetry;
  bool weighted = false;
  double alpha_center_deg = 0;
  std::string terms_json;                        // [[i, j, c, se], ...]
  double r_squared = 0, rmse = 0, loo_rmse = 0;  // NaN stored as NULL
  std::int64_t samples = 0;
};

class RunDatabase {
 public:
  // Open (creating when needed) and migrate the aero schema.
  static RunDatabase open(const std::filesystem::path& file, int busy_timeout_ms = 10000);
  explicit RunDatabase(db::Database db);

  db::Database& raw() { return db_; }
  const std::string& path() const { return db_.path(); }

  // Insert a test and its runs (status pending) in one transaction; InputError when the name exists.
  TestRecord create_test(TestRecord test, std::vector<RunRecord> runs);
  std::optional<TestRecord> find_test(const std::string& name);
  // InputError listing the known tests when absent.
  TestRecord test(const std::string& name);
  std::vector<TestRecord> tests();
  // Delete a test with its runs, results and fits. False when there was no such test.
  bool delete_test(const std::string& name);

  std::vector<RunRecord> runs(std::int64_t test_id);
  RunRecord run(std::int64_t run_id);
  // Status changes (each its own transaction).
  void mark_running(std::int64_t run_id, const std::string& solver_version);
  // `solver_version` replaces the recorded one when not empty.
  void mark_done(std::int64_t run_id, double wall_s, const std::string& solver_version = {});
  void mark_failed(std::int64_t run_id, const std::string& reason, double wall_s);
  // Back to pending (interrupted or to be rerun), with the reason kept for `test show`.
  void mark_pending(std::int64_t run_id, const std::string& reason);
  // The batch job running the run's latest attempt (Executor::handle()).
  void set_job(std::int64_t run_id, const std::string& job);

  // Store a run's result. Returns false, changing nothing, when the stored result has the same
  // digest (an identical import); otherwise inserts or replaces it and returns true.
  bool import_result(const ResultRecord& r);
  std::optional<ResultRecord> result(std::int64_t run_id);
  std::vector<ResultRecord> results(std::int64_t test_id);

  // Replace all fits of a test.
  void save_fits(std::int64_t test_id, const std::vector<FitRecord>& fits);
  std::vector<FitRecord> fits(std::int64_t test_id);

 private:
  db::Database db_;
};

// Current time as ISO 8601 UTC, "2026-01-31T12:00:00Z".
std::string utc_now();

}  // namespace fast::aero
