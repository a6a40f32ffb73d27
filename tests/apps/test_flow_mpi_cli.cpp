// fast-flow on several MPI ranks as a user starts it (mpirun -np N fast-flow case.toml), against the
// independent one-rank run of the same case (no mpirun): a periodic 3-D Taylor–Green vortex and a
// channel between walls on a stretched grid, on 1, 2 and 4 ranks; checkpoints written on 2 ranks
// restarted on 1 and 4 (and on 1 restarted on 2); the fields as .pvtr pieces (a sphere with LES and
// statistics on 3 ranks); SIGTERM to one rank mid-run, then --restart; bad input and unsupported
// cases refused with one line before anything is written.
//
// Tolerance: the runs on several ranks use the pencil pressure solver and sum the reductions
// (kinetic energy, Courant number) in another order than the one-rank run, so they agree to
// round-off, not bit for bit: 1e-12 relative (with a 1e-13 floor for values that are round-off
// themselves, the divergence) after 20 steps, the bound of the solver's own MPI test
// (tests/flow/mpi_solver.cpp). A restart on the rank count that wrote the checkpoint continues bit
// for bit.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using fast::test::run_cli;
using fast::test::slurp;

namespace {

constexpr double tolerance = 1e-12;
constexpr double floor_abs = 1e-13;

// A fresh folder for one test.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fast_test_flow_mpi_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The command line that starts fast-flow on `ranks` ranks (1: no mpirun, the reference run).
std::string launcher(int ranks) {
  const std::string env = "OMP_NUM_THREADS=1 ";
  if (ranks == 1) return env + FAST_FLOW_BINARY;
  return env + MPIEXEC + " --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " " + FAST_FLOW_BINARY;
}

fast::test::CliResult run_flow(const fs::path& dir, int ranks, const std::string& args) {
  return run_cli(dir, launcher(ranks), "case.toml --no-progress -q " + args);
}

// The 3-D Taylor–Green vortex in a (2 pi)^3 periodic box, 16 x 12 x 8 cells, with a point probe and
// a line probe through all blocks.
const char* taylor_green = R"(
[case]
name = "tgv"
[fluid]
nu_m2_s = 0.02
[grid.x]
min_m = 0.0
max_m = 6.283185307179586
cells = 16
[grid.y]
min_m = 0.0
max_m = 6.283185307179586
cells = 12
[grid.z]
min_m = 0.0
max_m = 6.283185307179586
cells = 8
[boundary.x_min]
type = "periodic"
[boundary.x_max]
type = "periodic"
[boundary.y_min]
type = "periodic"
[boundary.y_max]
type = "periodic"
[boundary.z_min]
type = "periodic"
[boundary.z_max]
type = "periodic"
[initial]
type = "taylor_green"
amplitude_m_s = 1.0
length_m = 1.0
dimensions = 3
noise_m_s = 0.05
[time]
end_s = 100.0
max_steps = 20
[output]
probe_every = 4
vtk_interval_s = 0.5
[[probe]]
name = "point"
point_m = [1.0, 3.2, 4.7]
[[probe]]
name = "line"
start_m = [0.1, 0.2, 0.3]
end_m = [6.1, 6.0, 5.9]
points = 9
)";

// A channel between walls at y = 0 and 2 (clustered, stretched across), periodic x and z, driven
// by a body force from a noisy uniform start.
const char* channel = R"(
[case]
name = "channel"
[fluid]
nu_m2_s = 0.01
body_force_m_s2 = [0.05, 0.0, 0.0]
[grid.x]
min_m = 0.0
max_m = 4.0
cells = 12
[grid.y]
type = "clustered"
min_m = 0.0
max_m = 2.0
refine_min_m = 0.8
refine_max_m = 1.2
spacing_m = 0.1
growth = 1.05
[grid.z]
min_m = 0.0
max_m = 2.0
cells = 8
[boundary.x_min]
type = "periodic"
[boundary.x_max]
type = "periodic"
[boundary.y_min]
type = "wall"
[boundary.y_max]
type = "wall"
[boundary.z_min]
type = "periodic"
[boundary.z_max]
type = "periodic"
[initial]
type = "uniform"
velocity_m_s = [1.0, 0.0, 0.0]
noise_m_s = 0.1
[time]
end_s = 100.0
max_steps = 20
[output]
probe_every = 5
vtk = false
[[probe]]
name = "wall"
start_m = [2.0, 0.0, 0.3]
end_m = [2.0, 2.0, 1.7]
points = 7
)";

void write_case(const fs::path& dir, const std::string& text) {
  std::ofstream(dir / "case.toml") << text;
}

struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

Csv read_csv(const fs::path& file) {
  Csv t;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (t.columns.empty()) {
      t.columns = cells;
      continue;
    }
    std::vector<double> row;
    for (const auto& c : cells) row.push_back(std::stod(c));
    t.rows.push_back(row);
  }
  return t;
}

bool close(double a, double b) {
  return std::abs(a - b) <= tolerance * std::max(std::abs(a), std::abs(b)) + floor_abs;
}

// Every row and column of two tables agree to round-off (wall_s, the wall clock, excepted).
void expect_tables_close(const fs::path& a, const fs::path& b) {
  const Csv x = read_csv(a), y = read_csv(b);
  ASSERT_EQ(x.columns, y.columns) << a << " vs " << b;
  ASSERT_EQ(x.rows.size(), y.rows.size()) << a << " vs " << b;
  ASSERT_FALSE(x.rows.empty()) << a;
  for (std::size_t r = 0; r < x.rows.size(); ++r)
    for (std::size_t c = 0; c < x.columns.size(); ++c) {
      if (x.columns[c] == "wall_s") continue;
      EXPECT_TRUE(close(x.rows[r][c], y.rows[r][c]))
          << a << " row " << r << " " << x.columns[c] << ": " << x.rows[r][c] << " vs " << y.rows[r][c];
    }
}

// The state of a checkpoint (docs: src/flow/checkpoint.hpp): step, time and the stored values of
// u, v, w, p, ghosts included.
struct State {
  std::int64_t step = -1;
  double time = 0;
  std::vector<double> values;
};

State read_state(const fs::path& file) {
  const std::string bytes = slurp(file);
  State s;
  std::size_t at = 8 + 4 + 8;  // magic, version, checksum
  std::int32_t n[4];
  std::memcpy(n, bytes.data() + at, sizeof n);
  at += sizeof n;
  at += 8 * static_cast<std::size_t>(n[0] + n[1] + n[2] + 3);  // face coordinates
  std::memcpy(&s.step, bytes.data() + at, 8);
  std::memcpy(&s.time, bytes.data() + at + 8, 8);
  at += 24;
  const std::size_t count = 4 * static_cast<std::size_t>((n[0] + 2 * n[3]) * (n[1] + 2 * n[3]) * (n[2] + 2 * n[3]));
  if (bytes.size() < at + 8 * count) return s;
  s.values.resize(count);
  std::memcpy(s.values.data(), bytes.data() + at, 8 * count);
  return s;
}

void expect_states_close(const fs::path& a, const fs::path& b) {
  const State x = read_state(a), y = read_state(b);
  ASSERT_FALSE(x.values.empty()) << a;
  ASSERT_EQ(x.values.size(), y.values.size());
  EXPECT_EQ(x.step, y.step);
  EXPECT_TRUE(close(x.time, y.time)) << x.time << " vs " << y.time;
  double worst = 0;
  for (std::size_t i = 0; i < x.values.size(); ++i) worst = std::max(worst, std::abs(x.values[i] - y.values[i]));
  EXPECT_LE(worst, tolerance) << a << " vs " << b;
}

// fast-flow on 2 ranks, each under a shell that records its own exit code (rc.<rank>), with mpirun
// told not to kill the job at the first non-zero exit (a rank left waiting hangs the test). env:
// variables set for the ranks.
fast::test::CliResult run_two_ranks_recording(const fs::path& dir, const std::string& env, const std::string& args) {
  return run_cli(dir,
                 "OMP_NUM_THREADS=1 " + env + " " + MPIEXEC +
                     " --allow-run-as-root --oversubscribe --mca orte_abort_on_non_zero_status 0 -np 2 "
                     "sh -c '\"$0\" \"$@\"; echo $? > rc.$OMPI_COMM_WORLD_RANK' " +
                     FAST_FLOW_BINARY,
                 args);
}

// Lines of the error stream that are the program's errors ("error: ...").
int error_lines(const std::string& err) {
  int n = 0;
  std::stringstream ss(err);
  for (std::string line; std::getline(ss, line);)
    if (line.rfind("error: ", 0) == 0) ++n;
  return n;
}

// A raw appended VTK rectilinear grid (flow/vtk_writer.hpp) read back: its piece extent (cells
// from, cells count per direction) and every Float32 cell array by name.
struct Vtr {
  std::array<int, 3> whole{}, from{}, cells{};
  std::map<std::string, std::vector<float>> arrays;
  std::map<std::string, int> components;
};

std::array<int, 6> extent_after(const std::string& text, const std::string& key) {
  std::array<int, 6> e{};
  const auto at = text.find(key + "=\"");
  EXPECT_NE(at, std::string::npos) << key;
  if (at == std::string::npos) return e;
  std::stringstream ss(text.substr(at + key.size() + 2));
  for (int& v : e) ss >> v;
  return e;
}

Vtr read_vtr(const fs::path& file) {
  const std::string text = slurp(file);
  Vtr v;
  const auto w = extent_after(text, "WholeExtent"), p = extent_after(text, "<Piece Extent");
  for (int d = 0; d < 3; ++d) {
    v.whole[d] = w[2 * d + 1] - w[2 * d];
    v.from[d] = p[2 * d];
    v.cells[d] = p[2 * d + 1] - p[2 * d];
  }
  const auto data = text.find("<AppendedData");
  const std::size_t base = text.find('_', data) + 1;
  static const std::regex array(
      R"re(<DataArray type="Float32" Name="([^"]+)"( NumberOfComponents="(\d)")? format="appended" offset="(\d+)")re");
  const std::string xml = text.substr(0, data);
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), array); it != std::sregex_iterator(); ++it) {
    std::uint64_t bytes = 0;
    const std::size_t at = base + std::stoull((*it)[4].str());
    std::memcpy(&bytes, text.data() + at, 8);
    std::vector<float> values(bytes / 4);
    std::memcpy(values.data(), text.data() + at + 8, bytes);
    v.arrays[(*it)[1].str()] = std::move(values);
    v.components[(*it)[1].str()] = (*it)[3].matched ? std::stoi((*it)[3].str()) : 1;
  }
  return v;
}

// The pieces of a .pvtr put together into one grid, each piece checked against its listing.
Vtr read_pvtr(const fs::path& file) {
  const std::string text = slurp(file);
  EXPECT_NE(text.find("type=\"PRectilinearGrid\""), std::string::npos) << file;
  Vtr all;
  const auto w = extent_after(text, "WholeExtent");
  for (int d = 0; d < 3; ++d) all.whole[d] = all.cells[d] = w[2 * d + 1] - w[2 * d];
  const std::size_t n = static_cast<std::size_t>(all.cells[0]) * all.cells[1] * all.cells[2];
  std::vector<int> covered(n, 0);
  static const std::regex piece(R"re(<Piece Extent="([-\d ]+)" Source="([^"]+)"/>)re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), piece); it != std::sregex_iterator(); ++it) {
    const Vtr p = read_vtr(file.parent_path() / (*it)[2].str());
    const auto e = extent_after("<Piece Extent=\"" + (*it)[1].str() + "\"", "<Piece Extent");
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(p.from[d], e[2 * d]) << (*it)[2];
      EXPECT_EQ(p.cells[d], e[2 * d + 1] - e[2 * d]) << (*it)[2];
      EXPECT_EQ(p.whole[d], all.whole[d]) << (*it)[2];
    }
    for (const auto& [name, values] : p.arrays) {
      const int nc = p.components.at(name);
      auto& target = all.arrays[name];
      target.resize(n * static_cast<std::size_t>(nc), std::nanf(""));
      all.components[name] = nc;
      for (int k = 0; k < p.cells[2]; ++k)
        for (int j = 0; j < p.cells[1]; ++j)
          for (int i = 0; i < p.cells[0]; ++i) {
            const std::size_t g = static_cast<std::size_t>(i + p.from[0]) +
                                  all.cells[0] * (static_cast<std::size_t>(j + p.from[1]) +
                                                  all.cells[1] * static_cast<std::size_t>(k + p.from[2]));
            const std::size_t l = static_cast<std::size_t>(i) +
                                  p.cells[0] * (static_cast<std::size_t>(j) + p.cells[1] * static_cast<std::size_t>(k));
            if (name == "pressure") ++covered[g];
            for (int c = 0; c < nc; ++c) target[g * nc + c] = values[l * nc + c];
          }
    }
  }
  EXPECT_EQ(std::count(covered.begin(), covered.end(), 1), static_cast<long>(n)) << file << ": pieces do not tile";
  return all;
}

// Every field file of the one-rank run has its .pvtr twin on several ranks (one piece per rank)
// with the same arrays and values: to 1e-5 of each array's largest magnitude (Float32 values of
// fields that agree to 1e-12, derived ones such as the swirl strength included).
void expect_same_fields(const fs::path& one, const fs::path& many, int ranks) {
  const std::string series = slurp(many / "fields.pvd");
  int files = 0;
  for (const auto& e : fs::directory_iterator(one / "fields")) {
    if (e.path().extension() != ".vtr") continue;
    ++files;
    const std::string name = e.path().stem().string() + ".pvtr";
    EXPECT_NE(series.find("file=\"fields/" + name + "\""), std::string::npos) << series;
    const Vtr a = read_vtr(e.path()), b = read_pvtr(many / "fields" / name);
    EXPECT_EQ(static_cast<int>(
                  std::distance(fs::directory_iterator(many / "fields" / e.path().stem()), fs::directory_iterator{})),
              ranks);
    ASSERT_EQ(a.cells, b.cells);
    ASSERT_EQ(a.components, b.components) << name;
    for (const auto& [array, x] : a.arrays) {
      const auto& y = b.arrays.at(array);
      ASSERT_EQ(x.size(), y.size()) << array;
      float scale = 0, worst = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        scale = std::max(scale, std::abs(x[i]));
        worst = std::max(worst, std::abs(x[i] - y[i]));  // NaN (a cell no piece holds) fails below
        if (std::isnan(y[i])) worst = INFINITY;
      }
      EXPECT_LE(worst, 1e-5f * scale + 1e-30f) << name << " " << array;
    }
  }
  EXPECT_GT(files, 1);
}

// The runs of one case on 1, 2 and 4 ranks agree: history (final kinetic energy included), every
// probe, the checkpoint's state; the same output files exist.
void expect_same_on_1_2_4_ranks(const std::string& name, const char* text, const std::vector<std::string>& probes,
                                bool vtk) {
  const fs::path dir = fresh_dir(name);
  write_case(dir, text);
  for (int ranks : {1, 2, 4}) {
    const auto r = run_flow(dir, ranks, "-o out" + std::to_string(ranks));
    ASSERT_EQ(r.code, 0) << ranks << " ranks: " << r.err;
  }
  for (int ranks : {2, 4}) {
    const fs::path one = dir / "out1", many = dir / ("out" + std::to_string(ranks));
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    expect_tables_close(many / "history.csv", one / "history.csv");
    EXPECT_EQ(read_csv(many / "history.csv").rows.back()[0], 20.0);
    for (const auto& p : probes) expect_tables_close(many / "probes" / (p + ".csv"), one / "probes" / (p + ".csv"));
    expect_states_close(many / "checkpoint.bin", one / "checkpoint.bin");
    const std::string summary = slurp(many / "summary.json");
    EXPECT_NE(summary.find("\"ranks\": " + std::to_string(ranks)), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos) << summary;
    EXPECT_TRUE(fs::exists(many / "case.resolved.toml"));
    if (vtk) expect_same_fields(one, many, ranks);
  }
  fs::remove_all(dir);
}

}  // namespace

TEST(FlowMpiCli, TaylorGreenOn124RanksEqualsOneRank) {
  expect_same_on_1_2_4_ranks("tgv", taylor_green, {"point", "line"}, true);
}

TEST(FlowMpiCli, ChannelOn124RanksEqualsOneRank) {
  expect_same_on_1_2_4_ranks("channel", channel, {"wall"}, false);
}

// The channel as an LES with the dynamic Vreman model: the global coefficient (in the history) and
// ν_t (in the checkpoint's fields) reduced over the blocks; a checkpoint of 2 ranks restarts on 1
// rank to round-off and on 2 bit for bit, ν_t carried through rank 0's whole-grid copy.
TEST(FlowMpiCli, DynamicVremanChannelOn124RanksEqualsOneRankAndRestarts) {
  const std::string les = std::string(channel) + "\n[les]\nmodel = \"dynamic-vreman\"\n";
  expect_same_on_1_2_4_ranks("les", les.c_str(), {"wall"}, false);
  const fs::path dir = fresh_dir("les-restart");
  write_case(dir, les);
  ASSERT_EQ(run_flow(dir, 1, "-o whole1").code, 0);
  ASSERT_EQ(run_flow(dir, 2, "-o whole2").code, 0);
  ASSERT_EQ(run_flow(dir, 2, "-o half2 --set time.max_steps=10").code, 0);
  const Csv history = read_csv(dir / "whole1" / "history.csv");
  const auto column = std::find(history.columns.begin(), history.columns.end(), "sgs_coefficient");
  ASSERT_NE(column, history.columns.end());
  EXPECT_GT(history.rows.back()[static_cast<std::size_t>(column - history.columns.begin())], 0.0);
  for (int ranks : {1, 2}) {
    const std::string out = "half2_on" + std::to_string(ranks);
    SCOPED_TRACE(out);
    fs::copy(dir / "half2", dir / out, fs::copy_options::recursive);
    const auto r = run_flow(dir, ranks, "-o " + out + " --restart");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("holds no eddy viscosity"), std::string::npos) << r.err;
    expect_states_close(dir / out / "checkpoint.bin", dir / "whole1" / "checkpoint.bin");
    expect_tables_close(dir / out / "history.csv", dir / "whole1" / "history.csv");
  }
  EXPECT_EQ(slurp(dir / "half2_on2" / "checkpoint.bin"), slurp(dir / "whole2" / "checkpoint.bin"))
      << "a restart on the ranks that wrote the checkpoint is not bitwise";
  fs::remove_all(dir);
}

// [statistics] on blocks: the channel's mean profile and Reynolds stresses (profile_y.csv) and the
// checkpoint's sums on 2 and 4 ranks are the one-rank run's; the averages go on across a restart
// from 2 ranks to 1 (the sums travel through rank 0's whole-grid copy).
TEST(FlowMpiCli, ChannelStatisticsOn124RanksEqualOneRankAndRestart) {
  const std::string text = std::string(channel) + "\n[statistics]\nstart_s = 0.2\n";
  const fs::path dir = fresh_dir("statistics");
  write_case(dir, text);
  for (int ranks : {1, 2, 4}) {
    const auto r = run_flow(dir, ranks, "-o out" + std::to_string(ranks));
    ASSERT_EQ(r.code, 0) << ranks << " ranks: " << r.err;
  }
  const fs::path profile = fs::path("statistics") / "profile_y.csv";
  ASSERT_TRUE(fs::exists(dir / "out1" / profile));
  EXPECT_GT(read_csv(dir / "out1" / profile).rows.back()[12], 5.0);  // samples
  for (int ranks : {2, 4}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    expect_tables_close(dir / ("out" + std::to_string(ranks)) / profile, dir / "out1" / profile);
    expect_states_close(dir / ("out" + std::to_string(ranks)) / "checkpoint.bin", dir / "out1" / "checkpoint.bin");
  }
  ASSERT_EQ(run_flow(dir, 2, "-o half2 --set time.max_steps=10").code, 0);
  const auto r = run_flow(dir, 1, "-o half2 --restart");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_tables_close(dir / "half2" / profile, dir / "out1" / profile);
  fs::remove_all(dir);
}

// The sphere of examples/validation/sphere-re100 (coarsened to 0.25 m cells, 8 steps) as a Vreman
// LES with [statistics] and the surface check, inflow and outflow, on 1 and 3 ranks: the .pvtr
// pieces carry the solid mask, the LES fields and the mean fields of every block, equal to the
// one-rank .vtr; the loads (forces.csv) and their surface split (forces_surface.csv) agree to
// round-off.
TEST(FlowMpiCli, SphereFieldsOnThreeRanksArePiecesOfTheOneRankFields) {
  const fs::path dir = fresh_dir("sphere-fields");
  const fs::path example = fs::path(FAST_SOURCE_DIR) / "examples" / "validation" / "sphere-re100";
  std::string text = slurp(example / "case.toml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("vtk = false", "vtk = true\nvtk_interval_s = 0.2");
  replace("model = \"none\"", "model = \"vreman\"");
  replace("mesh = \"sphere.stl\"", "mesh = \"" + (example / "sphere.stl").string() + "\"");
  text += "\n[statistics]\nstart_s = 0.0\n";
  write_case(dir, text);
  const std::string coarse =
      " --set time.max_steps=8 --set grid.x.spacing_m=0.25 --set grid.y.spacing_m=0.25 --set grid.z.spacing_m=0.25"
      " --set forces.surface_check=true";
  for (int ranks : {1, 3}) {
    const auto r = run_flow(dir, ranks, "-o out" + std::to_string(ranks) + coarse);
    ASSERT_EQ(r.code, 0) << ranks << " ranks: " << r.err;
  }
  expect_same_fields(dir / "out1", dir / "out3", 3);
  fs::path newest;
  for (const auto& e : fs::directory_iterator(dir / "out3" / "fields"))
    if (e.path().extension() == ".pvtr" && e.path().filename() > newest.filename()) newest = e.path();
  ASSERT_FALSE(newest.empty());
  const Vtr last = read_pvtr(newest);
  for (const char* array : {"solid", "swirl_strength", "q_criterion", "nu_t", "mean_velocity", "mean_pressure"})
    EXPECT_EQ(last.arrays.count(array), 1u) << array;
  const auto& solid = last.arrays.at("solid");
  EXPECT_GT(std::count(solid.begin(), solid.end(), 1.0f), 10);
  expect_tables_close(dir / "out3" / "forces.csv", dir / "out1" / "forces.csv");
  // the surface check's split on blocks (its own pencil projections, the terms summed over the
  // ranks): the parts are the one-rank run's, the residual round-off of the force on both
  const Csv split1 = read_csv(dir / "out1" / "forces_surface.csv"),
            split3 = read_csv(dir / "out3" / "forces_surface.csv");
  ASSERT_EQ(split1.columns, split3.columns);
  ASSERT_EQ(split1.rows.size(), split3.rows.size());
  ASSERT_GE(split1.rows.size(), 5u);
  double force = 0;
  for (const auto& row : split1.rows)
    for (std::size_t c = 1; c < row.size(); ++c) force = std::max(force, std::abs(row[c]));
  EXPECT_GT(force, 0.01);
  for (std::size_t r = 0; r < split1.rows.size(); ++r)
    for (std::size_t c = 0; c < split1.columns.size(); ++c) {
      const double a = split1.rows[r][c], b = split3.rows[r][c];
      if (split1.columns[c].find("residual") != std::string::npos) {
        EXPECT_LE(std::abs(a), 1e-9 * force) << split1.columns[c] << " row " << r;
        EXPECT_LE(std::abs(b), 1e-9 * force) << split1.columns[c] << " row " << r;
      } else {
        EXPECT_LE(std::abs(a - b), 1e-10 * force) << split1.columns[c] << " row " << r << ": " << a << " vs " << b;
      }
    }
  EXPECT_TRUE(fs::exists(dir / "out3" / "fields" / "bodies.vtp"));
  fs::remove_all(dir);
}

// Checkpoint after 10 steps on 2 ranks, restart to step 20 on 1 and on 4 ranks; checkpoint on 1
// rank, restart on 2: every final state is the uninterrupted one-rank run's to round-off, and a
// restart on the 2 ranks that wrote the checkpoint is the uninterrupted 2-rank run bit for bit.
TEST(FlowMpiCli, CheckpointOnTwoRanksRestartsOnOneAndFour) {
  const fs::path dir = fresh_dir("restart");
  write_case(dir, taylor_green);
  ASSERT_EQ(run_flow(dir, 1, "-o whole1").code, 0);
  ASSERT_EQ(run_flow(dir, 2, "-o whole2").code, 0);
  const auto half2 = run_flow(dir, 2, "-o half2 --set time.max_steps=10");
  ASSERT_EQ(half2.code, 0) << half2.err;
  EXPECT_EQ(read_state(dir / "half2" / "checkpoint.bin").step, 10);
  const auto half1 = run_flow(dir, 1, "-o half1 --set time.max_steps=10");
  ASSERT_EQ(half1.code, 0) << half1.err;
  struct Leg {
    std::string from;
    int ranks;
  };
  for (const Leg& leg : {Leg{"half2", 1}, Leg{"half2", 4}, Leg{"half2", 2}, Leg{"half1", 2}}) {
    const std::string out = leg.from + "_on" + std::to_string(leg.ranks);
    SCOPED_TRACE(out);
    fs::copy(dir / leg.from, dir / out, fs::copy_options::recursive);
    const auto r = run_flow(dir, leg.ranks, "-o " + out + " --restart");
    ASSERT_EQ(r.code, 0) << r.err;
    expect_states_close(dir / out / "checkpoint.bin", dir / "whole1" / "checkpoint.bin");
    expect_tables_close(dir / out / "history.csv", dir / "whole1" / "history.csv");
    expect_tables_close(dir / out / "probes" / "line.csv", dir / "whole1" / "probes" / "line.csv");
  }
  EXPECT_EQ(slurp(dir / "half2_on2" / "checkpoint.bin"), slurp(dir / "whole2" / "checkpoint.bin"))
      << "a restart on the ranks that wrote the checkpoint is not bitwise";
  fs::remove_all(dir);
}

namespace {

// Start `command` (a shell line) in the background; its pid.
pid_t spawn(const std::string& command) {
  pid_t pid = 0;
  const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) return -1;
  return pid;
}

// The pids of the processes whose parent is `parent` and whose name is `name`.
std::vector<pid_t> children(pid_t parent, const std::string& name) {
  std::vector<pid_t> found;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto open = stat.find('('), shut = stat.rfind(')');
    if (open == std::string::npos || shut == std::string::npos) continue;
    std::stringstream rest(stat.substr(shut + 2));
    char state = 0;
    int ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && stat.substr(open + 1, shut - open - 1) == name) found.push_back(std::stoi(pid));
  }
  return found;
}

// The whole number after "key": in a JSON text, -1 when absent.
long long json_integer(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  return at == std::string::npos ? -1 : std::stoll(json.substr(at + key.size() + 4));
}

}  // namespace

// SIGTERM to one of the two ranks mid-run: both stop at the same step, the checkpoint and the
// outputs are written, exit 130 as on one rank; --restart to a later step then gives the
// uninterrupted 2-rank run bit for bit and the one-rank run to round-off.
TEST(FlowMpiCli, SigtermToOneRankStopsBothAndTheRunResumes) {
  const fs::path dir = fresh_dir("sigterm");
  write_case(dir, channel);
  const std::string args =
      "case.toml --no-progress -q -o cut --set time.max_steps=1000000000 "
      "--set output.checkpoint_every=5 --set output.probe_every=1";
  // exec: the shell becomes mpirun, so the ranks are the children of this pid
  const pid_t mpirun =
      spawn("cd " + dir.string() + " && exec env OMP_NUM_THREADS=1 " + MPIEXEC +
            " --allow-run-as-root --oversubscribe -np 2 " + FAST_FLOW_BINARY + " " + args + " > cut.out 2> cut.err");
  ASSERT_GT(mpirun, 0);
  std::vector<pid_t> ranks;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    if (ranks.size() < 2) ranks = children(mpirun, "fast-flow");
    if (ranks.size() == 2 && fs::exists(dir / "cut" / "checkpoint.bin")) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(ranks.size(), 2u);
  ASSERT_TRUE(fs::exists(dir / "cut" / "checkpoint.bin"));
  ::kill(std::max(ranks[0], ranks[1]), SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(mpirun, &status, 0), mpirun);
  ASSERT_TRUE(WIFEXITED(status)) << slurp(dir / "cut.err");
  EXPECT_EQ(WEXITSTATUS(status), 130) << slurp(dir / "cut.err");
  const std::string summary = slurp(dir / "cut" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
  const long long stopped = json_integer(summary, "final_step");
  ASSERT_GT(stopped, 0) << summary;
  EXPECT_EQ(read_state(dir / "cut" / "checkpoint.bin").step, stopped);
  EXPECT_EQ(read_csv(dir / "cut" / "history.csv").rows.back()[0], static_cast<double>(stopped));
  // resume to 5 steps past the stop; the uninterrupted runs to the same step on 2 and on 1 rank
  const std::string until =
      " --set output.checkpoint_every=5 --set output.probe_every=1 --set time.max_steps=" + std::to_string(stopped + 5);
  const auto resumed = run_flow(dir, 2, "-o cut --restart" + until);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  ASSERT_EQ(run_flow(dir, 2, "-o whole2" + until).code, 0);
  ASSERT_EQ(run_flow(dir, 1, "-o whole1" + until).code, 0);
  EXPECT_EQ(slurp(dir / "cut" / "checkpoint.bin"), slurp(dir / "whole2" / "checkpoint.bin"));
  expect_tables_close(dir / "cut" / "history.csv", dir / "whole2" / "history.csv");
  expect_tables_close(dir / "cut" / "probes" / "wall.csv", dir / "whole1" / "probes" / "wall.csv");
  expect_states_close(dir / "cut" / "checkpoint.bin", dir / "whole1" / "checkpoint.bin");
  fs::remove_all(dir);
}

// Bad input on several ranks: one error line (rank 0's), the same non-zero exit on every rank, no
// output folder (each rank's exit code recorded by run_two_ranks_recording).
TEST(FlowMpiCli, BadInputOnSeveralRanksIsOneLineAndWritesNothing) {
  const fs::path dir = fresh_dir("bad");
  write_case(dir, taylor_green);
  struct Bad {
    std::string args, says;
    int code;
    std::string case_file = "case.toml";
  };
  for (const Bad& bad :
       {Bad{"--set grid.x.colls=3", "grid.x.colls", 2}, Bad{"--ranks-layout 3x1", "parallel.pencils", 2},
        Bad{"--ranks-layout 2by1", "--ranks-layout", 2}, Bad{"--restart", "--restart", 2}}) {
    SCOPED_TRACE(bad.args);
    for (int rank : {0, 1}) fs::remove(dir / ("rc." + std::to_string(rank)));
    const auto r = run_two_ranks_recording(dir, "", bad.case_file + " --no-progress -q -o out " + bad.args);
    for (int rank : {0, 1}) {
      const std::string code = slurp(dir / ("rc." + std::to_string(rank)));
      EXPECT_EQ(code, std::to_string(bad.code) + "\n") << "rank " << rank << ": " << r.err;
    }
    EXPECT_EQ(error_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(bad.says), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "a refused run wrote its output folder";
  }
  fs::remove_all(dir);
}

// --ranks-layout picks the split: 1 x 2 (z split) on 2 ranks equals the one-rank run too.
TEST(FlowMpiCli, RanksLayoutSplitsAlongZ) {
  const fs::path dir = fresh_dir("layout");
  write_case(dir, channel);
  ASSERT_EQ(run_flow(dir, 1, "-o one").code, 0);
  const auto r = run_flow(dir, 2, "-o z2 --ranks-layout 1x2");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_tables_close(dir / "z2" / "history.csv", dir / "one" / "history.csv");
  expect_states_close(dir / "z2" / "checkpoint.bin", dir / "one" / "checkpoint.bin");
  fs::remove_all(dir);
}

// A write that fails on rank 0 (a full disk, FAST_FAULT_FULL_DISK, docs/reliability.md) stops
// every rank at the same point: each exits 1, one error line names the file and the cause,
// summary.json says "failed", and the checkpoint before the failed one is kept.
TEST(FlowMpiCli, AFailedWriteOnRankZeroStopsEveryRank) {
  const fs::path dir = fresh_dir("full");
  write_case(dir, taylor_green);
  const auto r = run_two_ranks_recording(dir, "FAST_FAULT_FULL_DISK=checkpoint.bin:2",
                                         "case.toml --no-progress -q -o out --set output.checkpoint_every=5");
  for (int rank : {0, 1}) EXPECT_EQ(slurp(dir / ("rc." + std::to_string(rank))), "1\n") << "rank " << rank << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  const std::string summary = slurp(dir / "out" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  EXPECT_EQ(read_state(dir / "out" / "checkpoint.bin").step, 5);
  fs::remove_all(dir);
}

// A piece of the fields that fails on rank 1 (its second piece, a full disk) stops every rank: each
// exits 1, one error line names that piece, the series lists only the complete steps.
TEST(FlowMpiCli, AFailedFieldPieceOnRankOneStopsEveryRank) {
  const fs::path dir = fresh_dir("piece");
  write_case(dir, taylor_green);
  const auto r =
      run_two_ranks_recording(dir, "FAST_FAULT_FULL_DISK=piece_0001.vtr:2", "case.toml --no-progress -q -o out");
  for (int rank : {0, 1}) EXPECT_EQ(slurp(dir / ("rc." + std::to_string(rank))), "1\n") << "rank " << rank << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("piece_0001.vtr"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  const std::string series = slurp(dir / "out" / "fields.pvd");
  EXPECT_NE(series.find("tgv_00000000.pvtr"), std::string::npos) << series;
  EXPECT_EQ(series.find(".pvtr", series.find("tgv_00000000.pvtr") + 17), std::string::npos) << series;
  EXPECT_NE(slurp(dir / "out" / "summary.json").find("\"status\": \"failed\""), std::string::npos);
  fs::remove_all(dir);
}

// mpirun -np 1: one rank, the plain run's outputs bit for bit (the same code path).
TEST(FlowMpiCli, OneRankUnderMpirunIsThePlainRun) {
  const fs::path dir = fresh_dir("np1");
  write_case(dir, channel);
  ASSERT_EQ(run_flow(dir, 1, "-o plain").code, 0);
  const auto r =
      run_cli(dir, std::string("OMP_NUM_THREADS=1 ") + MPIEXEC + " --allow-run-as-root -np 1 " + FAST_FLOW_BINARY,
              "case.toml --no-progress -q -o np1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir / "np1" / "checkpoint.bin"), slurp(dir / "plain" / "checkpoint.bin"));
  EXPECT_EQ(slurp(dir / "np1" / "probes" / "wall.csv"), slurp(dir / "plain" / "probes" / "wall.csv"));
  fs::remove_all(dir);
}
