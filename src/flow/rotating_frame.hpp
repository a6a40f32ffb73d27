#pragma once
// Flow in a frame that turns at a constant angular velocity Ω (rad/s, CFD axes) about a centre c
// (m), e.g. a body pitching at a steady rate in a free stream, which is steady in that frame.
//
// Relative-velocity form (u the velocity relative to the turning frame, r = x − c):
//   du/dt + div(u u) = −grad p + div(2 ν S) − 2 Ω × u − Ω × (Ω × r) − a_c,   div u = 0,
// with a_c = Ω × V_c = −Ω × V∞ the acceleration of the centre, which moves at V_c = −V∞ (V∞ the
// free stream relative to the frame at c: the inflow faces' velocity). The inertial far field is
// fluid at rest, seen from the frame as u∞(x) = V∞ − Ω × r: inflow faces impose it, outflow faces
// extrapolate the deviation from it. The two position-dependent terms are one gradient,
//   −Ω × (Ω × r) + Ω × V∞ = grad ψ,   ψ = (Ω × V∞)·r + ½ |Ω × r|²,
// which the solver carries in a modified pressure p' = p − ψ: it adds only the Coriolis term to
// the momentum equation, and the true pressure p = p' + ψ is what it reports (FlowState::p). Both
// are exact discrete solutions for a fluid at rest in the frame and for the far field. Why the
// modified pressure: next to an immersed body the direct forcing (before the projection) lets
// the fluid slip by O(Δt grad p'); with ψ in the momentum equation the centrifugal pressure
// would add to that slip. The body loads of the direct forcing then come from p'; the frame adds
// −Σ (grad ψ)_face V_face over the solid faces (DirectForcing::set_frame), which makes them the
// forces of the true pressure exactly as the stair-step surface sums them.
// Why the relative form: the bodies stay at rest in the frame (the immersed boundary is
// unchanged), the convection is the solver's own, and only a source and boundary values change.
//
// The subgrid models see the velocity gradient of the inertial frame, ∇u + W with
// W_ij = ε_ijk Ω_k (the gradient of Ω × r), so that the eddy viscosity of a flow does not depend
// on the frame it is computed in (frame_gradient()).
//
// Walls and free-slip faces are at rest in the frame (a container turning with it; a wall's own
// tangential velocity is relative to the frame). Periodic directions must be parallel to Ω.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "flow/block.hpp"
#include "flow/field.hpp"

namespace fast::flow {

using Vec3d = std::array<double, 3>;

inline Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

struct RotatingFrame {
  Vec3d rotation{};  // Ω, rad/s, CFD axes
  Vec3d center{};    // c, m, CFD axes
  bool active() const { return rotation[0] != 0.0 || rotation[1] != 0.0 || rotation[2] != 0.0; }
  // Ω × (x − c), m/s
  Vec3d rotation_velocity(const Vec3d& x) const {
    return cross(rotation, {x[0] - center[0], x[1] - center[1], x[2] - center[2]});
  }
  // ψ(x) = (Ω × V∞)·r + ½ |Ω × r|², m²/s², for the free stream v_inf (m/s)
  double potential(const Vec3d& x, const Vec3d& v_inf) const {
    const Vec3d r{x[0] - center[0], x[1] - center[1], x[2] - center[2]};
    const Vec3d a = cross(rotation, v_inf), w = cross(rotation, r);
    return a[0] * r[0] + a[1] * r[1] + a[2] * r[2] + 0.5 * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  }
};

// W_ij = ∂(Ω × r)_j / ∂x_i = ε_ijk Ω_k (1/s), in the layout of GradientTensor (flow/sgs_vreman.hpp).
inline std::array<std::array<double, 3>, 3> frame_gradient(const Vec3d& omega) {
  return {{{0.0, omega[2], -omega[1]}, {-omega[2], 0.0, omega[0]}, {omega[1], -omega[0], 0.0}}};
}

// Faces the Coriolis term leaves out (the solid faces of immersed bodies: their velocity is the body's),
// per component in the layout of SolidMask::face_body (flow/immersed_bodies.hpp): flag[d][i + nx (j
// + ny k)] for the high-d face of cell (i, j, k). Empty: none (one rank only).
struct FrameExemptFaces {
  std::array<int, 3> n{};
  std::array<std::vector<std::uint8_t>, 3> flag;
  bool empty() const { return flag[0].empty(); }
  bool exempt(int d, int i, int j, int k) const {
    return flag[d][static_cast<std::size_t>(i) +
                   static_cast<std::size_t>(n[0]) * (static_cast<std::size_t>(j) +
                                                     static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(k))] != 0;
  }
};

// The Coriolis term in one Runge–Kutta stage, after the explicit update (flow/solver.hpp): on the
// faces of boxes[d] (the update boxes) except exempt ones,
//   C_d = −2 (Ω × ū)_d of u = u_{k−1} (ū: the other components interpolated linearly to the face;
//         exact for a linear field);  r_d += C_d (so that R_{k−1} of the next stage includes it);
//   u_next_d += dt_gamma C_d.
// u needs valid ghosts.
void add_coriolis(const Block& block, const RotatingFrame& frame, const VelocityField& u,
                  const std::array<Box, 3>& boxes, double dt_gamma, const FrameExemptFaces& exempt,
                  VelocityField& r, VelocityField& u_next);

// p += ψ(x) at the block's cell centres (the true pressure from the modified one), m²/s².
void add_frame_potential(const Block& block, const RotatingFrame& frame, const Vec3d& v_inf, Field& p);

// (grad ψ)_d at the face of component d of cell (i, j, k) of the grid: the difference of ψ between
// the cell centres on either side over their distance (1/s² × m = m/s²).
double frame_potential_gradient(const Grid& grid, const RotatingFrame& frame, const Vec3d& v_inf, int d, int i, int j,
                                int k);

}  // namespace fast::flow
