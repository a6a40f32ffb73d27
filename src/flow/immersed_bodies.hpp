#pragma once
// Immersed bodies of the flow solver: closed triangle meshes placed in the CFD
// frame, checked, and turned into a stair-step solid mask of the grid's cells and faces.
//
// Placement: p_cfd = R (s p_body) + t, with the scale s (unit conversion, e.g. 0.001 for mm), the
// rigid transform (R, t) of core/frames.hpp (typically R = body_to_cfd(α_ref, β_ref)) and the body's
// reference point (its cg, in body axes and metres after scaling) about which its moment is taken.
//
// Stair-step classification (the paper, section III.A): a cell is solid when its centre is inside a
// body (mesh/inside_outside.hpp: exact ray crossings along grid lines; overlapping shells of one mesh
// and overlapping bodies form a union); a face is solid when either of its two cells is, so the
// stair-step surface is made of whole cell faces between a fluid and a solid cell and every solid
// cell has zero flux through all its faces. Where bodies overlap, a cell belongs to the first body.
//
// Checks before any time step (fast::InputError, one line naming the body): an invalid mesh (open,
// inverted, non-manifold, degenerate, non-finite: mesh/mesh_check.hpp, says where); a body larger
// than the domain (with the scale that would fit, for a unit mistake); a body outside the domain;
// a body with no solid cell (smaller than the grid resolves); fewer than `min_fluid_cells` fluid
// cells between a body and a non-periodic domain face.
//
// Layout: per-cell arrays indexed c = i + nx*(j + ny*k); body id 0 = fluid, b+1 = body b. Face
// arrays use the solver's staggered convention (flow/grid.hpp): face_body[d][i + nx*(j + ny*k)] is
// the face on the high-d side of cell (i, j, k); low domain faces are never solid (they are
// boundaries).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/frames.hpp"
#include "flow/grid.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/triangle_mesh.hpp"

namespace fast::flow {

struct BodyPlacement {
  double scale = 1.0;                                              // applied first, about the body origin
  RigidTransform<frame::Cfd, frame::Body> transform{};             // body → CFD (m)
  Eigen::Vector3d reference_point_body = Eigen::Vector3d::Zero();  // moment reference (cg), body axes, m (after scale)
};

struct ImmersedBody {
  std::string name;
  mesh::TriangleMesh<frame::Cfd> surface;                     // placed, m
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();  // CFD axes, m
  mesh::MeshReport report;                                    // of the mesh as given
  // rad/s, CFD axes: the surface moves at spin × (x − reference_point) while the shape stays (a
  // body of revolution spinning about its axis); zero: at rest
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();
};

// Scale, rotate and translate a body mesh into the CFD frame; validate it first (InputError naming
// `name` and `origin`, e.g. the file).
ImmersedBody place_body(std::string name, const mesh::TriangleMesh<frame::Body>& mesh, const BodyPlacement& placement,
                        const std::string& origin = "");

struct SolidMask {
  std::array<int, 3> n{};                              // cells per direction
  std::vector<std::uint8_t> cell_body;                 // (cells) 0 fluid, b+1 body b
  std::array<std::vector<std::uint8_t>, 3> face_body;  // per direction (cells): high-d face of each cell
  std::vector<std::size_t> solid_cells_per_body;       // (bodies)
  std::size_t solid_cells() const;
  // 1 where solid, for VremanModel::set_solid_cells and the VTK output: the cells of the box of
  // `local` cells from global cell `offset` (a rank's block), index i + lx*(j + ly*k); all cells
  // when `local` is zero.
  std::vector<std::uint8_t> solid_cells_mask(std::array<int, 3> offset = {}, std::array<int, 3> local = {}) const;
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(n[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(k));
  }
};

struct MaskOptions {
  int min_fluid_cells = 2;  // fluid cells required between a body and each non-periodic domain face
  // a body must cover a cell centre (stair-step); false: a thinner body is allowed (the sharp
  // method sees it through its velocity points, flow/sharp_forcing.hpp)
  bool require_solid_cell = true;
};

// Classify the grid against the bodies and check their size and position (see above).
SolidMask build_solid_mask(const Grid& grid, const std::vector<ImmersedBody>& bodies, const MaskOptions& options = {});

}  // namespace fast::flow
