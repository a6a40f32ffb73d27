#pragma once
// Sharp-interface immersed bodies: interpolated direct forcing (Fadlun et al., J. Comput. Phys. 161
// (2000) 35; Balaras, Comput. Fluids 33 (2004) 375), `[immersed] method = "sharp"`.
//
// Points: the staggered velocity points of component d (u_d at the high-d face of cell (i, j, k),
// flow/grid.hpp) are classified against the bodies themselves (mesh/inside_outside.hpp on the face
// lattice; on a periodic d the last plane as its image on the low face), not through their two cells
// as the stair-step mask does:
//   interface   outside every body, and the segment to one of its six neighbours of the same
//               component (±e_m) crosses a surface — the neighbour inside, or both outside with a
//               body thinner than the spacing in between;
//   ghost       inside, next to an interface point across the surface;
//   inside      the other points inside: u = u_b (DirectForcing on build_sharp_mask()'s faces);
//   fluid       all others, untouched.
// Interface target, per direction m with a crossing: the surface at distance δ from the point on side
// s, the body's velocity u_w there (spin × (x_w − x_ref), flow/immersed_bodies.hpp), the neighbour R
// on the other side at distance h_R (outside, no crossing):
//   e_m = u_w + (u*_R − u_w) δ / (δ + h_R)        (linear along the grid line: exact for a velocity
//                                                 linear in space, second order for a smooth one);
// surfaces on both sides (a gap narrower than two spacings): e_m = (u_w+ δ− + u_w− δ+) / (δ+ + δ−);
// no usable R (a domain edge): e_m = u_w. The target is Σ w_m e_m / Σ w_m with w_m = 1 / δ_m (the
// nearest surface weighs most; any convex combination of second-order estimates stays second
// order). The u*_R are the predicted velocities of the stage before forcing (one Jacobi pass: the
// result depends neither on the order of the points nor on the rank layout).
// Ghost target, per interface neighbour P across the surface (δ_P from P, δ_G from the ghost): the
// same line continued into the body, u_G = u_w − (T_P − u_w) δ_G / δ_P (T_P: P's target; bounded,
// since T_P − u_w = O(δ_P)), weighted 1 / δ_G over its neighbours. The ghosts make the velocity
// that the fluid's stencils and the continuity of the cut cells see continuous and linear across the
// surface; with u_b there instead (plain interpolated forcing) the sphere's drag converged at first
// order only (docs/les.md). The ghosts read the interface values after a halo exchange.
// Loads: as DirectForcing — each forced point's removed momentum (u* − target) V_face and its moment
// about the body's reference point go to the body of its nearest surface.
// Limits: a body must not cross a periodic seam (the crossings of the wrap-around segment are not
// sought); its shape is fixed (spin moves the surface tangentially only), so no point changes class.
//
// Surface integration (the independent cross-check, triangle_surface_loads): on every triangle
// (centroid x_c, outward unit normal n, area A), two probes at x_c + ℓ n and x_c + 2ℓ n,
// ℓ = |(n_x w_x, n_y w_y, n_z w_z)| with w the widths of the cell holding x_c
// (the cell's width along n), trilinearly interpolated from the cell-centred p
// and the staggered u; the wall pressure by linear extrapolation, p_w = 2 p_1 − p_2, and the wall
// shear of a profile quadratic in the wall distance through u_w, u_1, u_2:
//   ∂u/∂n = (4 (u_1 − u_w) − (u_2 − u_w)) / (2 ℓ),   F = Σ_t (−p_w n + ν (∂u/∂n)_tangential) A.
// Exact for a linear p; second order for a smooth one. Per unit density (m^4/s²).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "flow/block.hpp"
#include "flow/boundary.hpp"
#include "flow/field.hpp"
#include "flow/grid.hpp"
#include "flow/hooks.hpp"
#include "flow/immersed_bodies.hpp"
#include "flow/immersed_forcing.hpp"
#include "flow/rotating_frame.hpp"

namespace fast::flow {

// The cells as build_solid_mask() classifies them (cell centres inside a body; a body thinner than
// the cells may cover none), the faces by their own point (face_body[d] = body + 1 of the u_d point
// when inside, else 0). InputError as build_solid_mask(), and for a body no velocity point sees
// (no point inside it and no grid segment crossing it).
SolidMask build_sharp_mask(const Grid& grid, const std::vector<ImmersedBody>& bodies, const MaskOptions& options = {});

class SharpForcing : public ForcingHook {
 public:
  // mask from build_sharp_mask(); with a block, the points this block owns (local indices).
  SharpForcing(const Grid& grid, const std::vector<ImmersedBody>& bodies, const SolidMask& mask,
               const Block* block = nullptr);
  bool runs_on_blocks() const override { return true; }
  std::string name() const override { return "sharp-interface-forcing"; }
  std::vector<std::string> bodies() const override { return inner_.bodies(); }
  // u_star's ghosts must be valid (the solver applies the boundaries before the forcing).
  void apply(const Grid& grid, const ForcingStage& stage, VelocityField& u_star, std::vector<BodyLoad>& loads) override;
  // DirectForcing::set_frame, over every forced point (inside, interface, ghost): in a rotating
  // frame the loads get each stage's dt_stage × (−Σ (grad ψ) V) of those points.
  void set_frame(const Grid& grid, const RotatingFrame& frame, const Vec3d& v_inf);
  // The whole grid's forced points (inside, ghost and interface; body + 1, else 0) per component,
  // for FlowSolver::set_frame_exempt_faces: the Coriolis term stays off them, so that the forcing
  // integral does not count the fictitious force on their fluid as a load on the body.
  const std::array<std::vector<std::uint8_t>, 3>& forced_points() const { return forced_; }
  std::size_t inside_points() const { return inner_.solid_faces(); }
  std::size_t interface_points() const { return points_.size(); }
  std::size_t ghost_points() const { return ghosts_.size(); }

  // One interface or ghost point: target = constant + Σ coefficient_t u_d(i − s_t e_{m_t}) (local
  // indices; u* for an interface point, the interface targets for a ghost).
  struct Term {
    int m, s;
    double coefficient;
  };
  struct Point {
    int d, i, j, k;
    int body;
    double volume;        // m^3, the staggered control volume
    Eigen::Vector3d arm;  // x − x_ref, m
    double constant;      // m/s
    std::array<Term, 6> terms;
    int n_terms;
  };
  const std::vector<Point>& points() const { return points_; }
  const std::vector<Point>& ghosts() const { return ghosts_; }

 private:
  DirectForcing inner_;
  Block block_;
  std::vector<Point> points_, ghosts_;
  std::vector<double> targets_, ghost_targets_;
  std::array<std::vector<std::uint8_t>, 3> forced_;
  std::vector<Eigen::Vector3d> frame_force_, frame_moment_;  // of the interface and ghost points
};

// The loads of the fluid on each body by surface integration over its triangles (above), from u
// and p (both with their ghosts valid, as the solver leaves them after a step) of this rank's block, summed over the
// ranks: every rank gets the whole bodies' loads. nu: the molecular viscosity (m²/s). The convective part is zero;
// `area` is the mesh's.
std::vector<SurfaceLoad> triangle_surface_loads(const Block& block, const Grid& grid,
                                                const std::vector<ImmersedBody>& bodies, const VelocityField& u,
                                                const Field& p, double nu);

}  // namespace fast::flow
