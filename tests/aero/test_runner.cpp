// The local executor and the job loop, with a fake solver script.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <thread>

#include "aero/runner.hpp"
#include "core/error.hpp"
#include "core/signals.hpp"
#include "shapes.hpp"

using namespace fast::aero;

namespace {
std::vector<Job> make_jobs(const std::filesystem::path& dir, int n) {
  std::vector<Job> jobs;
  for (int i = 0; i < n; ++i) {
    const auto run = dir / ("run" + std::to_string(i));
    std::filesystem::create_directories(run);
    std::ofstream(run / "case.toml")
        << "x_min = { type = \"inflow\", velocity_m_s = [10, 0, 0] }\ndensity_kg_m3 = 1.2\n";
    std::ofstream(run / "aero_run.json") << "{\n  \"area_m2\": 1.0\n}\n";
    jobs.push_back(Job{.id = i + 1,
                       .label = "run" + std::to_string(i),
                       .run_dir = run,
                       .case_file = "case.toml",
                       .output_dir = "output",
                       .threads = 2});
  }
  return jobs;
}
}  // namespace

TEST(Runner, RunsAllJobsConcurrentlyAndRecordsFailures) {
  auto dir = aero_test::scratch("runner1");
  auto solver = aero_test::write_fake_solver(dir / "bin", 1.0);
  ::setenv("FAKE_SLEEP", "1.0", 1);
  ::setenv("FAKE_FAIL", "run2", 1);
  LocalExecutor ex({solver, {}}, 2);
  auto jobs = make_jobs(dir, 4);
  std::map<std::int64_t, JobResult> results;
  int started = 0;
  RunnerCallbacks cb;
  cb.on_start = [&](const Job&) { ++started; };
  cb.on_finish = [&](const Job& j, const JobResult& r) { results[j.id] = r; };
  const auto t0 = std::chrono::steady_clock::now();
  auto sum = run_jobs(ex, jobs, cb, {.report_interval_s = 0.1, .poll_s = 0.05});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ::unsetenv("FAKE_SLEEP");
  ::unsetenv("FAKE_FAIL");
  EXPECT_EQ(started, 4);
  EXPECT_EQ(sum.succeeded, 3);
  EXPECT_EQ(sum.failed, 1);
  EXPECT_FALSE(results[3].succeeded);
  EXPECT_EQ(results[3].exit_code, 3);
  EXPECT_NE(results[3].reason.find("fake failure in run2"), std::string::npos) << results[3].reason;
  EXPECT_TRUE(std::filesystem::exists(dir / "run0" / "output" / "forces.csv"));
  // Three 1 s runs (and one failing at once) two at a time take about 2 s, not 3 s.
  EXPECT_LT(wall, 2.7);
  // OMP_NUM_THREADS reaches the solver: the log of a run shows the fake solver ran in its folder.
  std::ifstream log(dir / "run1" / "solver.log");
  std::string first;
  std::getline(log, first);
  EXPECT_EQ(first, "fake-flow in run1");
}

TEST(Runner, StopRequestInterruptsRunningJobsAndStartsNoMore) {
  auto dir = aero_test::scratch("runner2");
  auto solver = aero_test::write_fake_solver(dir / "bin", 1.0);
  ::setenv("FAKE_SLEEP", "5", 1);
  LocalExecutor ex({solver, {}}, 2);
  auto jobs = make_jobs(dir, 5);
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    fast::request_stop();
  });
  std::vector<JobResult> finished;
  RunnerCallbacks cb;
  cb.on_finish = [&](const Job&, const JobResult& r) { finished.push_back(r); };
  auto sum = run_jobs(ex, jobs, cb, {.report_interval_s = 10, .poll_s = 0.05});
  stopper.join();
  fast::clear_stop_request();
  ::unsetenv("FAKE_SLEEP");
  EXPECT_EQ(sum.interrupted, 2);
  EXPECT_EQ(sum.not_started, 3);
  EXPECT_EQ(sum.succeeded, 0);
  EXPECT_LT(sum.wall_s, 3.0);  // the 5 s runs were stopped
  for (const auto& r : finished) EXPECT_TRUE(r.interrupted);
}

// The caller's stop hook (fast gui's cancel) stops like Ctrl-C, without the global stop flag.
TEST(Runner, StopHookInterruptsRunningJobsAndStartsNoMore) {
  auto dir = aero_test::scratch("runner-hook");
  auto solver = aero_test::write_fake_solver(dir / "bin", 1.0);
  ::setenv("FAKE_SLEEP", "5", 1);
  LocalExecutor ex({solver, {}}, 1);
  auto jobs = make_jobs(dir, 3);
  std::atomic<bool> cancel{false};
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    cancel = true;
  });
  RunnerOptions o{.report_interval_s = 10, .poll_s = 0.05};
  o.stop = [&] { return cancel.load(); };
  auto sum = run_jobs(ex, jobs, {}, o);
  canceller.join();
  ::unsetenv("FAKE_SLEEP");
  EXPECT_FALSE(fast::stop_requested());
  EXPECT_EQ(sum.interrupted, 1);
  EXPECT_EQ(sum.not_started, 2);
  EXPECT_EQ(sum.succeeded, 0);
  EXPECT_LT(sum.wall_s, 3.0);  // the 5 s run was stopped
}

// The progress callback sees the start and the end of every job; the fraction done never decreases
// and ends at 1.
TEST(Runner, ProgressIsReportedAtEveryStartAndEnd) {
  auto dir = aero_test::scratch("runner-progress");
  auto solver = aero_test::write_fake_solver(dir / "bin", 1.0);
  LocalExecutor ex({solver, {}}, 1);
  auto jobs = make_jobs(dir, 3);
  std::vector<double> fractions;
  std::vector<int> done;
  std::size_t most_running = 0;
  RunnerOptions o{.report_interval_s = 10, .poll_s = 0.05};
  o.on_progress = [&](const RunnerProgress& p) {
    EXPECT_EQ(p.total, 3);
    fractions.push_back(p.fraction());
    done.push_back(p.succeeded);
    most_running = std::max(most_running, p.running ? p.running->size() : 0);
  };
  auto sum = run_jobs(ex, jobs, {}, o);
  EXPECT_EQ(sum.succeeded, 3);
  ASSERT_GE(fractions.size(), 7u);  // before anything, 3 starts, 3 ends
  EXPECT_DOUBLE_EQ(fractions.front(), 0.0);
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  for (std::size_t k = 1; k < fractions.size(); ++k) EXPECT_GE(fractions[k], fractions[k - 1]);
  EXPECT_EQ(done.back(), 3);
  EXPECT_EQ(most_running, 1u);  // one slot
}

TEST(Runner, MissingSolverAndProgressText) {
  EXPECT_THROW(LocalExecutor({"/nonexistent/fast-flow", {}}, 1), fast::RuntimeError);
  EXPECT_THROW(LocalExecutor({"sh", {}}, 0), fast::InputError);
  EXPECT_TRUE(find_program("sh").has_value());
  // One run half done after 10 s (ETA 10 s), 2 of 4 done after 40 s: 2.5 of 4 in 40 s → 24 s left.
  const std::string s = progress_text(4, 2, 0, {{"a+090.0_b+000.0", 10.0, 0.5}}, 40.0, 0.0);
  EXPECT_NE(s.find("2/4 runs done"), std::string::npos) << s;
  EXPECT_NE(s.find("50% ETA 0:10"), std::string::npos) << s;
  EXPECT_NE(s.find("test ETA 0:24"), std::string::npos) << s;
}

namespace {
// An executor that records the threads each job is started with; jobs end in the order they
// started, one per wait_one().
class RecordingExecutor final : public Executor {
 public:
  explicit RecordingExecutor(int slots) : slots_(slots) {}
  std::string name() const override { return "recording"; }
  int slots() const override { return slots_; }
  std::size_t running() const override { return running_.size(); }
  void start(const Job& job) override {
    threads[job.id] = job.threads;
    running_.push_back(job.id);
    in_use += job.threads;
    peak_in_use = std::max(peak_in_use, in_use);
  }
  std::optional<JobResult> wait_one(double) override {
    if (running_.empty()) return std::nullopt;
    const std::int64_t id = running_.front();
    running_.erase(running_.begin());
    in_use -= threads[id];
    return JobResult{.id = id, .succeeded = true, .exit_code = 0};
  }
  void interrupt_all() override {}
  std::map<std::int64_t, int> threads;
  int in_use = 0, peak_in_use = 0;

 private:
  int slots_;
  std::vector<std::int64_t> running_;
};
}  // namespace

// A run alone (fewer runs left than slots) gets the threads of the idle slots: all of them.
TEST(Runner, ALoneRunGetsTheThreadsOfTheIdleSlots) {
  auto dir = aero_test::scratch("runner-threads");
  RecordingExecutor ex(3);
  auto one = make_jobs(dir, 1);  // 2 threads per run
  EXPECT_EQ(run_jobs(ex, one, {}, {.poll_s = 0.001}).succeeded, 1);
  EXPECT_EQ(ex.threads.at(1), 3 * 2);  // 3 slots × 2 threads
}

// Two runs for four slots of 2 threads: the 8 threads are shared (6 + 2), never more than 8 in use;
// with as many runs as slots, each keeps its own 2.
TEST(Runner, FewerRunsThanSlotsShareTheIdleThreads) {
  auto dir = aero_test::scratch("runner-threads2");
  RecordingExecutor ex(4);
  auto two = make_jobs(dir, 2);
  EXPECT_EQ(run_jobs(ex, two, {}, {.poll_s = 0.001}).succeeded, 2);
  EXPECT_EQ(ex.threads.at(1) + ex.threads.at(2), 8);
  EXPECT_EQ(ex.threads.at(2), 2);
  EXPECT_LE(ex.peak_in_use, 8);
  RecordingExecutor full(4);
  auto four = make_jobs(dir, 4);
  EXPECT_EQ(run_jobs(full, four, {}, {.poll_s = 0.001}).succeeded, 4);
  for (const auto& [id, n] : full.threads) EXPECT_EQ(n, 2) << id;
}

namespace {
// A fake solver for MPI launches: each rank writes rank.<r> (its rank and the world size), then
// sleeps FAKE_SLEEP s; SIGTERM makes it write stopped.<r> and exit 130, as fast-flow's ranks do.
std::filesystem::path write_fake_rank(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const auto p = dir / "fake-rank";
  std::ofstream(p) << "#!/bin/sh\n"
                   << "r=$OMPI_COMM_WORLD_RANK\n"
                   << "trap 'echo $r > stopped.$r; exit 130' TERM\n"
                   << "echo \"$r $OMPI_COMM_WORLD_SIZE $OMP_NUM_THREADS $*\" > rank.$r\n"
                   << "sleep \"${FAKE_SLEEP:-0}\" & wait $!\n";
  std::filesystem::permissions(p, std::filesystem::perms::owner_all);
  return p;
}
const std::vector<std::string> test_mpiexec{"mpirun", "--allow-run-as-root", "--oversubscribe"};
}  // namespace

// --ranks 3: the launcher starts three ranks in the run folder, each with the job's threads and the
// solver's arguments; the job ends as one.
TEST(Runner, RanksRunThroughTheMpiLauncher) {
  if (!find_program("mpirun")) GTEST_SKIP() << "no mpirun";
  auto dir = aero_test::scratch("runner-ranks");
  LocalExecutor ex({write_fake_rank(dir / "bin"), {}, 3, test_mpiexec}, 1);
  auto jobs = make_jobs(dir, 1);
  const auto sum = run_jobs(ex, jobs, {}, {.report_interval_s = 10, .poll_s = 0.05});
  EXPECT_EQ(sum.succeeded, 1);
  for (int r = 0; r < 3; ++r) {
    std::ifstream in(dir / "run0" / ("rank." + std::to_string(r)));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, std::to_string(r) + " 3 2 case.toml -o output") << "rank " << r;
  }
}

// A stop reaches the ranks themselves (not only the launcher): every rank takes its SIGTERM and
// exits 130, and the job is interrupted, not failed.
TEST(Runner, StopReachesEveryRank) {
  if (!find_program("mpirun")) GTEST_SKIP() << "no mpirun";
  auto dir = aero_test::scratch("runner-ranks-stop");
  ::setenv("FAKE_SLEEP", "30", 1);
  LocalExecutor ex({write_fake_rank(dir / "bin"), {}, 2, test_mpiexec}, 1);
  ex.set_kill_timeout(20);
  auto jobs = make_jobs(dir, 1);
  std::thread stopper([&] {
    for (int i = 0; i < 200 && !std::filesystem::exists(dir / "run0" / "rank.1"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    fast::request_stop();
  });
  const auto sum = run_jobs(ex, jobs, {}, {.report_interval_s = 10, .poll_s = 0.05});
  stopper.join();
  fast::clear_stop_request();
  ::unsetenv("FAKE_SLEEP");
  EXPECT_EQ(sum.interrupted, 1);
  EXPECT_LT(sum.wall_s, 15.0);  // not the 30 s sleep, nor the kill timeout
  for (int r = 0; r < 2; ++r)
    EXPECT_TRUE(std::filesystem::exists(dir / "run0" / ("stopped." + std::to_string(r)))) << "rank " << r;
}

TEST(Runner, BadRanksAndLauncher) {
  auto dir = aero_test::scratch("runner-ranks-bad");
  const auto solver = write_fake_rank(dir / "bin");
  EXPECT_THROW(LocalExecutor({solver, {}, 0, test_mpiexec}, 1), fast::InputError);
  EXPECT_THROW(LocalExecutor({solver, {}, 2, {"/nonexistent/mpirun"}}, 1), fast::RuntimeError);
  EXPECT_NO_THROW(LocalExecutor({solver, {}, 1, {"/nonexistent/mpirun"}}, 1));  // one rank: no launcher
  EXPECT_EQ(split_mpiexec("  mpirun   --oversubscribe ", "k"), (std::vector<std::string>{"mpirun", "--oversubscribe"}));
  EXPECT_THROW(split_mpiexec("   ", "run.mpiexec"), fast::InputError);
}
