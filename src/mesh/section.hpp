#pragma once
// Measuring a closed triangle mesh the way a person is measured with tape, caliper and camera:
// plane sections, their girth and breadth, and silhouette (projected) areas.
//
//   section:    the points where the mesh's edges cross the plane z = h (frame of the mesh), as
//               (x, y); a triangle with a vertex exactly on the plane contributes that vertex.
//   girth:      perimeter of the convex hull of a section, m — a tape drawn tight around a body
//               spans its concavities (between the buttocks, under the arms), so it reads the hull.
//   breadth:    extent of a section along y (depth: along x), m — an anthropometer's blades.
//   silhouette: area of the union of the triangles projected along one axis, m², by counting the
//               centres of square pixels of side `pixel_m` inside any projected triangle. The error
//               is of order perimeter × pixel / 2 and random in sign; 1 mm pixels give < 0.1 % on
//               a body.
// `tags` selects triangles by tag name (empty: all triangles).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mesh/triangle_mesh.hpp"

namespace fast::mesh {

template <class F>
std::vector<Eigen::Vector2d> horizontal_section(const TriangleMesh<F>& mesh, double z,
                                                const std::vector<std::string>& tags = {});

// Convex hull perimeter of 2-D points (0 for fewer than two points).
double hull_perimeter(std::vector<Eigen::Vector2d> points);

// Extent of the points along their x (axis 0) or y (axis 1), m (0 when empty).
double extent(const std::vector<Eigen::Vector2d>& points, int axis);

// Volume of the part of a closed, outward-oriented mesh below the plane z = h, m³ (a dissection's
// cut): Σ over the triangles clipped to z <= h of the signed tetrahedra (a·(b×c))/6 with the apex
// at a point of the plane, where the cut face itself contributes nothing.
template <class F>
double volume_below(const TriangleMesh<F>& mesh, double h, const std::vector<std::string>& tags = {});

// Area of the mesh's shadow on the plane normal to `axis` (0 = x, 1 = y, 2 = z).
template <class F>
double silhouette_area(const TriangleMesh<F>& mesh, int axis, double pixel_m = 1e-3,
                       const std::vector<std::string>& tags = {});

}  // namespace fast::mesh
