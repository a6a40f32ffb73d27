// Union of closed shells by CGAL corefinement (the only translation unit that includes CGAL: it
// compiles slowly). See mesh_union.hpp for the method, the units and the failure modes.
#include "mesh/mesh_union.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <utility>

#include "core/error.hpp"

namespace fast::mesh {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Exact = CGAL::Exact_predicates_exact_constructions_kernel;       // the union, exact throughout
using Filtered = CGAL::Exact_predicates_inexact_constructions_kernel;  // checks of double input
using ExactMesh = CGAL::Surface_mesh<Exact::Point_3>;
using CheckMesh = CGAL::Surface_mesh<Filtered::Point_3>;
using Face = ExactMesh::Face_index;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One shell in CGAL form with its output-tag per face and the names of the shells merged into it.
struct Operand {
  ExactMesh mesh;
  std::vector<std::string> names;
};

// Name of shell i for messages: its first tag name, else "shell <i>".
template <class Frame>
std::string shell_name(const TriangleMesh<Frame>& s, std::size_t i) {
  if (!s.tags.empty() && !s.tag_names.empty()) {
    const auto t = static_cast<std::size_t>(s.tags.front());
    if (t < s.tag_names.size()) return s.tag_names[t];
  }
  return fmt::format("shell {}", i);
}

// Build a Surface_mesh from indexed triangles; false when a face cannot be added (non-manifold).
template <class SM>
bool build(SM& sm, const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<std::int32_t, 3>>& tri,
           std::vector<typename SM::Face_index>* faces = nullptr) {
  using P = typename SM::Point;
  sm.reserve(static_cast<typename SM::size_type>(v.size()), static_cast<typename SM::size_type>(3 * tri.size() / 2),
             static_cast<typename SM::size_type>(tri.size()));
  for (const auto& p : v) sm.add_vertex(P(p.x(), p.y(), p.z()));
  for (const auto& t : tri) {
    const auto f = sm.add_face(typename SM::Vertex_index(static_cast<typename SM::size_type>(t[0])),
                               typename SM::Vertex_index(static_cast<typename SM::size_type>(t[1])),
                               typename SM::Vertex_index(static_cast<typename SM::size_type>(t[2])));
    if (f == SM::null_face()) return false;
    if (faces) faces->push_back(f);
  }
  return true;
}

// Copies the tag of a face to the faces made from it: sub-faces of a split face, and faces copied
// from one operand into the output. The visitor is copied by CGAL, so its state is shared.
struct TagVisitor : PMP::Corefinement::Default_visitor<ExactMesh> {
  std::shared_ptr<std::int32_t> pending = std::make_shared<std::int32_t>(-1);
  static ExactMesh::Property_map<Face, std::int32_t> tags(const ExactMesh& m) {
    return m.property_map<Face, std::int32_t>("f:tag").first;
  }
  void before_subface_creations(Face f, ExactMesh& m) { *pending = tags(m)[f]; }
  void after_subface_created(Face f, ExactMesh& m) { tags(m)[f] = *pending; }
  void after_face_copy(Face from, const ExactMesh& src, Face to, ExactMesh& dst) { tags(dst)[to] = tags(src)[from]; }
};

// Check one input shell and convert it to the exact kernel with an output tag per face.
template <class Frame>
Operand convert(const TriangleMesh<Frame>& s, std::size_t i, double grid, TriangleMesh<Frame>& out) {
  const std::string name = shell_name(s, i);
  const auto fail = [&](const std::string& why) {
    throw InputError(ErrorContext{.key = "mesh union", .value = name, .expected = why});
  };
  if (s.triangles.empty()) fail("a closed shell (it has no triangle)");
  for (const auto& t : s.triangles)
    for (const auto k : t)
      if (k < 0 || static_cast<std::size_t>(k) >= s.vertices.size()) fail("valid vertex indices");
  // snap to the grid, then check the snapped shell (filtered exact predicates give exact answers)
  std::vector<Eigen::Vector3d> v = s.vertices;
  for (auto& p : v) p = (p / grid).array().round().matrix() * grid;
  CheckMesh c;
  if (!build(c, v, s.triangles)) fail("a 2-manifold shell (a face has a non-manifold edge or vertex)");
  if (!CGAL::is_closed(c)) fail("a closed shell (it has boundary edges)");
  if (PMP::does_self_intersect(c)) fail("a shell free of self-intersections");
  if (PMP::volume(c) <= 0) fail("an outward oriented shell (its volume is not positive)");

  Operand op;
  op.names = {name};
  std::vector<Face> faces;
  build(op.mesh, v, s.triangles, &faces);
  auto tag = op.mesh.add_property_map<Face, std::int32_t>("f:tag", -1).first;
  for (std::size_t t = 0; t < faces.size(); ++t) {
    const std::string& tn =
        s.tags.empty() || s.tag_names.empty() ? name : s.tag_names[static_cast<std::size_t>(s.tags[t])];
    tag[faces[t]] = out.tag_index(tn);
  }
  return op;
}

}  // namespace

template <class Frame>
TriangleMesh<Frame> mesh_union(const std::vector<TriangleMesh<Frame>>& shells, const UnionOptions& options,
                               UnionStats* stats) {
  const auto t0 = Clock::now();
  UnionStats st;
  st.shells = shells.size();
  TriangleMesh<Frame> out;
  if (shells.empty()) throw InputError(ErrorContext{.key = "mesh union", .expected = "at least one shell"});

  // 1. snap every coordinate to the grid 2^(e − 24) m, 2^e ≥ the largest |coordinate|: a float32
  //    holds every grid point exactly, and coordinates that differ by round-off only (two thighs that
  //    meet in the mid-sagittal plane at y = ±1e-18 m) become equal, so the corefinement sees exact
  //    contacts instead of slivers 1e-18 m thin that any rounding of the result would fold
  double extent = 0;
  for (const auto& sh : shells)
    for (const auto& p : sh.vertices)
      if (p.allFinite()) extent = std::max(extent, p.cwiseAbs().maxCoeff());
  const double grid = std::ldexp(1.0, std::max(std::ilogb(std::max(extent, 1e-30)) + 1, -1000) - 24);
  st.snap_grid_m = grid;
  // 2. check and convert every shell
  std::vector<Operand> level;
  level.reserve(shells.size());
  for (std::size_t i = 0; i < shells.size(); ++i) {
    st.input_triangles += shells[i].size();
    for (const auto& p : shells[i].vertices)
      if (!p.allFinite())
        throw InputError(
            ErrorContext{.key = "mesh union", .value = shell_name(shells[i], i), .expected = "finite coordinates"});
    level.push_back(convert(shells[i], i, grid, out));
  }
  st.seconds_check = seconds_since(t0);

  // 3. balanced tree of unions: (0,1), (2,3), ... then pairs of the results
  const auto t1 = Clock::now();
  TagVisitor visitor;
  while (level.size() > 1) {
    std::vector<Operand> next;
    next.reserve((level.size() + 1) / 2);
    for (std::size_t i = 0; i + 1 < level.size(); i += 2) {
      Operand& a = level[i];
      Operand& b = level[i + 1];
      // the operands are valid (checked above, and exact results of earlier steps), so no
      // self-intersection test here. Shells that touch only at a vertex or along an edge (a neck
      // tilted on its joint, so that its rim meets the torso's end face in one point) have a union
      // that is no 2-manifold: CGAL returns false, or leaves a pinched vertex. Then b is enlarged
      // about its box centre so that its farthest point moves k × 20 µm (k = 1, 2, 3: well above the
      // float32 unit, 0.1 µm, far below the body's 1 mm detail) and tried again: the contact becomes
      // a small overlap, and faces b shares with a overlap too instead of opening a gap.
      const ExactMesh a0 = a.mesh, b0 = b.mesh;
      bool ok = false;
      for (int k = 0; k <= 3 && !ok; ++k) {
        if (k > 0) {
          a.mesh = a0;
          b.mesh = b0;
          const auto box = CGAL::Polygon_mesh_processing::bbox(b.mesh);
          const Exact::Point_3 centre(0.5 * (box.xmin() + box.xmax()), 0.5 * (box.ymin() + box.ymax()),
                                      0.5 * (box.zmin() + box.zmax()));
          const double half_diagonal =
              0.5 * std::sqrt(std::pow(box.xmax() - box.xmin(), 2) + std::pow(box.ymax() - box.ymin(), 2) +
                              std::pow(box.zmax() - box.zmin(), 2));
          const Exact::FT factor(1 + 20e-6 * k / std::max(half_diagonal, 1e-6));
          for (const auto v : b.mesh.vertices()) b.mesh.point(v) = centre + factor * (b.mesh.point(v) - centre);
          ++st.perturbed_steps;
        }
        ok = PMP::corefine_and_compute_union(a.mesh, b.mesh, a.mesh, PMP::parameters::visitor(visitor));
        if (ok) {
          a.mesh.collect_garbage();  // the in-place union leaves removed elements behind
          for (const auto v : a.mesh.vertices())
            if (PMP::is_non_manifold_vertex(v, a.mesh)) {
              ok = false;
              break;
            }
        }
      }
      ++st.union_steps;
      if (options.on_step && !options.on_step(st.union_steps, shells.size() - 1))
        throw RuntimeError(
            fmt::format("mesh union: stopped on request after {} of {} steps", st.union_steps, shells.size() - 1));
      a.names.insert(a.names.end(), b.names.begin(), b.names.end());
      b.mesh.clear();
      next.push_back(std::move(a));
    }
    if (level.size() % 2 == 1) next.push_back(std::move(level.back()));
    level = std::move(next);
  }
  st.seconds_union = seconds_since(t1);

  // 4. round the exact result once (to double, or to float for float32 files), with the tags
  const auto t2 = Clock::now();
  const ExactMesh& u = level.front().mesh;
  const auto tag = TagVisitor::tags(u);
  const auto round = [&](const Exact::FT& x) {
    const double d = CGAL::to_double(CGAL::exact(x));
    return options.float32 ? static_cast<double>(static_cast<float>(d)) : d;
  };
  CheckMesh c;
  auto ctag = c.add_property_map<CheckMesh::Face_index, std::int32_t>("f:tag", -1).first;
  std::vector<CheckMesh::Vertex_index> index(u.number_of_vertices() + u.number_of_removed_vertices());
  for (const auto v : u.vertices()) {
    const auto& p = u.point(v);
    index[v.idx()] = c.add_vertex(Filtered::Point_3(round(p.x()), round(p.y()), round(p.z())));
  }
  for (const auto f : u.faces()) {
    std::array<CheckMesh::Vertex_index, 3> t{};
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(u.halfedge(f), u)) t[static_cast<std::size_t>(k++)] = index[v.idx()];
    const auto g = c.add_face(t[0], t[1], t[2]);
    if (g == CheckMesh::null_face())
      throw RuntimeError(fmt::format("mesh union of {} shells: the result has a non-manifold vertex", shells.size()));
    ctag[g] = tag[f] >= 0 ? tag[f] : out.tag_index("untagged");
  }

  // 5. rounding merges distinct exact points closer than its unit (an intersection point next to a
  //    vertex): collapse the zero-length edges and remove the zero-area triangles this makes; it can
  //    also fold a sliver triangle (an intersection curve passing within the rounding unit of an edge)
  //    over its neighbour: such spots are re-triangulated by CGAL's self-intersection repair (hole
  //    filling of the faces around them, then rounding again), at most three times
  const auto broken = [&](const std::string& why) {
    return RuntimeError(fmt::format("mesh union of {} shells: the result rounded to {} {}", shells.size(),
                                    options.float32 ? "float32" : "double", why));
  };
  std::vector<std::pair<CheckMesh::Face_index, CheckMesh::Face_index>> pairs;
  for (int pass = 0;; ++pass) {
    const std::size_t before = c.number_of_faces();
    PMP::remove_degenerate_faces(c);
    c.collect_garbage();
    st.removed_degenerate += before - c.number_of_faces();
    pairs.clear();
    PMP::self_intersections(c, std::back_inserter(pairs));
    if (pairs.empty() || pass == 3) break;
    ++st.repairs;
    PMP::experimental::remove_self_intersections(c, PMP::parameters::preserve_genus(false));
    c.collect_garbage();
    // new faces take the tag of a tagged neighbour; new vertices are rounded again
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto f : c.faces()) {
        if (ctag[f] >= 0) continue;
        for (const auto h : CGAL::halfedges_around_face(c.halfedge(f), c)) {
          const auto g = c.face(c.opposite(h));
          if (g != CheckMesh::null_face() && ctag[g] >= 0) {
            ctag[f] = ctag[g];
            changed = true;
            break;
          }
        }
      }
    }
    for (const auto v : c.vertices()) {
      const auto& p = c.point(v);
      const auto r = [&](double x) { return options.float32 ? static_cast<double>(static_cast<float>(x)) : x; };
      c.point(v) = Filtered::Point_3(r(p.x()), r(p.y()), r(p.z()));
    }
  }

  // 6. the rounded result must be a closed, self-intersection-free 2-manifold (checked exactly on the
  //    rounded coordinates), else nothing is returned
  if (!CGAL::is_closed(c)) throw broken("is not closed");
  if (!pairs.empty()) {
    const auto where = [&](CheckMesh::Face_index f) {
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      for (const auto v : CGAL::vertices_around_face(c.halfedge(f), c))
        g += Eigen::Vector3d(c.point(v).x(), c.point(v).y(), c.point(v).z()) / 3.0;
      const auto t = ctag[f];
      return fmt::format("'{}' at ({:.6g}, {:.6g}, {:.6g}) m",
                         t >= 0 ? out.tag_names[static_cast<std::size_t>(t)] : "?", g.x(), g.y(), g.z());
    };
    throw broken(fmt::format("self-intersects ({} pairs of triangles, the first between {} and {})", pairs.size(),
                             where(pairs.front().first), where(pairs.front().second)));
  }
  if (PMP::volume(c) <= 0) throw broken("has no positive volume");

  // 7. back to an indexed mesh (only the vertices still in use)
  std::vector<std::int32_t> vid(c.number_of_vertices() + c.number_of_removed_vertices(), -1);
  for (const auto f : c.faces()) {
    std::array<std::int32_t, 3> t{};
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(c.halfedge(f), c)) {
      auto& id = vid[v.idx()];
      if (id < 0) {
        id = static_cast<std::int32_t>(out.vertices.size());
        out.vertices.emplace_back(c.point(v).x(), c.point(v).y(), c.point(v).z());
      }
      t[static_cast<std::size_t>(k++)] = id;
    }
    out.triangles.push_back(t);
    out.tags.push_back(ctag[f] >= 0 ? ctag[f] : out.tag_index("untagged"));
  }
  st.seconds_round = seconds_since(t2);
  st.seconds_total = seconds_since(t0);
  if (stats) *stats = st;
  return out;
}

template <class Frame>
std::size_t count_self_intersections(const TriangleMesh<Frame>& mesh) {
  for (const auto& t : mesh.triangles)
    for (const auto k : t)
      if (k < 0 || static_cast<std::size_t>(k) >= mesh.vertices.size())
        throw InputError(ErrorContext{.key = "self-intersection check", .expected = "valid vertex indices"});
  CheckMesh c;
  if (!build(c, mesh.vertices, mesh.triangles))
    throw InputError(ErrorContext{.key = "self-intersection check", .expected = "a 2-manifold triangle mesh"});
  std::vector<std::pair<CheckMesh::Face_index, CheckMesh::Face_index>> pairs;
  PMP::self_intersections(c, std::back_inserter(pairs));
  return pairs.size();
}

template std::size_t count_self_intersections<frame::Manikin>(const TriangleMesh<frame::Manikin>&);
template std::size_t count_self_intersections<frame::Body>(const TriangleMesh<frame::Body>&);
template std::size_t count_self_intersections<frame::Cfd>(const TriangleMesh<frame::Cfd>&);
template TriangleMesh<frame::Manikin> mesh_union<frame::Manikin>(const std::vector<TriangleMesh<frame::Manikin>>&,
                                                                 const UnionOptions&, UnionStats*);
template TriangleMesh<frame::Body> mesh_union<frame::Body>(const std::vector<TriangleMesh<frame::Body>>&,
                                                           const UnionOptions&, UnionStats*);
template TriangleMesh<frame::Cfd> mesh_union<frame::Cfd>(const std::vector<TriangleMesh<frame::Cfd>>&,
                                                         const UnionOptions&, UnionStats*);

}  // namespace fast::mesh
