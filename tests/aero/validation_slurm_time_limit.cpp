// A Slurm job that reaches its time limit (--time=1: one minute): Slurm sends SIGUSR1 before the
// limit, the job script stops the solver (it checkpoints) and requeues the job, Slurm starts it
// again (about 2.5 minutes later on this cluster: the requeued job waits for its BeginTime), and
// it continues from the checkpoint — one job id, one attempt, the coefficients of an uninterrupted
// run. Minutes of waiting, hence the validation label.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "aero/aero_test.hpp"
#include "aero/batch.hpp"
#include "core/atomic_file.hpp"
#include "shapes.hpp"
#include "slurm_cluster.hpp"

using namespace fast;
using namespace fast::aero;

TEST_F(SlurmCluster, TimeLimitCheckpointsRequeuesAndContinues) {
  const auto dir = aero_test::scratch("slurm-time-limit");
  const auto db = dir / "fast.db";
  const auto config = aero_test::write_configuration(dir / "config");
  const auto solver = aero_test::write_fake_solver(dir / "bin", 1.1);
  // longer than the limit unless it continues from a checkpoint; SIGTERM writes the checkpoint
  const auto slow = dir / "bin" / "slow-flow";
  write_file_atomic(slow,
                    "#!/bin/sh\ntrap 'touch \"$3/checkpoint.bin\"; exit 130' TERM\nmkdir -p \"$3\"\n"
                    "case \" $* \" in *' --restart '*) ;; *) sleep 300 & wait $! ;; esac\n"
                    "exec '" +
                        solver.string() + "' \"$@\"\n");
  std::filesystem::permissions(slow, std::filesystem::perms::owner_all);
  for (const std::string name : {"limited", "plain"}) {
    TestSpec s;
    s.name = name;
    s.manikin = config.string();
    s.alpha = "90";
    s.airspeed_m_s = 40;
    s.reynolds = 1e5;
    create_test(db, s);
  }
  BatchOptions o;
  o.time_limit = "1";
  o.grace_s = 58;
  o.poll_s = 1;
  BatchExecutor ex({.program = slow}, o);
  RunOptions ro;
  ro.executor = &ex;
  ro.runner.poll_s = 0.2;
  const auto r = run_test(db, "limited", ro);
  EXPECT_EQ(r.summary.succeeded, 1);
  const auto t = load_test(db, "limited");
  ASSERT_EQ(t.runs.size(), 1u);
  EXPECT_EQ(t.runs[0].status, RunStatus::done);
  EXPECT_EQ(t.runs[0].attempts, 1);
  const auto folder = std::filesystem::path(t.record.folder) / "runs" / t.runs[0].label;
  std::ifstream in(folder / "solver.log");
  const std::string log{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_NE(log.find("time limit near: checkpointed, requeued"), std::string::npos) << log;
  EXPECT_NE(log.find("--restart"), std::string::npos) << log;
  RunOptions local;
  local.solver.program = solver;
  run_test(db, "plain", local);
  const auto a = load_results(db, "limited"), b = load_results(db, "plain");
  ASSERT_EQ(a.results.size(), 1u);
  ASSERT_EQ(b.results.size(), 1u);
  for (std::size_t c = 0; c < 9; ++c) EXPECT_EQ(a.results.begin()->second.mean[c], b.results.begin()->second.mean[c]);
}
