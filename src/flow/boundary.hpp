#pragma once
// Boundary conditions of the velocity, one per domain face, and the ghost fill
// that realises them on the staggered grid.
//
//   periodic   both faces of the direction, ghosts are the periodic images
//   inflow     Dirichlet: the given velocity vector (any direction: the free stream at any alpha,
//              beta); its normal component is the boundary-face velocity, the tangential ones
//              are imposed through the ghost (u_ghost = 2 u_b - u_inside)
//   outflow    convective: d u_n/dt + U_c d u_n/dn = 0 on the face, U_c the mean outflow speed;
//              tangential components zero-gradient; after each stage the outflow faces get a
//              uniform correction so that the net flux through the boundary is zero (the
//              Neumann pressure problem is then compatible)
//   free_slip  u_n = 0, zero shear (tangential zero-gradient)
//   wall       no-slip, u_n = 0 and the tangential velocity of the wall (moving lid), m/s
// In a rotating frame (BoundarySet::frame, flow/rotating_frame.hpp) the inflow value at a point x
// is V∞ − Ω × (x − c) (V∞ the face's velocity, the same on every inflow face) and outflow faces
// extrapolate the tangential deviation from that far field; walls turn with the frame.
// The pressure is periodic in periodic directions and homogeneous Neumann everywhere else.

#include <array>
#include <string>

#include "flow/block.hpp"
#include "flow/field.hpp"
#include "flow/rotating_frame.hpp"

namespace fast::flow {

enum class BoundaryType { periodic, inflow, outflow, free_slip, wall };
std::string to_string(BoundaryType t);

struct FaceBoundary {
  BoundaryType type = BoundaryType::periodic;
  std::array<double, 3> velocity{};  // m/s: inflow vector, or wall velocity (tangential); else 0
};

// Faces in the order x_min, x_max, y_min, y_max, z_min, z_max: face(d, side) = 2 d + side.
struct BoundarySet {
  std::array<FaceBoundary, 6> faces{};
  RotatingFrame frame{};  // the frame the velocities are relative to (inactive: inertial)
  const FaceBoundary& face(int d, int side) const { return faces[static_cast<std::size_t>(2 * d + side)]; }
  bool periodic(int d) const { return faces[static_cast<std::size_t>(2 * d)].type == BoundaryType::periodic; }
  std::array<bool, 3> periodic_axes() const { return {periodic(0), periodic(1), periodic(2)}; }
  bool has_outflow() const;
  bool has_inflow() const;
  // V∞: the velocity of the inflow faces (the first one's; zero without an inflow face), m/s
  Vec3d free_stream() const;
  // The far field at x (m): V∞ − Ω × (x − c), m/s
  Vec3d far_field(const Vec3d& x) const;
  static const char* face_name(int f);  // "x_min" ...
};

// Fill the ghosts of the three velocity components (and set Dirichlet boundary-face values) for
// the boundary set: per direction the halo exchange (flow/block.hpp), then the conditions on the
// domain faces this block touches. Outflow boundary-face normal values are left as they are (advanced by
// advance_outflow()). Directions are filled x, y, z in turn over the full extent of the others,
// so edge and corner ghosts are consistent.
void apply_velocity_boundaries(const Block& block, const BoundarySet& bc, VelocityField& u);

// Ghosts of a cell-centred scalar: periodic images, zero gradient at other faces.
void fill_scalar_ghosts(const Block& block, const BoundarySet& bc, Field& s);

// Advance the normal velocity on outflow faces by the convective condition over dt (s), from the
// current values (explicit Euler, called once per stage with the stage's time share).
void advance_outflow(const Block& block, const BoundarySet& bc, VelocityField& u, double dt);
// The same reading `u` and writing the outflow faces of `u_next` (another field).
void advance_outflow(const Block& block, const BoundarySet& bc, const VelocityField& u, VelocityField& u_next,
                     double dt);

// Net volume flux out of the domain through all boundary faces (m^3/s), summed over all ranks.
double net_outflow(const Block& block, const BoundarySet& bc, const VelocityField& u);

// Add a uniform normal velocity to the outflow faces so that the net outflow is zero.
// Returns the correction applied (m/s, outward).
double balance_outflow(const Block& block, const BoundarySet& bc, VelocityField& u);

}  // namespace fast::flow

namespace fast::flow {
// The block of the whole grid with the periodic directions of the boundary set (one rank).
inline Block whole_block(const Grid& grid, const BoundarySet& bc) {
  return Block::whole(grid, bc.periodic_axes());
}
}  // namespace fast::flow
