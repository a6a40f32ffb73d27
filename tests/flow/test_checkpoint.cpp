// Checkpoints: exact round trip of the state; a truncated, corrupt (checksum) or foreign file is an
// InputError and leaves the state unchanged; stale temporaries of killed writers are removed.
#include "flow/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

using namespace fast::flow;
namespace fs = std::filesystem;

namespace {
Grid grid(int n) {
  std::array<Axis, 3> ax;
  for (int d = 0; d < 3; ++d) {
    AxisSpec s;
    s.min = 0;
    s.max = 1;
    s.cells = n + d;
    ax[d] = build_axis(s, true, "grid");
  }
  return Grid(ax);
}
}  // namespace

TEST(Checkpoint, RoundTripIsExactAndErrorsLeaveTheStateAlone) {
  const fs::path file = fs::temp_directory_path() / "fast_flow_test_checkpoint.bin";
  FlowSolver a(grid(4), BoundarySet{}, SolverSettings{});
  double x = 0.1;
  for (int c = 0; c < 3; ++c)
    for (double& v : a.state().u[c].storage()) v = (x = std::fmod(x * 7.31 + 0.123, 1.0)) - 0.5;
  for (double& v : a.state().p.storage()) v = (x = std::fmod(x * 3.77 + 0.5, 1.0));
  a.state().time = 1.25;
  a.state().step = 42;
  a.state().dt = 0.01;
  write_checkpoint(file, a);

  FlowSolver b(grid(4), BoundarySet{}, SolverSettings{});
  read_checkpoint(file, b);
  EXPECT_EQ(b.state().step, 42);
  EXPECT_EQ(b.state().time, 1.25);
  for (int c = 0; c < 3; ++c)
    EXPECT_TRUE(std::equal(a.state().u[c].storage().begin(), a.state().u[c].storage().end(),
                           b.state().u[c].storage().begin()));

  // another grid
  FlowSolver other(grid(5), BoundarySet{}, SolverSettings{});
  EXPECT_THROW(read_checkpoint(file, other), fast::InputError);
  // a truncated file: error, state unchanged
  std::string bytes = fast::read_file(file);
  fast::write_file_atomic(file, bytes.substr(0, bytes.size() - 16));
  FlowSolver c(grid(4), BoundarySet{}, SolverSettings{});
  EXPECT_THROW(read_checkpoint(file, c), fast::InputError);
  EXPECT_EQ(c.state().step, 0);
  EXPECT_EQ(c.state().u[0](1, 1, 1), 0.0);
  // not a checkpoint
  fast::write_file_atomic(file, "hello");
  EXPECT_THROW(check_checkpoint(file, c), fast::InputError);
  fs::remove(file);
}

namespace {
// A checkpoint of a 4 x 5 x 6 solver with non-zero velocities, written to `file`.
void write_filled(const fs::path& file) {
  FlowSolver a(grid(4), BoundarySet{}, SolverSettings{});
  double x = 0.3;
  for (int c = 0; c < 3; ++c)
    for (double& v : a.state().u[c].storage()) v = (x = std::fmod(x * 7.31 + 0.123, 1.0)) - 0.5;
  a.state().step = 7;
  write_checkpoint(file, a);
}
std::string message_of_read(const fs::path& file) {
  FlowSolver b(grid(4), BoundarySet{}, SolverSettings{});
  try {
    read_checkpoint(file, b);
  } catch (const fast::InputError& e) {
    EXPECT_EQ(b.state().step, 0);  // nothing changed
    return e.what();
  }
  return "";
}
}  // namespace

// One flipped bit anywhere in the fields, a truncated file, or bytes appended: refused, naming the
// file, the state untouched.
TEST(Checkpoint, ChecksumRefusesAFlippedBitAndTruncation) {
  const fs::path file = fs::temp_directory_path() / ("fast_flow_test_checksum_" + std::to_string(::getpid()) + ".bin");
  write_filled(file);
  const std::string good = fast::read_file(file);
  EXPECT_EQ(message_of_read(file), "");  // the intact file reads
  const std::string expected = file.string() + ": expected a fast-flow checkpoint of this case's grid "
                                               "(checksum mismatch: the file is corrupt or truncated)";
  // one bit of a velocity value, in the middle of the payload
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  fast::write_file_atomic(file, flipped);
  EXPECT_EQ(message_of_read(file), expected);
  // the last byte (the statistics flag)
  flipped = good;
  flipped.back() ^= 0x01;
  fast::write_file_atomic(file, flipped);
  EXPECT_EQ(message_of_read(file), expected);
  // truncated by one value, and one byte appended
  fast::write_file_atomic(file, good.substr(0, good.size() - 8));
  EXPECT_EQ(message_of_read(file), expected);
  fast::write_file_atomic(file, good + "x");
  EXPECT_EQ(message_of_read(file), expected);
  fs::remove(file);
}

// A writer killed before its commit leaves "<file>.tmp.<pid>"; the next checkpoint written in that
// folder removes it when its process is dead and it is not being written (older than a minute),
// and keeps the temporaries of live processes and fresh ones.
TEST(Checkpoint, StaleTemporariesOfDeadWritersAreRemoved) {
  const fs::path dir = fs::temp_directory_path() / ("fast_flow_test_stale_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const pid_t dead = ::fork();
  ASSERT_GE(dead, 0);
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  auto make = [&](const std::string& name, bool old) {
    std::ofstream(dir / name) << std::string(1000, 'x');
    if (old) fs::last_write_time(dir / name, fs::file_time_type::clock::now() - std::chrono::hours(1));
    return dir / name;
  };
  const auto stale = make("checkpoint.bin.tmp." + std::to_string(dead), true);
  const auto fresh = make("fields.vtr.tmp." + std::to_string(dead), false);
  const auto live = make("checkpoint.bin.tmp." + std::to_string(::getppid()), true);
  const auto other = make("notes.tmp.txt", true);
  write_filled(dir / "checkpoint.bin");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(fresh));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(dir / "checkpoint.bin"));
  fs::remove_all(dir);
}
