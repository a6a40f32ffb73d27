// The ssh back ends against a real sshd on loopback (tests/aero/ssh_host.hpp): run folders copied
// to the host with rsync, the solver started there (ssh: a detached process; ssh+slurm: a Slurm
// job of the host's cluster), results copied back; compared with the same test run locally.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "aero/aero_test.hpp"
#include "aero/batch.hpp"
#include "batch_test_setup.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "shapes.hpp"
#include "ssh_host.hpp"

using namespace fast;
using namespace fast::aero;

namespace {

using aero_test::batch_run_options;
using aero_test::batch_spec;
using aero_test::Workspace;
Workspace workspace(const std::string& name) {
  return aero_test::workspace(name, 1.1);
}
// The local run of the same test, for comparison.
TestResults local_results(const Workspace& w, const std::string& name, const std::string& alpha = "80:100:20") {
  create_test(w.db, batch_spec(w, name, alpha));
  RunOptions o;
  o.solver.program = w.solver;
  o.runner.poll_s = 0.02;
  run_test(w.db, name, o);
  return load_results(w.db, name);
}
void expect_same_coefficients(const TestResults& a, const TestResults& b) {
  ASSERT_EQ(a.results.size(), a.runs.size());
  ASSERT_EQ(b.results.size(), a.runs.size());
  for (std::size_t k = 0; k < a.runs.size(); ++k)
    for (std::size_t c = 0; c < 9; ++c)
      EXPECT_EQ(a.results.at(a.runs[k].id).mean[c], b.results.at(b.runs[k].id).mean[c]) << a.runs[k].label << c;
}
// A solver on the host that sleeps first: ssh passes no environment, so the delay is in the program.
std::filesystem::path sleepy(const Workspace& w, int seconds) {
  const auto p = w.dir / "bin" / ("sleepy-" + std::to_string(seconds));
  write_file_atomic(p,
                    "#!/bin/sh\nFAKE_SLEEP=" + std::to_string(seconds) + " exec '" + w.solver.string() + "' \"$@\"\n");
  std::filesystem::permissions(p, std::filesystem::perms::owner_all);
  return p;
}

}  // namespace

TEST_F(SshHost, RunsATestOnTheHostAsLocally) {
  auto w = workspace("ssh-run");
  create_test(w.db, batch_spec(w, "remote", "80:110:10"));
  BatchOptions o;
  o.host = "fasttest";
  o.scheduler = false;
  o.remote_dir = (w.dir / "on-host").string();
  o.remote_program = w.solver.string();
  o.poll_s = 0.2;
  BatchExecutor ex({}, o);
  EXPECT_EQ(ex.name(), "ssh");
  EXPECT_EQ(run_test(w.db, "remote", batch_run_options(&ex)).summary.succeeded, 4);
  const auto a = load_results(w.db, "remote");
  for (const auto& r : a.runs) {
    const auto h = parse_batch_handle(r.job);
    ASSERT_TRUE(h.has_value()) << r.job;
    EXPECT_EQ(h->backend, "ssh");
    EXPECT_EQ(h->host, "fasttest");
    EXPECT_EQ(h->folder, (w.dir / "on-host" / "remote" / "runs" / r.label).string());
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(h->folder) / "output" / "forces.csv"));  // ran there
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(a.test.folder) / "runs" / r.label / "output" /
                                        "forces.csv"));  // and came back
  }
  expect_same_coefficients(a, local_results(w, "here", "80:110:10"));
}

// Detached processes on the host: cancelled (SIGTERM to the process group: the solver stops as an
// interrupted one), picked up by a later runner as resumable, and completed by the next run.
TEST_F(SshHost, DetachedCancelledAndResumed) {
  auto w = workspace("ssh-detach");
  create_test(w.db, batch_spec(w, "remote"));
  BatchOptions o;
  o.host = "fasttest";
  o.scheduler = false;
  o.remote_dir = (w.dir / "on-host").string();
  o.remote_program = sleepy(w, 30).string();
  o.poll_s = 0.2;
  o.detach = true;
  {
    BatchExecutor ex({}, o);
    EXPECT_EQ(run_test(w.db, "remote", batch_run_options(&ex)).summary.detached, 2);
  }
  std::vector<BatchHandle> jobs;
  for (const auto& r : load_test(w.db, "remote").runs) {
    ASSERT_EQ(r.status, RunStatus::running);
    const auto h = parse_batch_handle(r.job);
    ASSERT_TRUE(h.has_value());
    EXPECT_EQ(batch_job_state(*h), "running");
    jobs.push_back(*h);
  }
  cancel_batch_jobs(jobs);
  o.detach = false;
  BatchExecutor waiter({}, o);
  RunOptions wait = batch_run_options(&waiter);
  wait.adopt_only = true;
  EXPECT_EQ(run_test(w.db, "remote", wait).summary.interrupted, 2);
  for (const auto& r : load_test(w.db, "remote").runs) EXPECT_EQ(r.status, RunStatus::pending);
  o.remote_program = w.solver.string();
  BatchExecutor again({}, o);
  EXPECT_EQ(run_test(w.db, "remote", batch_run_options(&again)).summary.succeeded, 2);
  expect_same_coefficients(load_results(w.db, "remote"), local_results(w, "here"));
}

// Before anything starts: a host that cannot be reached, a solver that is not there, a folder that
// cannot be written — one-line errors naming the cause, the database unchanged.
TEST_F(SshHost, UnreachableHostMissingSolverUnwritableFolderChangeNothing) {
  auto w = workspace("ssh-preflight");
  create_test(w.db, batch_spec(w, "t"));
  auto refused = [&](BatchOptions o, const std::string& fragment) {
    o.scheduler = false;
    BatchExecutor ex({}, o);
    try {
      run_test(w.db, "t", batch_run_options(&ex));
      ADD_FAILURE() << "not refused: " << fragment;
    } catch (const RuntimeError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(fragment), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
    for (const auto& run : load_test(w.db, "t").runs) {
      EXPECT_EQ(run.status, RunStatus::pending);
      EXPECT_EQ(run.attempts, 0);
      EXPECT_EQ(run.job, "");
    }
  };
  BatchOptions o;
  o.host = "no-such-host.invalid";
  refused(o, "cannot reach no-such-host.invalid");
  o.host = "fasttest";
  o.remote_program = "/nonexistent/fast-flow";
  refused(o, "the solver /nonexistent/fast-flow is not on fasttest");
  o.remote_program = w.solver.string();
  o.remote_dir = "/proc/fast-runs";
  refused(o, "cannot write into /proc/fast-runs on fasttest");
}

TEST_F(SshSlurmHost, RunsATestThroughTheHostsSlurm) {
  auto w = workspace("ssh-slurm");
  create_test(w.db, batch_spec(w, "cluster"));
  BatchOptions o;
  o.host = "fasttest";
  o.remote_dir = (w.dir / "on-login-node").string();
  o.remote_program = w.solver.string();
  o.poll_s = 0.2;
  BatchExecutor ex({}, o);
  EXPECT_EQ(ex.name(), "ssh+slurm");
  EXPECT_EQ(run_test(w.db, "cluster", batch_run_options(&ex)).summary.succeeded, 2);
  const auto a = load_results(w.db, "cluster");
  for (const auto& r : a.runs) {
    const auto h = parse_batch_handle(r.job);
    ASSERT_TRUE(h.has_value()) << r.job;
    EXPECT_EQ(h->backend, "ssh+slurm");
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(a.test.folder) / "runs" / r.label / "slurm.done"));
  }
  expect_same_coefficients(a, local_results(w, "here"));
}
