#pragma once
// Extension points of the time step, used by the immersed-body and LES stage.
//
// (a) EddyViscosityModel: called once per Runge–Kutta stage, before the momentum right-hand side,
//     to fill the subgrid viscosity nu_t (m^2/s) at cell centres; the diffusion term then uses
//     nu + nu_t(x) in its full stress form  div(2 (nu + nu_t) S).
// (b) ForcingHook: called once per stage on the predicted velocity u* (after the explicit update,
//     before the pressure projection). Direct forcing sets u* to the body velocity (zero) on solid
//     faces and adds the momentum it removes to the per-body accumulators; the solver turns the
//     per-step sums into forces (see BodyLoad).
// Both receive the grid and plain fields only, never the solver, so they are testable alone.

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "flow/block.hpp"
#include "flow/field.hpp"
#include "flow/grid.hpp"

namespace fast::flow {

class EddyViscosityModel {
 public:
  virtual ~EddyViscosityModel() = default;
  virtual std::string name() const = 0;
  // Fill nu_t (m^2/s) on the interior cells of this rank's block from the velocity (whose ghosts
  // are valid, boundary conditions applied). The solver fills nu_t's ghosts afterwards. Collective
  // over the block's ranks (a model may exchange halos and reduce).
  virtual void compute(const Block& block, const VelocityField& velocity, Field& nu_t) = 0;
  // The model's coefficient in the last compute() (Vreman: c; dynamic: the global C), for the
  // history; NaN for a model without one.
  virtual double coefficient() const { return std::numeric_limits<double>::quiet_NaN(); }
};

// Momentum removed by the forcing from the fluid during one time step, per body, in kinematic
// units (velocity x volume, m^4/s) and its moment about the body's reference point (m^5/s). The
// solver zeroes these at the start of each step; force on the body = density * momentum / dt (N),
// moment = density * angular_momentum / dt (N m); it stores them in StepLoads after each step.
struct BodyLoad {
  std::string name;
  std::array<double, 3> momentum{};          // m^4/s, CFD axes
  std::array<double, 3> angular_momentum{};  // m^5/s, about the body's reference point
};

// Everything a forcing hook may need to know about the stage.
struct ForcingStage {
  int stage = 0;          // 0, 1, 2 within the Runge–Kutta step
  double time = 0.0;      // s, time at the end of the stage
  double dt_stage = 0.0;  // s, the stage's share of the step (alpha_k * dt)
  // nu + nu_t at cell centres (ghosts valid) of the stage's u_{k-1}, m^2/s; null without a model
  const Field* effective_viscosity = nullptr;
};

class ForcingHook {
 public:
  virtual ~ForcingHook() = default;
  virtual std::string name() const = 0;
  // Number of bodies (size of the accumulator list the solver allocates).
  virtual std::vector<std::string> bodies() const = 0;
  // Modify the predicted velocity in place (interior faces) and add the removed momentum to
  // `loads` (one entry per body, in the order of bodies()).
  virtual void apply(const Grid& grid, const ForcingStage& stage, VelocityField& u_star,
                     std::vector<BodyLoad>& loads) = 0;
  // Whether the hook works on a rank's block of the grid (u_star local; loads summed over ranks).
  virtual bool runs_on_blocks() const { return false; }
};

}  // namespace fast::flow
