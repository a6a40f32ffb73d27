#pragma once
// A real OpenSSH server on loopback for each test of a suite (TEST_F(SshHost, ...)):
// scripts/ssh/local_sshd.sh starts sshd with fresh keys in a scratch folder and puts an `ssh`
// wrapper (its ssh_config: host alias `fasttest`) first in PATH, so that the back ends' plain `ssh`
// and `rsync` reach it as they would reach a user's host. With `with_slurm()`, a single-node Slurm
// cluster too, whose SLURM_CONF the ssh sessions get (sshd SetEnv): the ssh+slurm back end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "slurm_cluster.hpp"

class SshHost : public ::testing::Test {
 protected:
  static void start(bool slurm) {
    dir_ = std::filesystem::temp_directory_path() / ("fast-ssh-host-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    const std::string src(FAST_SOURCE_DIR);
    std::string env;
    if (slurm) {
      const auto cluster = dir_ / "slurm";
      const int rc = aero_test::shell("bash '" + src + "/scripts/slurm/local_cluster.sh' start '" + cluster.string() +
                                      "' > '" + (dir_ / "slurm.log").string() + "' 2>&1");
      if (rc == 77) {
        skip_ = "Slurm or munge not installed (apt install slurm-wlm munge)";
        return;
      }
      ASSERT_EQ(rc, 0) << slurp(dir_ / "slurm.log");
      slurm_ = true;
      env = " SLURM_CONF=" + (cluster / "slurm.conf").string();
    }
    const int rc = aero_test::shell("bash '" + src + "/scripts/ssh/local_sshd.sh' start '" + (dir_ / "sshd").string() +
                                    "'" + env + " > '" + (dir_ / "sshd.log").string() + "' 2>&1");
    if (rc == 77) {
      skip_ =
          "sshd or rsync not installed (apt install openssh-server rsync; scripts/setup.sh does with "
          "FAST_TARGETS=all)";
      return;
    }
    ASSERT_EQ(rc, 0) << slurp(dir_ / "sshd.log");
    started_ = true;
    old_path_ = std::getenv("PATH") ? std::getenv("PATH") : "";
    ::setenv("PATH", ((dir_ / "sshd" / "bin").string() + ":" + old_path_).c_str(), 1);
  }
  static void SetUpTestSuite() { start(false); }
  static void TearDownTestSuite() {
    const std::string src(FAST_SOURCE_DIR);
    if (started_) {
      aero_test::shell("bash '" + src + "/scripts/ssh/local_sshd.sh' stop '" + (dir_ / "sshd").string() + "'");
      ::setenv("PATH", old_path_.c_str(), 1);
    }
    if (slurm_)
      aero_test::shell("bash '" + src + "/scripts/slurm/local_cluster.sh' stop '" + (dir_ / "slurm").string() + "'");
    started_ = slurm_ = false;
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
  }
  static std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static inline std::filesystem::path dir_;
  static inline std::string skip_, old_path_;
  static inline bool started_ = false, slurm_ = false;
};

// The same host with a Slurm cluster behind it.
class SshSlurmHost : public SshHost {
 protected:
  static void SetUpTestSuite() { start(true); }
};
