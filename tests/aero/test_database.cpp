// The aero tables: create/list/delete, status changes, idempotent import, a locked database.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>

#include "aero/database.hpp"
#include "core/error.hpp"
#include "shapes.hpp"

using namespace fast::aero;

namespace {
TestRecord sample_test(const std::string& name) {
  TestRecord t;
  t.name = name;
  t.manikin = "m";
  t.configuration_json = "{}";
  t.grid_json = "{}";
  t.settings_json = "{}";
  t.alpha_deg = {80, 90};
  t.beta_deg = {0};
  t.airspeed_m_s = 50;
  t.density_kg_m3 = 1.2;
  t.viscosity_m2_s = 1.5e-5;
  t.reynolds = 6e6;
  t.alpha_ref_deg = 85;
  t.folder = "/tmp/x";
  return t;
}
std::vector<RunRecord> sample_runs() {
  RunRecord a, b;
  a.label = "a";
  a.alpha_deg = 80;
  a.inflow_m_s = {49, 8, 0};
  a.case_dir = "runs/a";
  b.label = "b";
  b.alpha_deg = 90;
  b.case_dir = "runs/b";
  return {a, b};
}
// All rows of a table as text (to compare database states).
std::string dump(const std::filesystem::path& file, const std::string& table) {
  sqlite3* db = nullptr;
  sqlite3_open(file.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, ("SELECT * FROM " + table + " ORDER BY 1").c_str(), -1, &st, nullptr);
  std::string out;
  while (sqlite3_step(st) == SQLITE_ROW) {
    for (int c = 0; c < sqlite3_column_count(st); ++c) {
      const unsigned char* t = sqlite3_column_text(st, c);
      out += (t ? reinterpret_cast<const char*>(t) : "NULL") + std::string("|");
    }
    out += "\n";
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}
}  // namespace

TEST(RunDatabase, CreateListStatusDelete) {
  auto dir = aero_test::scratch("db1");
  auto db = RunDatabase::open(dir / "fast.db");
  auto t = db.create_test(sample_test("t1"), sample_runs());
  EXPECT_GT(t.id, 0);
  EXPECT_THROW(db.create_test(sample_test("t1"), {}), fast::InputError);
  auto runs = db.runs(t.id);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].status, RunStatus::pending);
  EXPECT_EQ(runs[0].inflow_m_s[1], 8);
  db.mark_running(runs[0].id, "fake 1");
  db.mark_failed(runs[0].id, "exit code 3: boom", 1.5);
  auto r = db.run(runs[0].id);
  EXPECT_EQ(r.status, RunStatus::failed);
  EXPECT_EQ(r.reason, "exit code 3: boom");
  EXPECT_EQ(r.attempts, 1);
  db.mark_running(runs[0].id, "fake 1");
  db.mark_done(runs[0].id, 2.0, "fake 2");
  r = db.run(runs[0].id);
  EXPECT_EQ(r.status, RunStatus::done);
  EXPECT_EQ(r.reason, "");
  EXPECT_EQ(r.attempts, 2);
  EXPECT_EQ(r.solver_version, "fake 2");
  // the batch job of the latest attempt: stored, and cleared by the next start
  db.set_job(runs[0].id, "slurm:77");
  EXPECT_EQ(db.run(runs[0].id).job, "slurm:77");
  db.mark_running(runs[0].id, "fake 3");
  EXPECT_EQ(db.run(runs[0].id).job, "");
  db.mark_done(runs[0].id, 2.0, "fake 2");
  // Reopening sees the same data (schema migrated once: v2 added the job column, v3 the rates).
  auto db2 = RunDatabase::open(dir / "fast.db");
  EXPECT_EQ(db2.raw().schema_version("aero"), 3);
  EXPECT_EQ(db2.tests().size(), 1u);
  try {
    db2.test("nope");
    FAIL();
  } catch (const fast::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t1"), std::string::npos);  // lists the known tests
  }
  // Deleting cascades to runs and results.
  ResultRecord res;
  res.run_id = runs[0].id;
  res.digest = "x";
  db.import_result(res);
  EXPECT_TRUE(db.delete_test("t1"));
  EXPECT_FALSE(db.delete_test("t1"));
  EXPECT_EQ(dump(dir / "fast.db", "aero_runs"), "");
  EXPECT_EQ(dump(dir / "fast.db", "aero_results"), "");
}

TEST(RunDatabase, ImportTwiceChangesNothing) {
  auto dir = aero_test::scratch("db2");
  auto db = RunDatabase::open(dir / "fast.db");
  auto t = db.create_test(sample_test("t"), sample_runs());
  const auto run_id = db.runs(t.id)[0].id;
  ResultRecord r;
  r.run_id = run_id;
  for (std::size_t k = 0; k < 9; ++k) {
    r.mean[k] = 0.1 * static_cast<double>(k);
    r.standard_error[k] = 0.01;
  }
  r.dominant_frequency_hz = std::numeric_limits<double>::quiet_NaN();
  r.window_start_s = 0.3;
  r.window_end_s = 1.0;
  r.samples = 700;
  r.digest = "abc";
  EXPECT_TRUE(db.import_result(r));
  const std::string before = dump(dir / "fast.db", "aero_results");
  EXPECT_FALSE(db.import_result(r));
  EXPECT_EQ(dump(dir / "fast.db", "aero_results"), before);
  auto back = db.result(run_id);
  ASSERT_TRUE(back);
  EXPECT_DOUBLE_EQ(back->mean[8], 0.8);
  EXPECT_TRUE(std::isnan(back->dominant_frequency_hz));  // NaN stored as NULL
  // New data (another digest) replaces the row.
  r.digest = "def";
  r.mean[0] = 5;
  EXPECT_TRUE(db.import_result(r));
  EXPECT_DOUBLE_EQ(db.result(run_id)->mean[0], 5);
  EXPECT_EQ(db.results(t.id).size(), 1u);
}

TEST(RunDatabase, LockedDatabaseIsAClearRuntimeErrorAndLosesNothing) {
  auto dir = aero_test::scratch("db3");
  const auto file = dir / "fast.db";
  {
    auto db = RunDatabase::open(file);
    db.create_test(sample_test("kept"), sample_runs());
  }
  // Another process holds the write lock.
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  try {
    auto db = RunDatabase::open(file, 100);
    db.create_test(sample_test("new"), sample_runs());
    FAIL() << "expected a lock error";
  } catch (const fast::RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("locked"), std::string::npos) << e.what();
  }
  sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(other);
  auto db = RunDatabase::open(file);
  EXPECT_EQ(db.tests().size(), 1u);
  EXPECT_EQ(db.tests()[0].name, "kept");
}

// A database written before rate runs (schema v2: the v1 and v2 migrations as they were) opens,
// migrates to v3 and keeps its tests and runs, each a static run (rates 0); a rate run then goes in.
TEST(RunDatabase, SchemaV2MigratesAndKeepsItsRuns) {
  const auto dir = aero_test::scratch("db-v2");
  const auto file = dir / "fast.db";
  {
    auto d = fast::db::Database::open(file, fast::db::Database::Mode::read_write_create, 1000);
    d.migrate("aero", {R"sql(
CREATE TABLE aero_tests(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, manikin TEXT NOT NULL,
  configuration TEXT NOT NULL, grid TEXT NOT NULL, settings TEXT NOT NULL, alpha_deg TEXT NOT NULL,
  beta_deg TEXT NOT NULL, airspeed_m_s REAL NOT NULL, density_kg_m3 REAL NOT NULL, viscosity_m2_s REAL NOT NULL,
  reynolds REAL NOT NULL, alpha_ref_deg REAL NOT NULL, beta_ref_deg REAL NOT NULL, folder TEXT NOT NULL,
  created_at TEXT NOT NULL);
CREATE TABLE aero_runs(id INTEGER PRIMARY KEY,
  test_id INTEGER NOT NULL REFERENCES aero_tests(id) ON DELETE CASCADE, label TEXT NOT NULL,
  alpha_deg REAL NOT NULL, beta_deg REAL NOT NULL, inflow_m_s TEXT NOT NULL, case_dir TEXT NOT NULL,
  status TEXT NOT NULL CHECK(status IN ('pending', 'running', 'done', 'failed')), reason TEXT NOT NULL DEFAULT '',
  attempts INTEGER NOT NULL DEFAULT 0, solver_version TEXT NOT NULL DEFAULT '', started_at TEXT NOT NULL DEFAULT '',
  finished_at TEXT NOT NULL DEFAULT '', wall_s REAL NOT NULL DEFAULT 0, UNIQUE(test_id, label));
CREATE TABLE aero_results(run_id INTEGER PRIMARY KEY REFERENCES aero_runs(id) ON DELETE CASCADE,
  CX REAL, CX_se REAL, CY REAL, CY_se REAL, CZ REAL, CZ_se REAL, Cl REAL, Cl_se REAL, Cm REAL, Cm_se REAL,
  Cn REAL, Cn_se REAL, wind_CL REAL, wind_CL_se REAL, wind_CD REAL, wind_CD_se REAL, wind_CY REAL, wind_CY_se REAL,
  window_start_s REAL NOT NULL, window_end_s REAL NOT NULL, window_automatic INTEGER NOT NULL,
  window_reliable INTEGER NOT NULL, samples INTEGER NOT NULL, dominant_frequency_hz REAL, digest TEXT NOT NULL,
  imported_at TEXT NOT NULL);
CREATE TABLE aero_fits(test_id INTEGER NOT NULL REFERENCES aero_tests(id) ON DELETE CASCADE,
  coefficient TEXT NOT NULL, fit_order INTEGER NOT NULL, symmetry TEXT NOT NULL, weighted INTEGER NOT NULL,
  alpha_center_deg REAL NOT NULL, terms TEXT NOT NULL, r_squared REAL, rmse REAL, loo_rmse REAL,
  samples INTEGER NOT NULL, created_at TEXT NOT NULL, PRIMARY KEY(test_id, coefficient));
)sql",
                       "ALTER TABLE aero_runs ADD COLUMN job TEXT NOT NULL DEFAULT '';"});
    d.exec(
        "INSERT INTO aero_tests VALUES (1, 'old', 'm', '{}', '{}', '{}', '[80,90]', '[0]', 50, 1.2, 1.5e-5, 6e6, 85, "
        "0, '/tmp/x', '2026-01-01T00:00:00Z');"
        "INSERT INTO aero_runs(id, test_id, label, alpha_deg, beta_deg, inflow_m_s, case_dir, status, attempts, job) "
        "VALUES (1, 1, 'a+080.0_b+000.0', 80, 0, '[49,8,0]', 'runs/a', 'done', 1, ''),"
        " (2, 1, 'a+090.0_b+000.0', 90, 0, '[50,0,0]', 'runs/b', 'failed', 2, 'slurm:7');");
    EXPECT_EQ(d.schema_version("aero"), 2);
  }
  RunDatabase db = RunDatabase::open(file);
  EXPECT_EQ(db.raw().schema_version("aero"), 3);
  const TestRecord t = db.test("old");
  auto runs = db.runs(t.id);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].label, "a+080.0_b+000.0");
  EXPECT_EQ(runs[0].status, RunStatus::done);
  EXPECT_EQ(runs[1].status, RunStatus::failed);
  EXPECT_EQ(runs[1].attempts, 2);
  EXPECT_EQ(runs[1].job, "slurm:7");
  EXPECT_DOUBLE_EQ(runs[0].inflow_m_s[1], 8);
  for (const auto& r : runs) EXPECT_FALSE(r.is_rate_run());
  // a new test with a rate run keeps its rates
  RunRecord rr;
  rr.label = "a+080.0_b+000.0_q+0.050";
  rr.alpha_deg = 80;
  rr.case_dir = "runs/q";
  rr.rate_hat = {0, 0.05, 0};
  const TestRecord n = db.create_test(sample_test("new"), {rr});
  const auto back = db.runs(n.id);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_DOUBLE_EQ(back[0].rate_hat[1], 0.05);
  EXPECT_TRUE(back[0].is_rate_run());
}
