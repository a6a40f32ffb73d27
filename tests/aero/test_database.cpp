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
  // Reopening sees the same data (schema migrated once: version 2 added the job column).
  auto db2 = RunDatabase::open(dir / "fast.db");
  EXPECT_EQ(db2.raw().schema_version("aero"), 2);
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
