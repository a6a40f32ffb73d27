#pragma once
// The flow case: the editable description of a run, read from a strict TOML file (schema in
// docs/flow.md), validated completely before any work is done.
//
// read_case() reads one section per concept, each by its own function; the sections of the
// immersed-body / LES stage ([[body]], [les], [forces]) are added as one more call each
// in read_case() (case.cpp, "later stages" block), storing into their own member of FlowCase.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "flow/boundary.hpp"
#include "flow/field_statistics.hpp"
#include "flow/grid.hpp"
#include "flow/immersed_case.hpp"
#include "flow/solver.hpp"

namespace fast::flow {

struct InitialCondition {
  enum class Kind { uniform, taylor_green, channel };
  Kind kind = Kind::uniform;
  std::array<double, 3> velocity{};  // uniform: m/s
  double amplitude = 1.0;            // taylor_green: V0, m/s
  double length = 1.0;               // taylor_green: L (u = V0 sin(x/L) cos(y/L) cos(z/L)), m
  int dimensions = 3;                // taylor_green: 2 drops the z dependence
  double noise = 0.0;                // amplitude of a deterministic random perturbation, m/s
  std::uint64_t seed = 12345;        // of the random perturbation
  // channel (walls at y_min and y_max, flow along +x): Reichardt's mean profile for the friction
  // velocity u_tau and nu, plus near-wall streaks and streamwise vortices of amplitude
  // perturbation * u_tau (channel_initial_velocity below).
  double friction_velocity = 1.0;    // u_tau, m/s
  double perturbation = 1.0;         // amplitude of the streaks and vortices / u_tau
  double streak_spacing_plus = 120;  // spanwise wavelength of the streaks in wall units (nu / u_tau)
};

// Reichardt's law of the wall (H. Reichardt, ZAMM 31 (1951) 208), kappa = 0.41:
// U+ = ln(1 + kappa y+) / kappa + 7.8 (1 - exp(-y+/11) - (y+/11) exp(-y+/3)).
double reichardt_u_plus(double y_plus);

// The channel initial velocity at a point (x, y, z) (m) of the domain [x0,x1] x [y0,y1] x [z0,z1]
// (walls at y0 and y1), m/s: mean U(y) = u_tau U+(min distance to a wall * u_tau / nu), plus
//   streaks  u' = A f(y+) cos(2 pi m_z z / Lz) with f(y+) = (y+/15) exp(1/2 - (y+/15)^2 / 2) per wall,
//   vortices (v', w') = (d psi/dz, -d psi/dy), psi = A (Lz/(2 pi m_z)) g(y) sin(2 pi m_z z/Lz) cos(2 pi m_x x/Lx)
//            with g = (1 - eta^2)^2, eta = (2y - y0 - y1)/(y1 - y0) (zero with zero slope at the walls),
// A = perturbation * u_tau; m_z = round(Lz u_tau / (nu * streak_spacing_plus)) >= 1,
// m_x = round(Lx u_tau / (400 nu)) >= 1 (a streamwise wavelength of about 400 wall units).
// v', w' are exactly divergence-free (u' does not vary with x); the discrete field is projected anyway.
std::array<double, 3> channel_initial_velocity(const InitialCondition& ic, double nu, const Grid& grid, double x,
                                               double y, double z);

struct TimeControl {
  double end = 0.0;            // s
  std::int64_t max_steps = 0;  // 0: no limit
  double cfl_limit = 1.5;      // blow-up when the Courant number of a step exceeds this
};

struct Probe {
  std::string name;
  std::vector<std::array<double, 3>> points;  // m
};

struct OutputControl {
  std::int64_t history_every = 1;  // steps between history rows
  std::int64_t probe_every = 0;    // steps between probe samples (0: only at the end)
  double vtk_interval = 0.0;       // s of simulated time between VTK fields (0: only at the end)
  bool vtk = true;
  std::int64_t checkpoint_every = 0;         // steps between checkpoints (0: none but the final one)
  double checkpoint_wall_interval = 1800.0;  // s of wall time between checkpoints
};

struct FlowCase {
  std::string name = "flow";
  double density = 1.0;  // kg/m^3 (pressure output P = density * p)
  Grid grid;
  double growth_limit = 1.05;
  BoundarySet boundaries;
  SolverSettings solver;
  InitialCondition initial;
  TimeControl time;
  OutputControl output;
  std::vector<Probe> probes;
  ImmersedCase immersed;      // [[body]], [les], [forces] (empty: no bodies, no model)
  StatisticsSpec statistics;  // [statistics] (field_statistics.hpp; disabled when absent)
};

// Bytes the solver will allocate for a grid, estimated before anything is allocated: the fields
// FlowSolver::bytes_allocated() counts (3 velocity components × 3 copies, pressure, effective and
// subgrid viscosity, the last two allocated with a subgrid model: 12 fields of (nx+2)(ny+2)(nz+2)
// doubles, one ghost layer) plus the Poisson
// solver's workspace and buffer (2 × nx ny nz doubles). Bodies, statistics and outputs add more.
std::size_t estimated_solver_bytes(const Grid& g);
// Memory of this machine, bytes: the physical memory, or the cgroup limit (memory.max) when smaller;
// 0 when unknown.
std::size_t machine_memory_bytes();

// Read and validate a case; cfg.finish() is called (unknown keys are errors). A grid whose
// estimated_solver_bytes() exceed machine_memory_bytes() is an InputError giving both, before any
// field is allocated.
FlowCase read_case(const Config& cfg);
// Convenience: from a file with --set overrides.
FlowCase read_case_file(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// Set the initial velocity of the solver (then projected). In a rotating frame the uniform velocity
// is that of the inertial frame: u = U − Ω × (x − c).
void apply_initial_condition(const InitialCondition& ic, FlowSolver& solver);

// Checks that need the initial velocity: a fixed dt over the stability limits is an InputError.
void check_time_step(const FlowCase& c, const FlowSolver& solver);

}  // namespace fast::flow
