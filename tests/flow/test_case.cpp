// Tests of the case reader: a valid case reads completely; every bad input named in docs/flow.md is an
// InputError before any work (unknown keys, periodic on one face, growth ratio over the limit,
// a fixed time step beyond the stability limits, inconsistent mass balance, probes outside).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "flow/case.hpp"

using namespace fast::flow;

namespace {

const std::string base = R"(
[fluid]
nu_m2_s = 0.01
[grid.x]
min_m = 0.0
max_m = 1.0
cells = 8
[grid.y]
min_m = 0.0
max_m = 1.0
cells = 8
[grid.z]
min_m = 0.0
max_m = 0.1
cells = 1
[boundary.x_min]
type = "wall"
[boundary.x_max]
type = "wall"
[boundary.y_min]
type = "wall"
[boundary.y_max]
type = "wall"
velocity_m_s = [1.0, 0.0, 0.0]
[boundary.z_min]
type = "periodic"
[boundary.z_max]
type = "periodic"
[time]
end_s = 1.0
)";

const std::string x_block = "[grid.x]\nmin_m = 0.0\nmax_m = 1.0\ncells = 8\n";

FlowCase read(const std::string& text, const std::vector<std::string>& overrides = {}) {
  fast::Config cfg = fast::Config::from_string(text, "case.toml", overrides);
  return read_case(cfg);
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    read(text, overrides);
  } catch (const fast::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Case, ReadsAValidCase) {
  FlowCase c = read(base);
  EXPECT_EQ(c.grid.n(0), 8);
  EXPECT_EQ(c.boundaries.face(1, 1).type, BoundaryType::wall);
  EXPECT_DOUBLE_EQ(c.boundaries.face(1, 1).velocity[0], 1.0);
  EXPECT_TRUE(c.boundaries.periodic(2));
  EXPECT_DOUBLE_EQ(c.solver.nu, 0.01);
  EXPECT_DOUBLE_EQ(c.solver.cfl, 0.5);
  FlowCase d = read(base, {"grid.x.cells=16", "time.cfl=0.9"});
  EXPECT_EQ(d.grid.n(0), 16);
  EXPECT_DOUBLE_EQ(d.solver.cfl, 0.9);
}

TEST(Case, UnknownKeyIsAnError) {
  EXPECT_NE(error_of(base + "[output]\nhistroy_every = 3\n").find("histroy_every"), std::string::npos);
  EXPECT_NE(error_of(base, {"time.ned_s=2"}), "");
}

TEST(Case, PeriodicOnOneFaceIsAnError) {
  std::string t = base;
  t.replace(t.find("[boundary.z_max]\ntype = \"periodic\""), 34, "[boundary.z_max]\ntype = \"wall\"\n");
  const std::string e = error_of(t);
  EXPECT_NE(e.find("periodic"), std::string::npos) << e;
  EXPECT_NE(e.find("z_"), std::string::npos) << e;
}

TEST(Case, GrowthRatioOverTheLimitIsAnError) {
  std::string t = base;
  t.replace(t.find(x_block), x_block.size(),
            "[grid.x]\ntype = \"coordinates\"\nfaces_m = [0.0, 0.1, 0.2, 0.35, 0.6, 1.0]\n");
  const std::string e = error_of(t);
  EXPECT_NE(e.find("growth"), std::string::npos) << e;
  // accepted with a looser limit
  EXPECT_EQ(error_of(t, {"grid.growth_limit=2.0"}), "");
}

TEST(Case, WallMovingThroughItselfIsAnError) {
  EXPECT_NE(error_of(base, {"boundary.y_max.velocity_m_s=[0.0, 1.0, 0.0]"}), "");
}

TEST(Case, UnbalancedInflowWithoutOutflowIsAnError) {
  EXPECT_NE(
      error_of(base, {"boundary.x_min.type=\"inflow\"", "boundary.x_min.velocity_m_s=[1.0, 0.0, 0.0]"}).find("outflow"),
      std::string::npos);
  EXPECT_EQ(error_of(base, {"boundary.x_min.type=\"inflow\"", "boundary.x_min.velocity_m_s=[1.0, 0.0, 0.0]",
                            "boundary.x_max.type=\"outflow\""}),
            "");
}

TEST(Case, ProbeOutsideTheDomainIsAnError) {
  EXPECT_NE(error_of(base + "[[probe]]\nname = \"p\"\npoint_m = [2.0, 0.5, 0.05]\n").find("probe"), std::string::npos);
}

TEST(Case, FixedTimeStepBeyondTheLimitsIsAnError) {
  FlowCase c = read(base, {"time.dt_s=0.5"});
  FlowSolver s(c.grid, c.boundaries, c.solver);
  apply_initial_condition(c.initial, s);
  EXPECT_THROW(check_time_step(c, s), fast::InputError);
  FlowCase ok = read(base, {"time.dt_s=0.01"});
  FlowSolver s2(ok.grid, ok.boundaries, ok.solver);
  apply_initial_condition(ok.initial, s2);
  EXPECT_NO_THROW(check_time_step(ok, s2));
}

TEST(Case, ClusteredGridFromTheCase) {
  std::string t = base;
  t.replace(t.find(x_block), x_block.size(),
            "[grid.x]\ntype = \"clustered\"\nmin_m = -4.0\nmax_m = 6.0\nrefine_min_m = 0.0\nrefine_max_m = 1.0\n"
            "spacing_m = 0.05\n");
  FlowCase c = read(t);
  EXPECT_LE(c.grid.axes[0].max_growth_ratio(), 1.05 + 1e-9);
  EXPECT_DOUBLE_EQ(c.grid.axes[0].min(), -4.0);
}

// The channel initial condition (walls in y, periodic x and z).
namespace {
const std::string channel_case = R"(
[fluid]
nu_m2_s = 0.005555555555555556
[grid]
x = { min_m = 0.0, max_m = 6.283185307179586, cells = 12 }
y = { min_m = 0.0, max_m = 2.0, cells = 16 }
z = { min_m = 0.0, max_m = 3.141592653589793, cells = 12 }
[boundary]
x_min.type = "periodic"
x_max.type = "periodic"
y_min.type = "wall"
y_max.type = "wall"
z_min.type = "periodic"
z_max.type = "periodic"
[initial]
type = "channel"
friction_velocity_m_s = 1.0
perturbation = 2.0
streak_spacing_plus = 130.0
[time]
end_s = 1.0
)";
}  // namespace

TEST(Case, ReichardtProfileFollowsTheDnsOfMoserKimMansour) {
  // MKM (Phys. Fluids 11, 1999), chan180.means: U+ = 13.87 at y+ = 30.019; Reichardt's fit is
  // within 4 % of the whole MKM profile
  EXPECT_DOUBLE_EQ(reichardt_u_plus(0.0), 0.0);
  EXPECT_NEAR(reichardt_u_plus(1.0), 1.0, 0.04);  // viscous sublayer U+ = y+
  EXPECT_NEAR(reichardt_u_plus(30.019), 13.87, 0.04 * 13.87);
  // log region: ln(y+)/kappa + B with kappa = 0.41 and B = 7.8 + ln(kappa)/kappa = 5.63
  EXPECT_NEAR(reichardt_u_plus(1e4), std::log(1e4) / 0.41 + 7.8 + std::log(0.41) / 0.41, 1e-3);
}

TEST(Case, ChannelInitialConditionHasTheMeanProfileAndIsDivergenceFree) {
  FlowCase c = read(channel_case);
  EXPECT_EQ(c.initial.kind, InitialCondition::Kind::channel);
  EXPECT_DOUBLE_EQ(c.initial.perturbation, 2.0);
  FlowSolver s(c.grid, c.boundaries, c.solver);
  apply_initial_condition(c.initial, s);
  EXPECT_LT(s.max_divergence(), 1e-9);
  // the plane mean of u keeps the mean profile: streaks average out over whole wavelengths and the
  // projection's gradient has zero mean over a periodic direction
  const Grid& g = c.grid;
  double rms_v = 0.0;
  for (int j = 0; j < g.n(1); ++j) {
    double mean = 0.0;
    for (int k = 0; k < g.n(2); ++k)
      for (int i = 0; i < g.n(0); ++i)
        mean += s.state().u[0](i, j, k), rms_v += std::pow(s.cell_velocity(i, j, k)[1], 2);
    mean /= g.n(0) * g.n(2);
    const double y = g.axes[1].centre(j);
    EXPECT_NEAR(mean, reichardt_u_plus(std::min(y, 2.0 - y) * 180.0), 1e-9) << "row " << j;
  }
  // and it is perturbed: wall-normal velocity of the order of the vortex amplitude
  rms_v = std::sqrt(rms_v / g.cells());
  EXPECT_GT(rms_v, 0.2);
  EXPECT_LT(rms_v, 2.0);
  // same seed, same field; the noise seed matters
  FlowSolver s2(c.grid, c.boundaries, c.solver);
  apply_initial_condition(c.initial, s2);
  EXPECT_EQ(s.state().u[2](3, 4, 5), s2.state().u[2](3, 4, 5));
  FlowCase n1 = read(channel_case, {"initial.noise_m_s=0.1", "initial.seed=1"});
  FlowCase n2 = read(channel_case, {"initial.noise_m_s=0.1", "initial.seed=2"});
  FlowSolver a(n1.grid, n1.boundaries, n1.solver), b(n2.grid, n2.boundaries, n2.solver);
  apply_initial_condition(n1.initial, a);
  apply_initial_condition(n2.initial, b);
  EXPECT_NE(a.state().u[0](3, 4, 5), b.state().u[0](3, 4, 5));
}

TEST(Case, ChannelInitialConditionNeedsWallsInY) {
  std::string t = channel_case;
  const std::string walls = "y_min.type = \"wall\"\ny_max.type = \"wall\"";
  t.replace(t.find(walls), walls.size(), "y_min.type = \"periodic\"\ny_max.type = \"periodic\"");
  EXPECT_NE(error_of(t).find("channel"), std::string::npos) << error_of(t);
  EXPECT_NE(error_of(channel_case, {"initial.perturbation=-1.0"}), "");
  EXPECT_NE(error_of(channel_case + "friction_velocity_m_s = 1.0\n"), "");  // a key of [time]: unknown
}

// The estimate counts the fields the solver allocates (FlowSolver::bytes_allocated()) plus the
// Poisson workspace and buffer, 2 nx ny nz doubles. Without a subgrid model the solver leaves its
// two viscosity fields empty; the estimate (made before [les] is read) counts them anyway.
TEST(Case, MemoryEstimateCountsTheSolversFields) {
  const FlowCase c = read(base);
  FlowSolver s(c.grid, c.boundaries, c.solver);
  const std::size_t poisson = 2 * sizeof(double) * static_cast<std::size_t>(c.grid.cells());
  const std::size_t field = sizeof(double) * (8 + 2) * (8 + 2) * (1 + 2);  // one field, one ghost layer
  EXPECT_EQ(s.bytes_allocated(), 10 * field);                              // u, rhs, u_next (3 components each), p
  EXPECT_EQ(estimated_solver_bytes(c.grid), s.bytes_allocated() + 2 * field + poisson);
}

// 10^9 cells: refused by the case reader with the estimate and the machine's memory, at once and
// without allocating the fields (before: std::bad_alloc after "grid: 1000000000 cells").
TEST(Case, GridBeyondTheMachineMemoryIsRefusedBeforeAllocating) {
  // 12 fields of 1002³ doubles and 2 × 10⁹ doubles of Poisson arrays: 112.6 GB
  const double need = (12.0 * 1002.0 * 1002.0 * 1002.0 + 2e9) * 8.0;
  if (static_cast<double>(machine_memory_bytes()) >= need) GTEST_SKIP() << "this machine has the memory for 10^9 cells";
  ASSERT_GT(machine_memory_bytes(), 0u);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = error_of(base, {"grid.x.cells=1000", "grid.y.cells=1000", "grid.z.cells=1000"});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 1.0);
  EXPECT_EQ(e.rfind("case.toml: grid = 1000 x 1000 x 1000 = 1000000000 cells: expected a grid that fits in this "
                    "machine's memory (the solver needs about " +
                        fmt::format("{:.1f}", need / 1e9) + " GB",
                    0),
            0u)
      << e;
  EXPECT_NE(e.find(fmt::format("the machine has {:.1f} GB", machine_memory_bytes() / 1e9)), std::string::npos) << e;
}
