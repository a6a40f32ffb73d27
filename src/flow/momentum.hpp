#pragma once
// Driver of the momentum right-hand side: rows of the block's cells through the launcher
// (flow/launch.hpp), calling the point kernels of momentum_kernels.hpp (convection + diffusion).

#include <array>

#include "flow/block.hpp"
#include "flow/field.hpp"

namespace fast::flow {

// Box of the faces of component d that the time step advances: all of this block's faces, except
// the boundary faces of a bounded direction d (index -1 is a ghost slot; index n-1 is excluded
// where the block touches the high domain face).
Box update_box(const Block& block, int d);

// The right-hand side fused with the low-storage Runge–Kutta update, one sweep over all three
// components (each velocity array read once per stage):
//   R = convection + diffusion (+ Coriolis) of u_d (m/s^2);  u_next_d = u_d + dt_gamma R + dt_zeta r_old_d + push;
//   r_old_d = R  (it becomes R_{k-1} of the next stage).
// boxes[d] is the update box of component d (update_box). The viscosity is `nu` (m^2/s) when
// `nu_field` is null, otherwise the cell-centred field (ghosts valid) in the full stress form.
// u is read only; u_next must be a different field of the same layout. push: m/s added (body force).
// coriolis_b, coriolis_c: the Coriolis term −2 (Ω × u)_a = coriolis_b ū_b + coriolis_c ū_c of
// component a (b = a+1, c = a+2 mod 3: 2 Ω_c and −2 Ω_b; 1/s), part of R (flow/rotating_frame.hpp).
struct RkStage {
  double dt_gamma = 0, dt_zeta = 0, push = 0;
  double coriolis_b = 0, coriolis_c = 0;
};
void momentum_rk_update_all(const Block& block, const VelocityField& u, const std::array<Box, 3>& boxes, double nu,
                            const Field* nu_field, const std::array<RkStage, 3>& rk, VelocityField& r_old,
                            VelocityField& u_next);

}  // namespace fast::flow
