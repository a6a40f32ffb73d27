// The whole wind-tunnel workflow with a fake solver: create, run (resume, failures, deleted
// folders), results, fits, export read back.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "aero/aero_test.hpp"
#include "aero/fit_plots.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/file_lock.hpp"
#include "core/signals.hpp"
#include "dynamics/aero_model.hpp"
#include "shapes.hpp"

using namespace fast;
using namespace fast::aero;

namespace {
constexpr double deg = std::numbers::pi / 180;
constexpr double CD0 = 1.1;  // the fake solver's drag coefficient

using aero_test::Workspace;
Workspace workspace(const std::string& name) {
  return aero_test::workspace(name, CD0);
}
TestSpec spec(const Workspace& w, const std::string& name) {
  TestSpec s;
  s.name = name;
  s.manikin = w.config.string();
  s.alpha = "70:110:10";
  s.beta = "0";
  s.airspeed_m_s = 40;
  s.reynolds = 1e5;
  return s;
}
RunOptions options(const Workspace& w) {
  RunOptions o;
  o.jobs = 2;
  o.solver.program = w.solver;
  o.runner.poll_s = 0.02;
  return o;
}
int count(const AeroTest& t, RunStatus s) {
  int n = 0;
  for (const auto& r : t.runs) n += r.status == s;
  return n;
}
}  // namespace

TEST(AeroTest, CreateRunFitExport) {
  auto w = workspace("e2e");
  auto t = create_test(w.db, spec(w, "ellipsoid-a"));
  ASSERT_EQ(t.runs.size(), 5u);
  EXPECT_DOUBLE_EQ(t.record.alpha_ref_deg, 90);
  EXPECT_NEAR(t.record.viscosity_m2_s, 40 * 1.8 / 1e5, 1e-15);  // ν = V c / Re
  EXPECT_TRUE(
      std::filesystem::exists(std::filesystem::path(t.record.folder) / "runs" / "a+070.0_b+000.0" / "case.toml"));
  EXPECT_THROW(create_test(w.db, spec(w, "ellipsoid-a")), fast::InputError);  // name taken
  // A test whose α range leaves the grid's ±45°: refused, nothing written.
  auto wide = spec(w, "too-wide");
  wide.alpha = "30:150:30";
  EXPECT_THROW(create_test(w.db, wide), fast::InputError);
  EXPECT_EQ(list_tests(w.db).size(), 1u);
  EXPECT_FALSE(std::filesystem::exists(w.dir / "aero" / "too-wide"));

  auto report = run_test(w.db, "ellipsoid-a", options(w));
  EXPECT_EQ(report.summary.succeeded, 5);
  auto res = load_results(w.db, "ellipsoid-a");
  ASSERT_EQ(res.results.size(), 5u);
  for (const auto& r : res.runs) {
    const auto& m = res.results.at(r.id);
    // Pure drag: C_D = C_D0, C_L = 0, C_Z = −C_D0 sin α, C_X = −C_D0 cos α (β = 0).
    EXPECT_NEAR(m.mean[7], CD0, 3 * m.standard_error[7] + 1e-9) << r.label;
    EXPECT_NEAR(m.mean[6], 0, 1e-9) << r.label;
    EXPECT_NEAR(m.mean[2], -CD0 * std::sin(r.alpha_deg * deg), 3 * m.standard_error[2] + 1e-9) << r.label;
    EXPECT_NEAR(m.mean[0], -CD0 * std::cos(r.alpha_deg * deg), 3 * m.standard_error[0] + 1e-9) << r.label;
    EXPECT_GT(m.window_start_s, 0.1);  // the fake transient 0.5 e^{-t/0.05} is cut
    EXPECT_EQ(r.solver_version, "fake-flow 1.0");
  }
  // Importing again changes nothing.
  EXPECT_EQ(import_results(w.db, "ellipsoid-a"), 0);
  // Run again: everything is complete, nothing runs.
  auto again = run_test(w.db, "ellipsoid-a", options(w));
  EXPECT_EQ(again.skipped_done, 5);
  EXPECT_EQ(again.summary.succeeded, 0);

  // Fits: C_Z = −C_D0 sin α is even about 90°: 2nd-order Taylor −C_D0 (1 − (Δα)²/2); the fit of 5
  // points over ±20° must match the function within its small truncation error.
  auto fits = fit_test(w.db, "ellipsoid-a", {});
  const PolynomialFit* cz = fits.find("CZ");
  ASSERT_NE(cz, nullptr);
  for (double a : {70.0, 85.0, 100.0}) EXPECT_NEAR(cz->evaluate(a, 0), -CD0 * std::sin(a * deg), 3e-3) << a;
  EXPECT_TRUE(fits.find("CY")->terms.empty());  // odd in β, β = 0 only
  EXPECT_GT(cz->r_squared, 0.99);

  // Export and read back through fast::Config with the keys of the dynamics aero-model format.
  const auto model = w.dir / "aero.toml";
  write_aero_model(model, fits);
  Config cfg = Config::from_file(model);
  Section root = cfg.root();
  EXPECT_EQ(root.section("info").text("name"), "ellipsoid-a");
  root.section("info").text("description");
  root.section("info").text("source");
  EXPECT_DOUBLE_EQ(root.section("reference").real("area_m2"), 0.6);
  EXPECT_DOUBLE_EQ(root.section("reference").real("span_m"), 0.7);
  EXPECT_DOUBLE_EQ(root.section("reference").real("length_m"), 1.8);
  EXPECT_DOUBLE_EQ(root.section("mass").real("mass_kg"), 80);
  EXPECT_DOUBLE_EQ(root.section("mass").matrix("inertia_kg_m2", 3, 3)(2, 2), 13.0);
  EXPECT_DOUBLE_EQ(root.section("condition").real("altitude_m"), 0.0);
  EXPECT_DOUBLE_EQ(root.section("condition").real("gravity_m_s2"), 9.80665);
  Section co = root.section("coefficients");
  EXPECT_EQ(co.text("alpha_unit"), "deg");
  const double center = co.real("alpha_center");
  EXPECT_DOUBLE_EQ(center, 90);
  const auto range = co.reals("alpha_range", 2);
  EXPECT_DOUBLE_EQ(range[0], 70);
  EXPECT_DOUBLE_EQ(range[1], 110);
  EXPECT_FALSE(co.has("beta_range"));  // one β only
  for (const char* name : {"CX", "CZ", "Cm"}) {
    Eigen::MatrixXd terms = co.matrix(name, 0, 3);
    const PolynomialFit* f = fits.find(name);
    for (double a : {72.0, 95.0}) {
      double v = 0;
      for (Eigen::Index k = 0; k < terms.rows(); ++k)
        v += terms(k, 2) * std::pow(a - center, terms(k, 0)) * std::pow(0.0, terms(k, 1));
      EXPECT_NEAR(v, f->evaluate(a, 0), 1e-12) << name;
    }
  }
  EXPECT_FALSE(co.has("CY"));  // absent = 0
  root.section("rates");
  try {
    cfg.finish();  // no key beyond the documented ones
  } catch (const fast::InputError& e) {
    ADD_FAILURE() << e.what();
  }

  // And through the dynamics module's own loader: the same coefficients at any α.
  const dynamics::AeroModel dm = dynamics::load_aero_model_file(model.string());
  for (double a : {72.0, 95.0, 108.0}) {
    const BodyCoefficients bc = dm.coefficients_at(a * deg, 0);
    EXPECT_NEAR(bc.CZ, cz->evaluate(a, 0), 1e-12);
    EXPECT_NEAR(bc.CX, fits.find("CX")->evaluate(a, 0), 1e-12);
  }
  EXPECT_DOUBLE_EQ(dm.mass_kg, 80);
  EXPECT_NEAR(dm.alpha_max_rad, 110 * deg, 1e-12);

  // The picture: nine panels, each with the five runs and the fit line.
  const std::string svg = fit_plots_svg(load_results(w.db, "ellipsoid-a"), fits);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("CFD, beta 0"), std::string::npos);
  EXPECT_NE(svg.find("fit, beta 0"), std::string::npos);

  auto j = test_json(w.db, "ellipsoid-a");
  EXPECT_EQ(j["runs"].size(), 5u);
  EXPECT_EQ(j["status_counts"]["done"], 5);
  EXPECT_EQ(j["fits"].size(), 9u);
  delete_test(w.db, "ellipsoid-a");
  EXPECT_TRUE(list_tests(w.db).empty());
  EXPECT_FALSE(std::filesystem::exists(t.record.folder));
  EXPECT_THROW(delete_test(w.db, "ellipsoid-a"), fast::InputError);
}

TEST(AeroTest, ResumeAfterInterruptionFailuresAndDeletedFolders) {
  auto w = workspace("resume");
  auto t = create_test(w.db, spec(w, "r"));
  const std::filesystem::path folder(t.record.folder);
  // 1. Interrupted: 5 runs of 1.5 s, two at a time, Ctrl-C after 2 s → 2 done, 2 interrupted, 1 not started.
  ::setenv("FAKE_SLEEP", "1.5", 1);
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));
    fast::request_stop();
  });
  auto first = run_test(w.db, "r", options(w));
  stopper.join();
  fast::clear_stop_request();
  ::unsetenv("FAKE_SLEEP");
  t = load_test(w.db, "r");
  EXPECT_EQ(count(t, RunStatus::done), first.summary.succeeded);
  EXPECT_EQ(count(t, RunStatus::running), 0);  // nothing left half-way: done or pending
  EXPECT_EQ(count(t, RunStatus::done) + count(t, RunStatus::pending), 5);
  EXPECT_GE(first.summary.interrupted, 1);
  for (const auto& r : t.runs)
    if (r.status == RunStatus::pending && r.attempts > 0) {
      EXPECT_NE(r.reason.find("interrupted"), std::string::npos);
    }
  const int done_before = count(t, RunStatus::done);

  // 2. A run that fails on purpose, and a pending run's folder deleted by hand.
  ::setenv("FAKE_FAIL", "a+110.0", 1);
  std::string deleted;
  for (const auto& r : t.runs)
    if (r.status == RunStatus::pending && r.label != "a+110.0_b+000.0") deleted = r.label;
  ASSERT_FALSE(deleted.empty());
  std::filesystem::remove_all(folder / "runs" / deleted);
  auto second = run_test(w.db, "r", options(w));
  ::unsetenv("FAKE_FAIL");
  EXPECT_EQ(second.skipped_done, done_before);  // completed runs are not run again
  EXPECT_EQ(second.rebuilt, 1);
  t = load_test(w.db, "r");
  const RunRecord* failed = nullptr;
  for (const auto& r : t.runs)
    if (r.label == "a+110.0_b+000.0") failed = &r;
  ASSERT_NE(failed, nullptr);
  if (failed->status != RunStatus::done) {  // it may have finished before the interruption
    EXPECT_EQ(failed->status, RunStatus::failed);
    EXPECT_NE(failed->reason.find("exit code 3"), std::string::npos) << failed->reason;
    EXPECT_NE(failed->reason.find("fake failure"), std::string::npos) << failed->reason;
    // Not rerun unless asked; then it succeeds.
    auto third = run_test(w.db, "r", options(w));
    EXPECT_EQ(third.skipped_failed, 1);
    auto o = options(w);
    o.rerun_failed = true;
    auto fourth = run_test(w.db, "r", o);
    EXPECT_EQ(fourth.summary.succeeded, 1);
  }
  t = load_test(w.db, "r");
  EXPECT_EQ(count(t, RunStatus::done), 5);

  // 3. A complete run's folder deleted by hand: its results stay, nothing reruns.
  std::filesystem::remove_all(folder / "runs" / "a+090.0_b+000.0");
  auto fifth = run_test(w.db, "r", options(w));
  EXPECT_EQ(fifth.missing_done_folders, 1);
  EXPECT_EQ(load_results(w.db, "r").results.size(), 5u);
  EXPECT_EQ(import_results(w.db, "r"), 0);
}

TEST(AeroTest, MissingSolverAndManikinAreClearErrors) {
  auto w = workspace("errors");
  create_test(w.db, spec(w, "x"));
  RunOptions o;
  o.solver.program = w.dir / "no-such-solver";
  try {
    run_test(w.db, "x", o);
    FAIL();
  } catch (const fast::RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("flow solver executable was not found"), std::string::npos);
  }
  auto s = spec(w, "y");
  s.manikin = "box-jumper";
  EXPECT_THROW(create_test(w.db, s), fast::InputError);     // unknown manikin
  EXPECT_THROW(fit_test(w.db, "x", {}), fast::InputError);  // no complete runs
  EXPECT_THROW(run_test(w.db, "unknown", o), fast::InputError);
}

// Two runners of one test: the second is refused while the first lives; a runner killed with
// kill -9 leaves no stale lock, and the next run proceeds (and reruns what the dead one left).
TEST(AeroTest, OneRunnerPerTestAndNoStaleLockAfterKill) {
  auto w = workspace("lock");
  const auto t = create_test(w.db, spec(w, "l"));
  const auto lock = runner_lock_file(t.record.folder);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // the first runner, with a solver slow enough to be still running when it is killed
    ::setenv("FAKE_SLEEP", "60", 1);
    try {
      run_test(w.db, "l", options(w));
    } catch (...) {
    }
    ::_exit(0);
  }
  // wait until the child runner holds the lock (it writes its PID once it has it)
  for (int i = 0; i < 500 && FileLock::holder_pid(lock) != child; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(FileLock::holder_pid(lock), static_cast<long>(child));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // its runs are marked running
  try {
    run_test(w.db, "l", options(w));
    ADD_FAILURE() << "a second runner of the same test was not refused";
  } catch (const fast::RuntimeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("test l is being run by another runner (pid " + std::to_string(child) + ")"), std::string::npos)
        << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  const auto after = run_test(w.db, "l", options(w));
  EXPECT_EQ(after.summary.succeeded, 5);
  EXPECT_EQ(count(load_test(w.db, "l"), RunStatus::done), 5);
}

// The "not settled" warning of a run comes from its stored result: a later `run` of the test (a
// resumed test) repeats it for a complete run, not only the run that computed it.
TEST(AeroTest, UnsettledWarningRepeatedFromTheStoredResult) {
  auto w = workspace("unsettled");
  const auto t = create_test(w.db, spec(w, "u"));
  ASSERT_EQ(run_test(w.db, "u", options(w)).summary.succeeded, 5);
  // the stored averages of one run marked unreliable, as the analysis of an unsettled run stores them
  {
    RunDatabase db = RunDatabase::open(w.db);
    const RunRecord r = db.runs(t.record.id).front();
    auto stored = db.result(r.id);
    ASSERT_TRUE(stored.has_value());
    stored->window_reliable = false;
    stored->digest += "+unsettled";  // import_result() skips a record whose digest it has
    ASSERT_TRUE(db.import_result(*stored));
  }
  const std::string label = load_test(w.db, "u").runs.front().label;
  testing::internal::CaptureStderr();
  const auto again = run_test(w.db, "u", options(w));
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(again.skipped_done, 5);
  EXPECT_NE(err.find("run " + label + ": the coefficients had not settled"), std::string::npos) << err;
  // only that run
  EXPECT_EQ(err.find("had not settled"), err.rfind("had not settled")) << err;
}
