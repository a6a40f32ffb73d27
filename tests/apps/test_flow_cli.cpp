// Tests of the fast-flow executable as a user starts it: killed with kill -9 it restarts to an
// uninterrupted run's outputs. Several MPI ranks: test_flow_mpi_cli.cpp.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace fs = std::filesystem;

namespace {
// history.csv without its wall_s column (wall-clock time differs from run to run).
std::string history_without_wall(const fs::path& out) {
  std::ifstream in(out / "history.csv");
  std::string line, result;
  int wall = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (wall < 0) wall = static_cast<int>(std::find(cells.begin(), cells.end(), "wall_s") - cells.begin());
    for (int i = 0; i < static_cast<int>(cells.size()); ++i)
      if (i != wall) result += cells[static_cast<std::size_t>(i)] + ",";
    result += "\n";
  }
  return result;
}
}  // namespace

// kill -9 right after a checkpoint is in place (FAST_FAULT_KILL_AFTER, docs/reliability.md): the
// restarted run's history equals an uninterrupted run's row for row. It lost the rows since the
// previous table write while the checkpoint was written before the tables (found by
// bench/reliability/fault_campaign.py).
TEST(FlowCli, KilledRightAfterACheckpointRestartsWithEveryHistoryRow) {
  const fs::path dir = fs::temp_directory_path() / ("fast_test_flow_kill_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string args = std::string(FAST_SOURCE_DIR) +
                           "/examples/validation/tgv2d/case.toml --no-progress -q --set time.end_s=0.6 "
                           "--set output.checkpoint_every=5 --set output.vtk_interval_s=10 ";
  ASSERT_EQ(fast::test::run_cli(dir, FAST_FLOW_BINARY, args + "-o whole").code, 0);
  const auto killed = fast::test::run_cli(
      dir, "FAST_FAULT_KILL_AFTER=checkpoint.bin:3 " + std::string(FAST_FLOW_BINARY), args + "-o split");
  EXPECT_EQ(killed.code, 128 + 9) << "not killed: " << killed.err;  // the shell reports 128 + SIGKILL
  const auto resumed = fast::test::run_cli(dir, FAST_FLOW_BINARY, args + "-o split --restart");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(history_without_wall(dir / "split"), history_without_wall(dir / "whole"));
  EXPECT_EQ(fast::test::slurp(dir / "split" / "checkpoint.bin"), fast::test::slurp(dir / "whole" / "checkpoint.bin"));
  fs::remove_all(dir);
}
