// The Slurm back end: the job script run by bash as Slurm would run it, then whole tests through a
// real single-node Slurm cluster on loopback (scripts/slurm/local_cluster.sh: munged, slurmctld,
// slurmd), against the same tests run by the local back end.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "aero/aero_test.hpp"
#include "aero/batch.hpp"
#include "batch_test_setup.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "shapes.hpp"
#include "slurm_cluster.hpp"

using namespace fast;
using namespace fast::aero;

namespace {

constexpr double CD0 = 1.1;  // the fake solver's drag coefficient

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int sh(const std::string& cmd) {
  return aero_test::shell(cmd);
}

using aero_test::batch_run_options;
using aero_test::batch_spec;
using aero_test::Workspace;
Workspace workspace(const std::string& name) {
  return aero_test::workspace(name, CD0);
}
BatchOptions slurm_options() {
  BatchOptions o;
  o.poll_s = 0.2;
  return o;
}
int count(const AeroTest& t, RunStatus s) {
  int n = 0;
  for (const auto& r : t.runs) n += r.status == s;
  return n;
}

}  // namespace

// The script as Slurm runs it (bash, #SBATCH lines are comments there): the solver runs in the run
// folder with the case and output, its log goes to solver.log, its exit code to the marker, and a
// checkpoint makes it a restart.
TEST(SlurmJobScript, RunsTheSolverAndWritesTheMarker) {
  const auto dir = aero_test::scratch("slurm-script");
  const auto bin = dir / "bin" / "solver";
  std::filesystem::create_directories(bin.parent_path());
  write_file_atomic(bin, "#!/bin/sh\necho \"args: $*\"\necho \"threads $OMP_NUM_THREADS\"\nexit ${SOLVER_RC:-0}\n");
  std::filesystem::permissions(bin, std::filesystem::perms::owner_all);
  const auto run = dir / "run a";  // a space in the path
  std::filesystem::create_directories(run / "output");
  Job job{.id = 1, .label = "a+080.0_b+000.0", .run_dir = run, .case_file = "case.toml", .output_dir = "output"};
  BatchOptions o;
  o.threads = 3;
  o.partition = "long";
  o.time_limit = "02:00:00";
  o.sbatch_args = {"--qos=normal"};
  const std::string script = slurm_job_script(job, o, bin, run.string());
  for (const char* d : {"#SBATCH --partition=long", "#SBATCH --time=02:00:00", "#SBATCH --signal=B:USR1@120",
                        "#SBATCH --cpus-per-task=3", "#SBATCH --ntasks=1", "#SBATCH --qos=normal", "#SBATCH --requeue"})
    EXPECT_NE(script.find(d), std::string::npos) << d;
  EXPECT_EQ(script.find("srun"), std::string::npos);  // one rank: the solver directly
  write_file_atomic(run / "job.sbatch", script);
  ASSERT_EQ(sh("bash '" + (run / "job.sbatch").string() + "' > /dev/null 2>&1"), 0);
  EXPECT_EQ(slurp(run / "slurm.done"), "0\n");
  const std::string log = slurp(run / "solver.log");
  EXPECT_NE(log.find("args: case.toml -o output\n"), std::string::npos) << log;
  EXPECT_NE(log.find("threads 3"), std::string::npos) << log;
  // a checkpoint: --restart; a failing solver: its exit code in the marker and as the script's
  write_file_atomic(run / "output" / "checkpoint.bin", "x");
  EXPECT_EQ(sh("SOLVER_RC=3 bash '" + (run / "job.sbatch").string() + "' > /dev/null 2>&1"), 3);
  EXPECT_EQ(slurp(run / "slurm.done"), "3\n");
  EXPECT_NE(slurp(run / "solver.log").find("args: case.toml -o output --restart"), std::string::npos);
  // SIGUSR1 (Slurm's warning before the time limit): the solver is stopped with SIGTERM (it
  // checkpoints), the job requeues itself (scontrol requeue $SLURM_JOB_ID) and writes no marker
  const auto fake_bin = dir / "fake-bin";
  std::filesystem::create_directories(fake_bin);
  write_file_atomic(fake_bin / "scontrol", "#!/bin/sh\necho \"$*\" > \"$REQUEUE_LOG\"\n");
  std::filesystem::permissions(fake_bin / "scontrol", std::filesystem::perms::owner_all);
  write_file_atomic(bin,
                    "#!/bin/sh\ntrap 'touch output/checkpoint.bin; echo stopped; exit 130' TERM\n"
                    "echo sleeping\nsleep 30 & wait $!\n");
  std::filesystem::permissions(bin, std::filesystem::perms::owner_all);
  std::filesystem::remove(run / "output" / "checkpoint.bin");
  std::filesystem::remove(run / "slurm.done");
  const std::string q = "'" + run.string() + "'";
  const int rc = sh("cd " + q + " && REQUEUE_LOG=" + q + "/requeue.log SLURM_JOB_ID=99 PATH='" + fake_bin.string() +
                    "':$PATH bash job.sbatch >/dev/null 2>&1 & p=$!; for i in $(seq 200); do grep -q sleeping " + q +
                    "/solver.log 2>/dev/null && break; sleep 0.05; done; kill -USR1 $p; wait $p");
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(slurp(run / "requeue.log"), "requeue 99\n");
  EXPECT_TRUE(std::filesystem::exists(run / "output" / "checkpoint.bin"));
  EXPECT_FALSE(std::filesystem::exists(run / "slurm.done"));
  EXPECT_NE(slurp(run / "solver.log").find("time limit near"), std::string::npos);
  // several ranks go through srun
  o.ranks = 4;
  EXPECT_NE(slurm_job_script(job, o, bin, run.string()).find("srun --ntasks=4 --cpus-per-task=3 "), std::string::npos);
  EXPECT_EQ(parse_slurm_handle("slurm:42"), 42);
  EXPECT_FALSE(parse_slurm_handle("slurm:4x").has_value());
  EXPECT_FALSE(parse_slurm_handle("ssh:42").has_value());
}

// A test run through Slurm: every run one batch job whose id is in the database and whose script
// stays in the run folder; the coefficients equal those of the same test run by local processes.
TEST_F(SlurmCluster, RunsATestAsTheLocalBackEndDoes) {
  auto w = workspace("slurm-run");
  create_test(w.db, batch_spec(w, "through-slurm", "80:110:10"));
  create_test(w.db, batch_spec(w, "local", "80:110:10"));
  BatchExecutor ex({.program = w.solver}, slurm_options());
  const auto report = run_test(w.db, "through-slurm", batch_run_options(&ex));
  EXPECT_EQ(report.summary.succeeded, 4);
  EXPECT_EQ(report.summary.detached, 0);
  RunOptions local;
  local.solver.program = w.solver;
  local.runner.poll_s = 0.02;
  run_test(w.db, "local", local);
  const auto a = load_results(w.db, "through-slurm"), b = load_results(w.db, "local");
  ASSERT_EQ(a.results.size(), 4u);
  ASSERT_EQ(b.results.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& ra = a.runs[k];
    EXPECT_EQ(ra.status, RunStatus::done);
    EXPECT_TRUE(parse_slurm_handle(ra.job).has_value()) << ra.job;
    const auto folder = std::filesystem::path(a.test.folder) / "runs" / ra.label;
    EXPECT_TRUE(std::filesystem::exists(folder / "job.sbatch"));
    EXPECT_EQ(slurp(folder / "slurm.done"), "0\n");
    for (std::size_t c = 0; c < 9; ++c)
      EXPECT_EQ(a.results.at(ra.id).mean[c], b.results.at(b.runs[k].id).mean[c]) << ra.label << " " << c;
  }
}

// --detach: the runner submits and returns; the jobs go on; a later runner in adopt-only mode (the
// `wait` command) picks them up by their stored ids, without a second submission, and imports them.
TEST_F(SlurmCluster, DetachedJobsArePickedUpLater) {
  auto w = workspace("slurm-detach");
  create_test(w.db, batch_spec(w, "detached"));
  ::setenv("FAKE_SLEEP", "1", 1);
  BatchOptions so = slurm_options();
  so.detach = true;
  {
    BatchExecutor ex({.program = w.solver}, so);
    const auto r = run_test(w.db, "detached", batch_run_options(&ex));
    EXPECT_EQ(r.summary.detached, 2);
    EXPECT_EQ(r.summary.succeeded, 0);
  }
  ::unsetenv("FAKE_SLEEP");
  const auto before = load_test(w.db, "detached");
  EXPECT_EQ(count(before, RunStatus::running), 2);
  BatchExecutor ex({.program = w.solver}, slurm_options());
  RunOptions o = batch_run_options(&ex);
  o.adopt_only = true;
  const auto r = run_test(w.db, "detached", o);
  EXPECT_EQ(r.summary.succeeded, 2);
  const auto after = load_test(w.db, "detached");
  EXPECT_EQ(count(after, RunStatus::done), 2);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(after.runs[k].job, before.runs[k].job);  // the same jobs, not submitted again
    EXPECT_EQ(after.runs[k].attempts, 1);
  }
  EXPECT_EQ(load_results(w.db, "detached").results.size(), 2u);
  // a local runner does not start a run that a Slurm job holds
  create_test(w.db, batch_spec(w, "held"));
  so.detach = true;
  ::setenv("FAKE_SLEEP", "30", 1);
  {
    BatchExecutor dex({.program = w.solver}, so);
    run_test(w.db, "held", batch_run_options(&dex));
  }
  ::unsetenv("FAKE_SLEEP");
  RunOptions local;
  local.solver.program = w.solver;
  EXPECT_THROW(run_test(w.db, "held", local), RuntimeError);
  // cancelled: the solver stops (exit 143, checkpointed), the run goes back to pending, and the next
  // run completes it
  std::vector<BatchHandle> ids;
  for (const auto& run : load_test(w.db, "held").runs) ids.push_back(*parse_batch_handle(run.job));
  cancel_batch_jobs(ids);
  const auto cancelled = run_test(w.db, "held", o);
  EXPECT_EQ(cancelled.summary.interrupted, 2);
  EXPECT_EQ(count(load_test(w.db, "held"), RunStatus::pending), 2);
  BatchExecutor again({.program = w.solver}, slurm_options());
  EXPECT_EQ(run_test(w.db, "held", batch_run_options(&again)).summary.succeeded, 2);
}

// kill -9 of an attached runner loses nothing: its jobs go on, the next runner adopts them.
TEST_F(SlurmCluster, KilledRunnerLosesNothing) {
  auto w = workspace("slurm-kill");
  create_test(w.db, batch_spec(w, "killed"));
  ::setenv("FAKE_SLEEP", "2", 1);
  const pid_t pid = ::fork();
  if (pid == 0) {
    BatchExecutor ex({.program = w.solver}, slurm_options());
    try {
      run_test(w.db, "killed", batch_run_options(&ex));
    } catch (...) {
    }
    ::_exit(0);
  }
  // wait until both jobs are submitted (their ids stored), then kill the runner
  bool submitted = false;
  for (int i = 0; i < 200 && !submitted; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    try {
      const auto t = load_test(w.db, "killed");
      submitted = !t.runs[0].job.empty() && !t.runs[1].job.empty();
    } catch (const Error&) {
    }
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ::unsetenv("FAKE_SLEEP");
  ASSERT_TRUE(submitted);
  BatchExecutor ex({.program = w.solver}, slurm_options());
  const auto r = run_test(w.db, "killed", batch_run_options(&ex));
  EXPECT_EQ(r.summary.succeeded, 2);
  for (const auto& run : load_test(w.db, "killed").runs) {
    EXPECT_EQ(run.status, RunStatus::done);
    EXPECT_EQ(run.attempts, 1);  // adopted, not run twice
  }
}

// A failing solver: the run is failed with the solver's own error line and the job id.
TEST_F(SlurmCluster, FailedJobReportsTheSolversError) {
  auto w = workspace("slurm-fail");
  create_test(w.db, batch_spec(w, "failing"));
  ::setenv("FAKE_FAIL", "a+080", 1);
  BatchExecutor ex({.program = w.solver}, slurm_options());
  const auto r = run_test(w.db, "failing", batch_run_options(&ex));
  ::unsetenv("FAKE_FAIL");
  EXPECT_EQ(r.summary.failed, 1);
  EXPECT_EQ(r.summary.succeeded, 1);
  for (const auto& run : load_test(w.db, "failing").runs)
    if (run.label.rfind("a+080", 0) == 0) {
      EXPECT_EQ(run.status, RunStatus::failed);
      EXPECT_NE(run.reason.find("exit code 3"), std::string::npos) << run.reason;
      EXPECT_NE(run.reason.find("fake failure"), std::string::npos) << run.reason;
      EXPECT_NE(run.reason.find("Slurm job"), std::string::npos) << run.reason;
    }
}

// `scancel` of one job from outside (no signal option: Slurm's own SIGTERM, then SIGKILL): reported
// as cancelled and resumable; the next run submits it again, continuing from its checkpoint.
TEST_F(SlurmCluster, JobCancelledFromOutsideIsResubmittedFromItsCheckpoint) {
  auto w = workspace("slurm-scancel");
  create_test(w.db, batch_spec(w, "outside"));
  // a solver that checkpoints when stopped: the fake one, slower, with a checkpoint file on SIGTERM
  const auto slow = w.dir / "bin" / "slow-flow";
  write_file_atomic(slow,
                    "#!/bin/sh\ntrap 'touch \"$3/checkpoint.bin\"; exit 130' TERM\nmkdir -p \"$3\"\n"
                    "case \" $* \" in *' --restart '*) ;; *) sleep 6 & wait $! ;; esac\n"
                    "exec '" +
                        w.solver.string() + "' \"$@\"\n");
  std::filesystem::permissions(slow, std::filesystem::perms::owner_all);
  std::thread outsider([&] {
    for (int i = 0; i < 200; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      try {
        const auto t = load_test(w.db, "outside");
        const auto h = parse_slurm_handle(t.runs[0].job);
        if (h &&
            std::filesystem::exists(std::filesystem::path(t.record.folder) / "runs" / t.runs[0].label / "solver.log")) {
          sh("scancel " + std::to_string(*h));
          return;
        }
      } catch (const Error&) {
      }
    }
  });
  BatchExecutor ex({.program = slow}, slurm_options());
  const auto first = run_test(w.db, "outside", batch_run_options(&ex));
  outsider.join();
  EXPECT_GE(first.summary.interrupted, 1);
  const auto after = load_test(w.db, "outside");
  EXPECT_EQ(after.runs[0].status, RunStatus::pending);
  EXPECT_NE(after.runs[0].reason.find("interrupted"), std::string::npos) << after.runs[0].reason;
  BatchExecutor again({.program = slow}, slurm_options());
  EXPECT_EQ(run_test(w.db, "outside", batch_run_options(&again)).summary.succeeded + first.summary.succeeded, 2);
  const auto log = slurp(std::filesystem::path(after.record.folder) / "runs" / after.runs[0].label / "solver.log");
  EXPECT_NE(log.find("--restart"), std::string::npos) << log;
  EXPECT_EQ(load_results(w.db, "outside").results.size(), 2u);
}

// The workspace configuration's [run] defaults: read, checked strictly (an unknown key names the
// file and line), absent file → built-in defaults.
TEST(RunDefaults, ReadFromTheWorkspaceConfiguration) {
  const auto dir = aero_test::scratch("run-defaults");
  EXPECT_EQ(read_run_defaults(dir / "fast.toml").backend, "local");
  write_file_atomic(
      dir / "fast.toml",
      "[run]\nbackend = \"ssh+slurm\"\nthreads = 8\npartition = \"compute\"\ntime = \"04:00:00\"\n"
      "sbatch_args = [\"--qos=long\", \"--mem=16G\"]\nhost = \"hpc-login\"\nremote_dir = \"/scratch/x\"\n");
  const auto d = read_run_defaults(dir / "fast.toml");
  EXPECT_EQ(d.backend, "ssh+slurm");
  EXPECT_EQ(d.threads, 8);
  EXPECT_EQ(d.batch.partition, "compute");
  EXPECT_EQ(d.batch.time_limit, "04:00:00");
  EXPECT_EQ(d.batch.sbatch_args, (std::vector<std::string>{"--qos=long", "--mem=16G"}));
  EXPECT_EQ(d.batch.host, "hpc-login");
  EXPECT_EQ(d.batch.remote_dir, "/scratch/x");
  write_file_atomic(dir / "fast.toml", "[run]\nbackend = \"slurm\"\npartiton = \"x\"\n");
  try {
    read_run_defaults(dir / "fast.toml");
    ADD_FAILURE() << "unknown key accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("fast.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("partiton"), std::string::npos) << m;
  }
  write_file_atomic(dir / "fast.toml", "[run]\nbackend = \"pbs\"\n");
  EXPECT_THROW(read_run_defaults(dir / "fast.toml"), InputError);
}
