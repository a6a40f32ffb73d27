#include "flow/immersed_bodies.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "mesh/inside_outside.hpp"

namespace fast::flow {

namespace {

const char* axis_name(int d) {
  return d == 0 ? "x" : (d == 1 ? "y" : "z");
}

// The conventional unit factors, largest first, for the "unit mistake" hint.
double suggested_scale(double body_size, double domain_size) {
  for (double s : {0.3048, 0.0254, 0.01, 0.001})
    if (body_size * s <= 0.9 * domain_size) return s;
  return 0.5 * domain_size / body_size;  // no usual unit fits: half the domain
}

// The mesh unit of a conventional factor ("a mesh in mm"), or "" for another factor.
std::string unit_of_scale(double s) {
  if (s == 0.3048) return ", a mesh in feet,";
  if (s == 0.0254) return ", a mesh in inches,";
  if (s == 0.01) return ", a mesh in cm,";
  if (s == 0.001) return ", a mesh in mm,";
  return "";
}

}  // namespace

ImmersedBody place_body(std::string name, const mesh::TriangleMesh<frame::Body>& m, const BodyPlacement& p,
                        const std::string& origin) {
  const std::string what = fmt::format("body '{}'{}", name, origin.empty() ? "" : " (" + origin + ")");
  if (!(p.scale > 0) || !std::isfinite(p.scale))
    throw InputError(
        ErrorContext{.key = what + " scale", .value = fmt::format("{}", p.scale), .expected = "a positive number"});
  ImmersedBody b;
  b.name = std::move(name);
  b.report = mesh::check_mesh(m);
  mesh::require_valid_solid(b.report, what);
  b.surface.triangles = m.triangles;
  b.surface.tags = m.tags;
  b.surface.tag_names = m.tag_names;
  b.surface.vertices.reserve(m.vertices.size());
  for (const auto& v : m.vertices)
    b.surface.vertices.push_back(p.transform.apply_point(Vec3<frame::Body>(p.scale * v)).v);
  b.reference_point = p.transform.apply_point(Vec3<frame::Body>(p.reference_point_body)).v;
  return b;
}

std::size_t SolidMask::solid_cells() const {
  std::size_t s = 0;
  for (auto n : solid_cells_per_body) s += n;
  return s;
}

std::vector<std::uint8_t> SolidMask::solid_cells_mask(std::array<int, 3> offset, std::array<int, 3> local) const {
  if (local == std::array<int, 3>{}) local = n, offset = {};
  std::vector<std::uint8_t> m;
  m.reserve(static_cast<std::size_t>(local[0]) * local[1] * local[2]);
  for (int k = 0; k < local[2]; ++k)
    for (int j = 0; j < local[1]; ++j)
      for (int i = 0; i < local[0]; ++i)
        m.push_back(cell_body[index(i + offset[0], j + offset[1], k + offset[2])] ? 1 : 0);
  return m;
}

SolidMask build_solid_mask(const Grid& g, const std::vector<ImmersedBody>& bodies, const MaskOptions& opt) {
  if (bodies.size() > 254) throw InputError(ErrorContext{.key = "bodies", .detail = "at most 254 bodies"});
  SolidMask mask;
  mask.n = {g.n(0), g.n(1), g.n(2)};
  const std::size_t cells = static_cast<std::size_t>(g.cells());
  mask.cell_body.assign(cells, 0);
  mask.solid_cells_per_body.assign(bodies.size(), 0);
  std::array<std::vector<double>, 3> centres;
  for (int d = 0; d < 3; ++d)
    for (int i = 0; i < g.n(d); ++i) centres[static_cast<std::size_t>(d)].push_back(g.axes[d].centre(i));
  const mesh::LatticeAxes lattice{centres[0], centres[1], centres[2]};

  std::vector<std::uint8_t> inside(cells);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& body = bodies[b];
    const mesh::BoundingBox bb = body.surface.bounds();
    // size and position against the domain
    for (int d = 0; d < 3; ++d) {
      const double size = bb.size()[d], length = g.axes[d].length();
      if (size > length)
        throw InputError(ErrorContext{
            .key = fmt::format("body '{}'", body.name),
            .detail = fmt::format("it is {:.4g} m across in {} but the domain is {:.4g} m: a unit mistake? "
                                  "(scale = {:g}{} would make it {:.4g} m)",
                                  size, axis_name(d), length, suggested_scale(size, length),
                                  unit_of_scale(suggested_scale(size, length)), size * suggested_scale(size, length))});
      if (bb.hi[d] < g.axes[d].min() || bb.lo[d] > g.axes[d].max())
        throw InputError(ErrorContext{
            .key = fmt::format("body '{}'", body.name),
            .detail = fmt::format("it lies outside the domain: {} from {:.4g} to {:.4g} m, domain {:.4g} to {:.4g} m",
                                  axis_name(d), bb.lo[d], bb.hi[d], g.axes[d].min(), g.axes[d].max())});
    }
    std::fill(inside.begin(), inside.end(), 0);
    mesh::classify_lattice_into(body.surface.vertices, body.surface.triangles, lattice, inside);
    std::size_t count = 0;
    std::array<int, 3> lo{g.n(0), g.n(1), g.n(2)}, hi{-1, -1, -1};
    for (int k = 0; k < g.n(2); ++k)
      for (int j = 0; j < g.n(1); ++j)
        for (int i = 0; i < g.n(0); ++i) {
          const std::size_t c = mask.index(i, j, k);
          if (!inside[c]) continue;
          const int idx[3] = {i, j, k};
          for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], idx[d]), hi[d] = std::max(hi[d], idx[d]);
          if (mask.cell_body[c] == 0) {
            mask.cell_body[c] = static_cast<std::uint8_t>(b + 1);
            ++count;
          }
        }
    mask.solid_cells_per_body[b] = count;
    if (hi[0] < 0 && !opt.require_solid_cell) continue;
    if (hi[0] < 0)
      throw InputError(ErrorContext{
          .key = fmt::format("body '{}'", body.name),
          .detail = fmt::format("it covers no cell centre: it is {:.3g} × {:.3g} × {:.3g} m, smaller than the grid "
                                "resolves there (refine the grid or check the scale)",
                                bb.size().x(), bb.size().y(), bb.size().z())});
    for (int d = 0; d < 3; ++d) {
      if (g.axes[d].periodic) continue;
      const int gap_lo = lo[d], gap_hi = g.n(d) - 1 - hi[d];
      for (int side = 0; side < 2; ++side) {
        const int gap = side ? gap_hi : gap_lo;
        if (gap < opt.min_fluid_cells)
          throw InputError(ErrorContext{
              .key = fmt::format("body '{}'", body.name),
              .detail =
                  fmt::format("it leaves {} fluid cell(s) between it and the {}_{} boundary (at least {} needed): "
                              "move it or enlarge the domain",
                              gap, axis_name(d), side ? "max" : "min", opt.min_fluid_cells)});
      }
    }
  }

  // faces: solid when either neighbouring cell is (the high-d face of cell c separates c and c + e_d)
  for (int d = 0; d < 3; ++d) {
    auto& fb = mask.face_body[static_cast<std::size_t>(d)];
    fb.assign(cells, 0);
    const bool periodic = g.axes[d].periodic;
    for (int k = 0; k < g.n(2); ++k)
      for (int j = 0; j < g.n(1); ++j)
        for (int i = 0; i < g.n(0); ++i) {
          std::array<int, 3> nb{i, j, k};
          nb[d] += 1;
          if (nb[d] >= g.n(d)) {
            if (!periodic) continue;  // a domain face: a boundary, never solid
            nb[d] = 0;
          }
          const std::size_t c = mask.index(i, j, k);
          const std::uint8_t here = mask.cell_body[c], there = mask.cell_body[mask.index(nb[0], nb[1], nb[2])];
          fb[c] = here ? here : there;
        }
  }
  return mask;
}

}  // namespace fast::flow
