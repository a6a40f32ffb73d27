#pragma once
// Boolean union of closed triangle shells: one closed, consistently outward oriented,
// self-intersection-free 2-manifold bounding every point inside at least one shell.
//
// Input coordinates are first snapped to the grid 2^(e − 24) m, with 2^e ≥ the largest |coordinate|
// (1.2e-7 m for a body within ±2 m): every grid point is exact in float32, and coordinates that
// differ only by round-off (1e-18 m) become equal, so contacts are exact instead of slivers that the
// rounding of the result would fold over. Each shell is checked after snapping.
//
// Method: CGAL's Polygon Mesh Processing corefinement (CGAL::Polygon_mesh_processing::
// corefine_and_compute_union) on Surface_mesh with CGAL::Exact_predicates_exact_constructions_kernel:
// the intersection curves are computed with exact (lazy rational) coordinates and stay exact through
// every union step, so shells that touch (coplanar faces, coincident vertices and edges) are
// classified exactly; the result is rounded once, at the end, to double (or to float32, the precision
// of binary STL and GLB). Rounding can merge distinct exact points that lie closer than its unit (an
// intersection point next to a vertex); the zero-length edges and zero-area triangles this makes are
// removed (CGAL::Polygon_mesh_processing::remove_degenerate_faces); a sliver that rounding folds over
// its neighbour (float32: an intersection curve within 1e-7 m of an edge) is re-triangulated locally
// by CGAL::Polygon_mesh_processing::experimental::remove_self_intersections (new faces take a
// neighbour's tag). The rounded result is checked again (closed, free of self-intersections, positive
// volume, all with exact predicates). The shells are merged in a
// balanced binary tree (pairs of neighbours in the given order, then pairs of pairs, ...), so each
// triangle takes part in about log2(n) unions instead of n.
//
// Shells that touch only at a vertex or along an edge have a union that is not a 2-manifold: such a
// step is retried with the second operand enlarged about its box centre so that its farthest point
// moves 20 k µm, k = 1, 2, 3 (the contact becomes a small overlap; faces it shares with the first
// operand overlap too, no gap opens; UnionStats::perturbed_steps counts them).
//
// Units and frame: coordinates in metres, in the frame of the input (the output is in the same
// frame; nothing is moved or scaled). Tags: every output triangle lies inside one input triangle and
// carries that triangle's tag name (the shell, segment, joint filler or equipment item it came from),
// merged by name into the output's tag_names.
//
// Failure modes (fast::InputError, one line, naming the shell by its first tag name or "shell <i>"):
// an empty shell, bad vertex indices, a shell that is not a closed 2-manifold (CGAL::is_closed, or a
// face that cannot be added: non-manifold edge or vertex), one that self-intersects
// (CGAL::Polygon_mesh_processing::does_self_intersect), one of negative volume (inside out); a union
// step whose result is not a 2-manifold even after the three moves names the shells of both operands
// (fast::RuntimeError); a rounded result that is not closed or self-intersects is a fast::RuntimeError naming the first
// pair of triangles and their tags.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "mesh/triangle_mesh.hpp"

namespace fast::mesh {

struct UnionOptions {
  // Round the result to float32 (what binary STL and GLB store) instead of double, and check it so.
  bool float32 = false;
  // Called after each union step with (steps done, steps in all: shells − 1); returning false stops
  // the union there (a RuntimeError "mesh union: stopped on request after k of n steps"). For a
  // caller that reports progress or lets the user cancel (fast gui); a step itself cannot be cut short.
  std::function<bool(std::size_t, std::size_t)> on_step;
};

struct UnionStats {
  std::size_t shells = 0;              // input shells
  std::size_t input_triangles = 0;     // total over the input shells
  std::size_t union_steps = 0;         // corefinements run (shells − 1)
  std::size_t perturbed_steps = 0;     // retries with the second operand enlarged by 20-60 µm
  double seconds_check = 0;            // input checks (closedness, self-intersection), wall s
  double seconds_union = 0;            // corefinement and union, wall s
  double snap_grid_m = 0;              // the grid the input coordinates were snapped to, m
  std::size_t removed_degenerate = 0;  // triangles removed after rounding (zero area)
  std::size_t repairs = 0;             // passes of the self-intersection repair after rounding
  double seconds_round = 0;            // rounding, repair and the final checks, wall s
  double seconds_total = 0;            // everything, wall s
};

// The union of `shells` (each one closed, outward oriented and free of self-intersections; they may
// overlap, touch or nest). `stats`, when given, receives the counts and timings.
template <class Frame>
TriangleMesh<Frame> mesh_union(const std::vector<TriangleMesh<Frame>>& shells, const UnionOptions& options = {},
                               UnionStats* stats = nullptr);

// The number of pairs of triangles that intersect other than in a shared edge or vertex
// (CGAL::Polygon_mesh_processing::self_intersections on the coordinates as they are, exact predicates),
// for checks of files read back. InputError for a mesh with bad indices or non-manifold connectivity.
template <class Frame>
std::size_t count_self_intersections(const TriangleMesh<Frame>& mesh);

}  // namespace fast::mesh
