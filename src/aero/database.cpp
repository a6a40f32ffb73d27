#include "aero/database.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <nlohmann/json.hpp>

#include "aero/coefficients.hpp"
#include "core/error.hpp"

namespace fast::aero {

namespace {

const std::vector<std::string>& migrations() {
  static const std::vector<std::string> m{// version 1
                                          R"sql(
CREATE TABLE aero_tests(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  manikin TEXT NOT NULL,
  configuration TEXT NOT NULL,
  grid TEXT NOT NULL,
  settings TEXT NOT NULL,
  alpha_deg TEXT NOT NULL,
  beta_deg TEXT NOT NULL,
  airspeed_m_s REAL NOT NULL,
  density_kg_m3 REAL NOT NULL,
  viscosity_m2_s REAL NOT NULL,
  reynolds REAL NOT NULL,
  alpha_ref_deg REAL NOT NULL,
  beta_ref_deg REAL NOT NULL,
  folder TEXT NOT NULL,
  created_at TEXT NOT NULL);
CREATE TABLE aero_runs(
  id INTEGER PRIMARY KEY,
  test_id INTEGER NOT NULL REFERENCES aero_tests(id) ON DELETE CASCADE,
  label TEXT NOT NULL,
  alpha_deg REAL NOT NULL,
  beta_deg REAL NOT NULL,
  inflow_m_s TEXT NOT NULL,
  case_dir TEXT NOT NULL,
  status TEXT NOT NULL CHECK(status IN ('pending', 'running', 'done', 'failed')),
  reason TEXT NOT NULL DEFAULT '',
  attempts INTEGER NOT NULL DEFAULT 0,
  solver_version TEXT NOT NULL DEFAULT '',
  started_at TEXT NOT NULL DEFAULT '',
  finished_at TEXT NOT NULL DEFAULT '',
  wall_s REAL NOT NULL DEFAULT 0,
  UNIQUE(test_id, label));
CREATE TABLE aero_results(
  run_id INTEGER PRIMARY KEY REFERENCES aero_runs(id) ON DELETE CASCADE,
  CX REAL, CX_se REAL, CY REAL, CY_se REAL, CZ REAL, CZ_se REAL,
  Cl REAL, Cl_se REAL, Cm REAL, Cm_se REAL, Cn REAL, Cn_se REAL,
  wind_CL REAL, wind_CL_se REAL, wind_CD REAL, wind_CD_se REAL, wind_CY REAL, wind_CY_se REAL,
  window_start_s REAL NOT NULL,
  window_end_s REAL NOT NULL,
  window_automatic INTEGER NOT NULL,
  window_reliable INTEGER NOT NULL,
  samples INTEGER NOT NULL,
  dominant_frequency_hz REAL,
  digest TEXT NOT NULL,
  imported_at TEXT NOT NULL);
CREATE TABLE aero_fits(
  test_id INTEGER NOT NULL REFERENCES aero_tests(id) ON DELETE CASCADE,
  coefficient TEXT NOT NULL,
  fit_order INTEGER NOT NULL,
  symmetry TEXT NOT NULL,
  weighted INTEGER NOT NULL,
  alpha_center_deg REAL NOT NULL,
  terms TEXT NOT NULL,
  r_squared REAL, rmse REAL, loo_rmse REAL,
  samples INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  PRIMARY KEY(test_id, coefficient));
)sql",
                                          // version 2: the batch job of a run's latest attempt
                                          R"sql(
ALTER TABLE aero_runs ADD COLUMN job TEXT NOT NULL DEFAULT '';
)sql",
                                          // version 3: rate runs (non-dimensional body rates; 0 = static)
                                          R"sql(
ALTER TABLE aero_runs ADD COLUMN p_hat REAL NOT NULL DEFAULT 0;
ALTER TABLE aero_runs ADD COLUMN q_hat REAL NOT NULL DEFAULT 0;
ALTER TABLE aero_runs ADD COLUMN r_hat REAL NOT NULL DEFAULT 0;
)sql"};
  return m;
}

std::string to_json(const std::vector<double>& v) {
  return nlohmann::json(v).dump();
}
std::vector<double> vector_from_json(const std::string& s) {
  return nlohmann::json::parse(s).get<std::vector<double>>();
}

// NaN is stored as NULL and read back as NaN.
void bind_real(db::Statement& st, int i, double v) {
  if (std::isfinite(v))
    st.bind(i, v);
  else
    st.bind_null(i);
}
double column_real(const db::Statement& st, int c) {
  return st.is_null(c) ? std::numeric_limits<double>::quiet_NaN() : st.column_double(c);
}

constexpr const char* test_columns =
    "id, name, manikin, configuration, grid, settings, alpha_deg, beta_deg, airspeed_m_s, density_kg_m3, "
    "viscosity_m2_s, reynolds, alpha_ref_deg, beta_ref_deg, folder, created_at";

TestRecord read_test(const db::Statement& st) {
  TestRecord t;
  t.id = st.column_int(0);
  t.name = st.column_text(1);
  t.manikin = st.column_text(2);
  t.configuration_json = st.column_text(3);
  t.grid_json = st.column_text(4);
  t.settings_json = st.column_text(5);
  t.alpha_deg = vector_from_json(st.column_text(6));
  t.beta_deg = vector_from_json(st.column_text(7));
  t.airspeed_m_s = st.column_double(8);
  t.density_kg_m3 = st.column_double(9);
  t.viscosity_m2_s = st.column_double(10);
  t.reynolds = st.column_double(11);
  t.alpha_ref_deg = st.column_double(12);
  t.beta_ref_deg = st.column_double(13);
  t.folder = st.column_text(14);
  t.created_at = st.column_text(15);
  return t;
}

constexpr const char* run_columns =
    "id, test_id, label, alpha_deg, beta_deg, inflow_m_s, case_dir, status, reason, attempts, solver_version, "
    "started_at, finished_at, wall_s, job, p_hat, q_hat, r_hat";

RunRecord read_run(const db::Statement& st) {
  RunRecord r;
  r.id = st.column_int(0);
  r.test_id = st.column_int(1);
  r.label = st.column_text(2);
  r.alpha_deg = st.column_double(3);
  r.beta_deg = st.column_double(4);
  auto v = vector_from_json(st.column_text(5));
  for (std::size_t k = 0; k < 3 && k < v.size(); ++k) r.inflow_m_s[k] = v[k];
  r.case_dir = st.column_text(6);
  r.status = run_status_from_string(st.column_text(7));
  r.reason = st.column_text(8);
  r.attempts = static_cast<int>(st.column_int(9));
  r.solver_version = st.column_text(10);
  r.started_at = st.column_text(11);
  r.finished_at = st.column_text(12);
  r.wall_s = st.column_double(13);
  r.job = st.column_text(14);
  for (int k = 0; k < 3; ++k) r.rate_hat[static_cast<std::size_t>(k)] = st.column_double(15 + k);
  return r;
}

// The columns of aero_results read into a ResultRecord, each with `prefix` ("r." in joins).
std::string result_columns(const std::string& prefix = "") {
  std::string s = prefix + "run_id";
  // SQL names are case-insensitive (Cl = CL): the wind-axis columns carry a prefix.
  for (const char* n : {"CX", "CY", "CZ", "Cl", "Cm", "Cn", "wind_CL", "wind_CD", "wind_CY"})
    s += fmt::format(", {1}{0}, {1}{0}_se", n, prefix);
  for (const char* c : {"window_start_s", "window_end_s", "window_automatic", "window_reliable", "samples",
                        "dominant_frequency_hz", "digest"})
    s += fmt::format(", {}{}", prefix, c);
  return s;
}

ResultRecord read_result(const db::Statement& st) {
  ResultRecord r;
  r.run_id = st.column_int(0);
  int c = 1;
  for (std::size_t k = 0; k < 9; ++k) {
    r.mean[k] = column_real(st, c++);
    r.standard_error[k] = column_real(st, c++);
  }
  r.window_start_s = st.column_double(c++);
  r.window_end_s = st.column_double(c++);
  r.window_automatic = st.column_int(c++) != 0;
  r.window_reliable = st.column_int(c++) != 0;
  r.samples = st.column_int(c++);
  r.dominant_frequency_hz = column_real(st, c++);
  r.digest = st.column_text(c++);
  return r;
}

}  // namespace

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::pending:
      return "pending";
    case RunStatus::running:
      return "running";
    case RunStatus::done:
      return "done";
    case RunStatus::failed:
      return "failed";
  }
  return "pending";
}

RunStatus run_status_from_string(const std::string& s) {
  if (s == "running") return RunStatus::running;
  if (s == "done") return RunStatus::done;
  if (s == "failed") return RunStatus::failed;
  if (s == "pending") return RunStatus::pending;
  throw InputError(ErrorContext{.key = "aero_runs.status", .value = s, .expected = "pending, running, done or failed"});
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

RunDatabase RunDatabase::open(const std::filesystem::path& file, int busy_timeout_ms) {
  return RunDatabase(db::Database::open(file, db::Database::Mode::read_write_create, busy_timeout_ms));
}

RunDatabase::RunDatabase(db::Database d) : db_(std::move(d)) {
  db_.migrate("aero", migrations());
}

TestRecord RunDatabase::create_test(TestRecord t, std::vector<RunRecord> runs) {
  db_.transaction([&] {
    if (find_test(t.name))
      throw InputError(
          ErrorContext{.file = db_.path(),
                       .key = "test",
                       .value = t.name,
                       .expected = "a new test name (delete the old test first: fast aero test delete NAME)"});
    if (t.created_at.empty()) t.created_at = utc_now();
    auto st =
        db_.prepare(fmt::format("INSERT INTO aero_tests({}) VALUES (NULL, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
                                "?11, ?12, ?13, ?14, ?15)",
                                test_columns));
    st.bind(1, t.name).bind(2, t.manikin).bind(3, t.configuration_json).bind(4, t.grid_json).bind(5, t.settings_json);
    st.bind(6, to_json(t.alpha_deg)).bind(7, to_json(t.beta_deg)).bind(8, t.airspeed_m_s).bind(9, t.density_kg_m3);
    st.bind(10, t.viscosity_m2_s).bind(11, t.reynolds).bind(12, t.alpha_ref_deg).bind(13, t.beta_ref_deg);
    st.bind(14, t.folder).bind(15, t.created_at);
    st.run();
    t.id = db_.last_insert_rowid();
    auto ins = db_.prepare(
        "INSERT INTO aero_runs(test_id, label, alpha_deg, beta_deg, inflow_m_s, case_dir, status, p_hat, q_hat, "
        "r_hat) VALUES (?1, ?2, ?3, ?4, ?5, ?6, 'pending', ?7, ?8, ?9)");
    for (auto& r : runs) {
      ins.bind(1, t.id).bind(2, r.label).bind(3, r.alpha_deg).bind(4, r.beta_deg);
      ins.bind(5, nlohmann::json(r.inflow_m_s).dump()).bind(6, r.case_dir);
      ins.bind(7, r.rate_hat[0]).bind(8, r.rate_hat[1]).bind(9, r.rate_hat[2]);
      ins.run();
    }
  });
  return t;
}

std::optional<TestRecord> RunDatabase::find_test(const std::string& name) {
  auto st = db_.prepare(fmt::format("SELECT {} FROM aero_tests WHERE name = ?1", test_columns));
  st.bind(1, name);
  if (!st.step()) return std::nullopt;
  return read_test(st);
}

TestRecord RunDatabase::test(const std::string& name) {
  if (auto t = find_test(name)) return *t;
  std::string known;
  for (const auto& t : tests()) known += (known.empty() ? "" : ", ") + t.name;
  throw InputError(ErrorContext{
      .file = db_.path(),
      .key = "test",
      .value = name,
      .expected = known.empty() ? "an existing test (there are none yet: fast aero test create)" : "one of: " + known,
      .detail = "no such aero test"});
}

std::vector<TestRecord> RunDatabase::tests() {
  std::vector<TestRecord> out;
  auto st = db_.prepare(fmt::format("SELECT {} FROM aero_tests ORDER BY name", test_columns));
  while (st.step()) out.push_back(read_test(st));
  return out;
}

bool RunDatabase::delete_test(const std::string& name) {
  bool found = false;
  db_.transaction([&] {
    auto st = db_.prepare("DELETE FROM aero_tests WHERE name = ?1");
    st.bind(1, name);
    st.run();
    found = db_.changes() > 0;
  });
  return found;
}

std::vector<RunRecord> RunDatabase::runs(std::int64_t test_id) {
  std::vector<RunRecord> out;
  auto st = db_.prepare(fmt::format(
      "SELECT {} FROM aero_runs WHERE test_id = ?1 ORDER BY beta_deg, alpha_deg, p_hat, q_hat, r_hat", run_columns));
  st.bind(1, test_id);
  while (st.step()) out.push_back(read_run(st));
  return out;
}

RunRecord RunDatabase::run(std::int64_t run_id) {
  auto st = db_.prepare(fmt::format("SELECT {} FROM aero_runs WHERE id = ?1", run_columns));
  st.bind(1, run_id);
  if (!st.step())
    throw RuntimeError(ErrorContext{.file = db_.path(), .detail = fmt::format("no run with id {}", run_id)});
  return read_run(st);
}

void RunDatabase::mark_running(std::int64_t id, const std::string& solver_version) {
  db_.transaction([&] {
    auto st = db_.prepare(
        "UPDATE aero_runs SET status = 'running', attempts = attempts + 1, solver_version = ?2, "
        "started_at = ?3, finished_at = '', reason = '', job = '' WHERE id = ?1");
    st.bind(1, id).bind(2, solver_version).bind(3, utc_now());
    st.run();
  });
}

void RunDatabase::mark_done(std::int64_t id, double wall_s, const std::string& solver_version) {
  db_.transaction([&] {
    auto st = db_.prepare(
        "UPDATE aero_runs SET status = 'done', reason = '', finished_at = ?2, wall_s = ?3, "
        "solver_version = CASE WHEN ?4 = '' THEN solver_version ELSE ?4 END WHERE id = ?1");
    st.bind(1, id).bind(2, utc_now()).bind(3, wall_s).bind(4, solver_version);
    st.run();
  });
}

void RunDatabase::mark_failed(std::int64_t id, const std::string& reason, double wall_s) {
  db_.transaction([&] {
    auto st =
        db_.prepare("UPDATE aero_runs SET status = 'failed', reason = ?2, finished_at = ?3, wall_s = ?4 WHERE id = ?1");
    st.bind(1, id).bind(2, reason).bind(3, utc_now()).bind(4, wall_s);
    st.run();
  });
}

void RunDatabase::mark_pending(std::int64_t id, const std::string& reason) {
  db_.transaction([&] {
    auto st = db_.prepare("UPDATE aero_runs SET status = 'pending', reason = ?2 WHERE id = ?1");
    st.bind(1, id).bind(2, reason);
    st.run();
  });
}

void RunDatabase::set_job(std::int64_t id, const std::string& job) {
  db_.transaction([&] {
    auto st = db_.prepare("UPDATE aero_runs SET job = ?2 WHERE id = ?1");
    st.bind(1, id).bind(2, job);
    st.run();
  });
}

bool RunDatabase::import_result(const ResultRecord& r) {
  bool changed = false;
  db_.transaction([&] {
    if (auto old = result(r.run_id); old && old->digest == r.digest) return;
    std::string placeholders = "?1";
    for (int k = 2; k <= 27; ++k) placeholders += fmt::format(", ?{}", k);
    auto st = db_.prepare(fmt::format("INSERT OR REPLACE INTO aero_results({}, imported_at) VALUES ({})",
                                      result_columns(), placeholders));
    int c = 1;
    st.bind(c++, r.run_id);
    for (std::size_t k = 0; k < 9; ++k) {
      bind_real(st, c++, r.mean[k]);
      bind_real(st, c++, r.standard_error[k]);
    }
    st.bind(20, r.window_start_s);
    st.bind(21, r.window_end_s);
    st.bind(22, r.window_automatic ? 1 : 0);
    st.bind(23, r.window_reliable ? 1 : 0);
    st.bind(24, r.samples);
    bind_real(st, 25, r.dominant_frequency_hz);
    st.bind(26, r.digest);
    st.bind(27, utc_now());
    st.run();
    changed = true;
  });
  return changed;
}

std::optional<ResultRecord> RunDatabase::result(std::int64_t run_id) {
  auto st = db_.prepare(fmt::format("SELECT {} FROM aero_results WHERE run_id = ?1", result_columns()));
  st.bind(1, run_id);
  if (!st.step()) return std::nullopt;
  return read_result(st);
}

std::vector<ResultRecord> RunDatabase::results(std::int64_t test_id) {
  std::vector<ResultRecord> out;
  auto st =
      db_.prepare(fmt::format("SELECT {} FROM aero_results r JOIN aero_runs u ON u.id = r.run_id "
                              "WHERE u.test_id = ?1 ORDER BY u.beta_deg, u.alpha_deg, u.p_hat, u.q_hat, u.r_hat",
                              result_columns("r.")));
  st.bind(1, test_id);
  while (st.step()) out.push_back(read_result(st));
  return out;
}

void RunDatabase::save_fits(std::int64_t test_id, const std::vector<FitRecord>& fits) {
  db_.transaction([&] {
    auto del = db_.prepare("DELETE FROM aero_fits WHERE test_id = ?1");
    del.bind(1, test_id);
    del.run();
    auto st = db_.prepare(
        "INSERT INTO aero_fits(test_id, coefficient, fit_order, symmetry, weighted, alpha_center_deg, terms, "
        "r_squared, rmse, loo_rmse, samples, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)");
    for (const auto& f : fits) {
      st.bind(1, test_id).bind(2, f.coefficient).bind(3, f.order).bind(4, f.symmetry).bind(5, f.weighted ? 1 : 0);
      st.bind(6, f.alpha_center_deg).bind(7, f.terms_json);
      bind_real(st, 8, f.r_squared);
      bind_real(st, 9, f.rmse);
      bind_real(st, 10, f.loo_rmse);
      st.bind(11, f.samples).bind(12, utc_now());
      st.run();
    }
  });
}

std::vector<FitRecord> RunDatabase::fits(std::int64_t test_id) {
  std::vector<FitRecord> out;
  auto st = db_.prepare(
      "SELECT coefficient, fit_order, symmetry, weighted, alpha_center_deg, terms, r_squared, rmse, loo_rmse, "
      "samples FROM aero_fits WHERE test_id = ?1 ORDER BY rowid");
  st.bind(1, test_id);
  while (st.step()) {
    FitRecord f;
    f.coefficient = st.column_text(0);
    f.order = static_cast<int>(st.column_int(1));
    f.symmetry = st.column_text(2);
    f.weighted = st.column_int(3) != 0;
    f.alpha_center_deg = st.column_double(4);
    f.terms_json = st.column_text(5);
    f.r_squared = column_real(st, 6);
    f.rmse = column_real(st, 7);
    f.loo_rmse = column_real(st, 8);
    f.samples = st.column_int(9);
    out.push_back(f);
  }
  return out;
}

}  // namespace fast::aero
