#pragma once
// A real single-node Slurm cluster on loopback for each test of a suite (TEST_F(SlurmCluster, ...)):
// scripts/slurm/local_cluster.sh starts munged, slurmctld and slurmd in a scratch folder and the
// fixture points SLURM_CONF at it; the tests skip, saying why, where Slurm is not installed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace aero_test {

inline int shell(const std::string& cmd) {
  const int s = std::system(cmd.c_str());
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

}  // namespace aero_test

class SlurmCluster : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::filesystem::temp_directory_path() / ("fast-slurm-cluster-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    const int rc = aero_test::shell("bash '" + script() + "' start '" + dir_.string() + "' > '" +
                                    (dir_ / "start.log").string() + "' 2>&1");
    if (rc == 77) {
      skip_ = "Slurm or munge not installed (apt install slurm-wlm munge; scripts/setup.sh does with FAST_TARGETS=all)";
      return;
    }
    std::ifstream log(dir_ / "start.log");
    ASSERT_EQ(rc, 0) << std::string(std::istreambuf_iterator<char>(log), std::istreambuf_iterator<char>());
    ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
    started_ = true;
  }
  static void TearDownTestSuite() {
    if (started_) aero_test::shell("bash '" + script() + "' stop '" + dir_.string() + "'");
    ::unsetenv("SLURM_CONF");
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
  }
  static std::string script() { return std::string(FAST_SOURCE_DIR) + "/scripts/slurm/local_cluster.sh"; }
  static inline std::filesystem::path dir_;
  static inline std::string skip_;
  static inline bool started_ = false;
};
