// `fast aero test run --backend slurm [--detach]`, `status`, `wait`, `cancel` as a user runs them,
// against a real single-node Slurm cluster on loopback (tests/aero/slurm_cluster.hpp) and the fake
// flow solver of tests/aero/shapes.hpp.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "../aero/shapes.hpp"
#include "../aero/slurm_cluster.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

fast::test::CliResult run(const fs::path& dir, const std::string& args) {
  return fast::test::run_cli(dir, FAST_BINARY, "--db fast.db " + args);
}

}  // namespace

TEST_F(SlurmCluster, CliDetachStatusWaitCancel) {
  const fs::path dir = aero_test::scratch("slurm-cli");
  aero_test::write_configuration(dir / "config");
  const fs::path solver = aero_test::write_fake_solver(dir / "bin", 1.1);
  auto r =
      run(dir, "aero test create t --manikin config/configuration.toml --alpha 80,100 --beta 0 --speed 40 --re 1e5");
  ASSERT_EQ(r.code, 0) << r.err;
  // submit and return at once: the runs are Slurm jobs, recorded by id; the back end from the
  // workspace configuration beside the database
  std::ofstream(dir / "fast.toml") << "[run]\nbackend = \"slurm\"\nmax_jobs = 4\n";
  ::setenv("FAKE_SLEEP", "1", 1);
  r = run(dir, "aero test run t --detach --solver " + solver.string());
  ::unsetenv("FAKE_SLEEP");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 batch job(s) submitted"), std::string::npos) << r.out;
  r = run(dir, "aero test status t");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("slurm:"), std::string::npos) << r.out;
  // a local run does not start what Slurm holds
  r = run(dir, "aero test run t --backend local --solver " + solver.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("fast aero test cancel t"), std::string::npos) << r.err;
  // wait: both jobs end and are imported; status then shows them done
  r = run(dir, "aero test wait t");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 run(s) done"), std::string::npos) << r.out;
  r = run(dir, "aero test status t");
  EXPECT_NE(r.out.find("2 done, 0 running"), std::string::npos) << r.out;
  // cancel: the solvers stop and checkpoint; the runs are pending again; `run` completes them
  r = run(dir, "aero test create u --manikin config/configuration.toml --alpha 80,100 --beta 0 --speed 40 --re 1e5");
  ASSERT_EQ(r.code, 0) << r.err;
  ::setenv("FAKE_SLEEP", "30", 1);
  r = run(dir, "aero test run u --backend slurm --detach --solver " + solver.string());
  ::unsetenv("FAKE_SLEEP");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(dir, "aero test cancel u");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("asked 2 slurm job(s) to stop"), std::string::npos) << r.out;
  r = run(dir, "aero test wait u");
  EXPECT_EQ(r.code, 1) << r.err;  // runs remain
  EXPECT_NE(r.err.find("2 interrupted"), std::string::npos) << r.err;
  r = run(dir, "aero test run u --backend slurm --solver " + solver.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(dir, "aero test status u");
  EXPECT_NE(r.out.find("2 done, 0 running"), std::string::npos) << r.out;
  // bad options: one line, exit 2
  r = run(dir, "aero test run u --backend pbs");
  EXPECT_EQ(r.code, 2) << r.err;
  std::ofstream(dir / "fast.toml") << "[run]\nbackend = \"slurm\"\nmax_job = 4\n";  // misspelt
  r = run(dir, "aero test run u --solver " + solver.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("fast.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("max_job"), std::string::npos) << r.err;
  fs::remove(dir / "fast.toml");
  r = run(dir, "aero test run u --detach --solver " + solver.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--detach needs a batch back end"), std::string::npos) << r.err;
}
