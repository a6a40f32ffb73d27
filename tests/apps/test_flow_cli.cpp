// Tests of the fast-flow executable as a user starts it: under an MPI launcher with several ranks
// it refuses with a one-line error per rank (its outputs are one rank's so far) instead of letting every rank
// write the same folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli_runner.hpp"

namespace fs = std::filesystem;

TEST(FlowCli, SeveralMpiRanksAreRefused) {
  const fs::path dir = fs::temp_directory_path() / ("fast_test_flow_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string mpirun = std::string(MPIEXEC) + " --allow-run-as-root --oversubscribe -np 2 ";
  const auto r = fast::test::run_cli(
      dir, mpirun + FAST_FLOW_BINARY,
      std::string(FAST_SOURCE_DIR) + "/examples/validation/tgv2d/case.toml -o out --set time.max_steps=2");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("error: fast-flow started on 2 MPI ranks: expected 1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "a refused run wrote its output folder";
  fs::remove_all(dir);
}
