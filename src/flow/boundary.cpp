#include "flow/boundary.hpp"

#include <algorithm>
#include <cmath>

#include "flow/launch.hpp"

namespace fast::flow {

std::string to_string(BoundaryType t) {
  switch (t) {
    case BoundaryType::periodic:
      return "periodic";
    case BoundaryType::inflow:
      return "inflow";
    case BoundaryType::outflow:
      return "outflow";
    case BoundaryType::free_slip:
      return "free_slip";
    case BoundaryType::wall:
      return "wall";
  }
  return "?";
}

bool BoundarySet::has_outflow() const {
  for (const auto& f : faces)
    if (f.type == BoundaryType::outflow) return true;
  return false;
}

bool BoundarySet::has_inflow() const {
  for (const auto& f : faces)
    if (f.type == BoundaryType::inflow) return true;
  return false;
}

Vec3d BoundarySet::free_stream() const {
  for (const auto& f : faces)
    if (f.type == BoundaryType::inflow) return f.velocity;
  return {0.0, 0.0, 0.0};
}

Vec3d BoundarySet::far_field(const Vec3d& x) const {
  const Vec3d v = free_stream(), w = frame.rotation_velocity(x);
  return {v[0] - w[0], v[1] - w[1], v[2] - w[2]};
}

const char* BoundarySet::face_name(int f) {
  static const char* names[6] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  return names[f];
}

namespace {

// The plane at index `at` along d, spanning the full extent (ghosts included) of the other two.
Box plane_box(const Field& f, int d, int at) {
  Box b = f.with_ghosts();
  b.lo[d] = at;
  b.hi[d] = at + 1;
  return b;
}

std::ptrdiff_t stride(const Field& f, int d) {
  return d == 0 ? 1 : d == 1 ? f.stride_j() : f.stride_k();
}

// Area of the boundary face at (the other two indices of) idx normal to d, m^2.
double face_area(const Block& b, int d, const std::array<int, 3>& idx) {
  const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
  return b.metrics[d1].w()[idx[d1]] * b.metrics[d2].w()[idx[d2]];
}

// Visit the boundary faces of domain face (d, side) that this block owns: fn(idx) with idx the
// local index of the normal-velocity slot (-1 at the low face, n-1 at the high one).
template <class F>
void for_boundary_faces(const Block& b, int d, int side, F&& fn) {
  if (!b.on_boundary(d, side)) return;
  const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
  const int at = side == 0 ? -1 : b.n(d) - 1;
  for (int q = 0; q < b.n(d2); ++q)
    for (int r = 0; r < b.n(d1); ++r) {
      std::array<int, 3> idx{};
      idx[d] = at;
      idx[d1] = r;
      idx[d2] = q;
      fn(idx);
    }
}

// Coordinate (m) of slot `i` along axis e of the block: a face (the high face of cell i) or a centre.
inline double slot_coordinate(const Block& b, int e, int i, bool face) {
  const AxisMetrics& m = b.metrics[e];
  return face ? m.xc()[i] + 0.5 * m.w()[i] : m.xc()[i];
}

// Position of component c's slot (i, j, k), with the coordinate along d replaced by `along_d`.
inline Vec3d slot_position(const Block& b, int c, int d, double along_d, int i, int j, int k) {
  const int idx[3] = {i, j, k};
  Vec3d x{};
  for (int e = 0; e < 3; ++e) x[e] = e == d ? along_d : slot_coordinate(b, e, idx[e], e == c);
  return x;
}

// The coordinate of domain face (d, side), m.
inline double domain_face_coordinate(const Block& b, int d, int side) {
  const AxisMetrics& m = b.metrics[d];
  return side == 0 ? m.xc()[0] - 0.5 * m.w()[0] : m.xc()[b.n(d) - 1] + 0.5 * m.w()[b.n(d) - 1];
}

// The cell next to a boundary face slot (for its area): index 0 at the low face.
std::array<int, 3> face_cell(std::array<int, 3> idx, int d, int side) {
  if (side == 0) idx[d] = 0;
  return idx;
}

// Sum over this block's outflow faces of area(idx) and of the outward flux (m^2, m^3/s).
struct OutflowSums {
  double area = 0, flux = 0;
};
OutflowSums outflow_sums(const Block& b, const BoundarySet& bc, const VelocityField& u) {
  OutflowSums s;
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      if (bc.face(d, side).type != BoundaryType::outflow) continue;
      const double sign = side == 0 ? -1.0 : 1.0;
      for_boundary_faces(b, d, side, [&](const std::array<int, 3>& idx) {
        const double a = face_area(b, d, face_cell(idx, d, side));
        s.area += a;
        s.flux += sign * u[d](idx[0], idx[1], idx[2]) * a;
      });
    }
  double both[2] = {s.area, s.flux};
  b.reducer.sum(both);
  return {both[0], both[1]};
}

}  // namespace

void apply_velocity_boundaries(const Block& b, const BoundarySet& bc, VelocityField& u) {
  for (int d = 0; d < 3; ++d) {
    for (int c = 0; c < 3; ++c) exchange_halos(u[c], b, d);
    const int n = b.n(d);
    for (int side = 0; side < 2; ++side) {
      if (!b.on_boundary(d, side)) continue;
      const FaceBoundary& fb = bc.face(d, side);
      // normal component: boundary face at index -1 (low) or n-1 (high); the ghost beyond the
      // high face copies the boundary value (not used by the interior stencils)
      {
        auto v = u[d].view();
        const std::ptrdiff_t sd = stride(u[d], d);
        const bool set = fb.type != BoundaryType::outflow;
        const double value = fb.type == BoundaryType::inflow ? fb.velocity[d] : 0.0;
        const bool turning = fb.type == BoundaryType::inflow && bc.frame.active();
        const double xd = domain_face_coordinate(b, d, side);
        for_each(plane_box(u[d], d, side == 0 ? -1 : n - 1), [&](int i, int j, int k) {
          const std::ptrdiff_t o = v.offset(i, j, k);
          if (turning)
            v.p[o] = value - bc.frame.rotation_velocity(slot_position(b, d, d, xd, i, j, k))[d];
          else if (set)
            v.p[o] = value;
          if (side == 1) v.p[o + sd] = v.p[o];
        });
      }
      // tangential components: ghost cell at -1 or n
      for (int c = 0; c < 3; ++c) {
        if (c == d) continue;
        auto v = u[c].view();
        const std::ptrdiff_t to_inside = stride(u[c], d) * (side == 0 ? 1 : -1);
        const bool dirichlet = fb.type == BoundaryType::inflow || fb.type == BoundaryType::wall;
        const double ub = fb.velocity[c];
        const int g = side == 0 ? -1 : n;
        const Box ghost = plane_box(u[c], d, g);
        const bool turning = bc.frame.active() && fb.type != BoundaryType::wall && fb.type != BoundaryType::free_slip;
        if (dirichlet && turning) {
          const double xd = domain_face_coordinate(b, d, side);
          for_each(ghost, [&](int i, int j, int k) {
            const std::ptrdiff_t o = v.offset(i, j, k);
            const double w = bc.frame.rotation_velocity(slot_position(b, c, d, xd, i, j, k))[c];
            v.p[o] = 2.0 * (ub - w) - v.p[o + to_inside];
          });
        } else if (dirichlet)
          for_each(ghost, [&](int i, int j, int k) {
            const std::ptrdiff_t o = v.offset(i, j, k);
            v.p[o] = 2.0 * ub - v.p[o + to_inside];
          });
        else if (turning) {  // outflow: the deviation from the far field has zero gradient
          const double xg = b.metrics[d].xc()[g], xi = b.metrics[d].xc()[side == 0 ? 0 : n - 1];
          for_each(ghost, [&](int i, int j, int k) {
            const std::ptrdiff_t o = v.offset(i, j, k);
            const double wg = bc.frame.rotation_velocity(slot_position(b, c, d, xg, i, j, k))[c];
            const double wi = bc.frame.rotation_velocity(slot_position(b, c, d, xi, i, j, k))[c];
            v.p[o] = v.p[o + to_inside] - (wg - wi);
          });
        } else
          for_each(ghost, [&](int i, int j, int k) {
            const std::ptrdiff_t o = v.offset(i, j, k);
            v.p[o] = v.p[o + to_inside];
          });
      }
    }
  }
}

void fill_scalar_ghosts(const Block& b, const BoundarySet& bc, Field& s) {
  (void)bc;  // the pressure and viscosity ghosts are zero-gradient at every non-periodic face
  for (int d = 0; d < 3; ++d) {
    exchange_halos(s, b, d);
    auto v = s.view();
    const std::ptrdiff_t sd = stride(s, d);
    if (b.on_boundary(d, 0))
      for_each(plane_box(s, d, -1), [&](int i, int j, int k) { v.p[v.offset(i, j, k)] = v.p[v.offset(i, j, k) + sd]; });
    if (b.on_boundary(d, 1))
      for_each(plane_box(s, d, b.n(d)),
               [&](int i, int j, int k) { v.p[v.offset(i, j, k)] = v.p[v.offset(i, j, k) - sd]; });
  }
}

double net_outflow(const Block& b, const BoundarySet& bc, const VelocityField& u) {
  double q = 0.0;
  for (int d = 0; d < 3; ++d) {
    if (b.periodic[d]) continue;
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? -1.0 : 1.0;
      double qs = 0.0;
      for_boundary_faces(b, d, side, [&](const std::array<int, 3>& idx) {
        qs += u[d](idx[0], idx[1], idx[2]) * face_area(b, d, face_cell(idx, d, side));
      });
      q += sign * qs;
    }
  }
  (void)bc;
  return b.reducer.sum(q);
}

void advance_outflow(const Block& b, const BoundarySet& bc, VelocityField& u, double dt) {
  advance_outflow(b, bc, u, u, dt);
}

void advance_outflow(const Block& b, const BoundarySet& bc, const VelocityField& u, VelocityField& u_next, double dt) {
  if (!bc.has_outflow()) return;
  // convection speed: the mean outward speed through the outflow faces (at least zero)
  const OutflowSums s = outflow_sums(b, bc, u);
  const double uc = s.area > 0 ? std::max(s.flux / s.area, 0.0) : 0.0;
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      if (bc.face(d, side).type != BoundaryType::outflow) continue;
      const int n = b.n(d);
      // one-sided derivative into the domain over the last cell width
      const double iw = 1.0 / (side == 0 ? b.metrics[d].w()[0] : b.metrics[d].w()[n - 1]);
      auto v = u[d].view();
      auto vn = u_next[d].view();
      for_boundary_faces(b, d, side, [&](const std::array<int, 3>& idx) {
        std::array<int, 3> in = idx;
        in[d] += side == 0 ? 1 : -1;
        const double ub = v(idx[0], idx[1], idx[2]), ui = v(in[0], in[1], in[2]);
        // outward derivative: (u_b - u_inside) / w along the outward normal
        vn(idx[0], idx[1], idx[2]) = ub - dt * uc * (ub - ui) * iw;
      });
    }
}

double balance_outflow(const Block& b, const BoundarySet& bc, VelocityField& u) {
  if (!bc.has_outflow()) return 0.0;
  const double area = outflow_sums(b, bc, u).area;
  const double q = net_outflow(b, bc, u);
  const double du = -q / area;  // outward
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      if (bc.face(d, side).type != BoundaryType::outflow) continue;
      const double sign = side == 0 ? -1.0 : 1.0;
      for_boundary_faces(b, d, side, [&](const std::array<int, 3>& idx) { u[d](idx[0], idx[1], idx[2]) += sign * du; });
    }
  return du;
}

}  // namespace fast::flow
