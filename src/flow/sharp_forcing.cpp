#include "flow/sharp_forcing.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "core/error.hpp"
#include "flow/probes.hpp"
#include "mesh/inside_outside.hpp"

namespace fast::flow {

namespace {

using Lattice = std::array<std::vector<double>, 3>;
using Idx = std::array<int, 3>;

// The points of component d: the high-d face coordinates along d, the cell centres across.
Lattice lattice_of(const Grid& g, int d) {
  Lattice x;
  for (int m = 0; m < 3; ++m)
    for (int i = 0; i < g.n(m); ++i)
      x[static_cast<std::size_t>(m)].push_back(m == d ? g.axes[m].faces[static_cast<std::size_t>(i + 1)]
                                                      : g.axes[m].centre(i));
  return x;
}

std::size_t flat(const Grid& g, const Idx& c) {
  return static_cast<std::size_t>(c[0]) +
         static_cast<std::size_t>(g.n(0)) *
             (static_cast<std::size_t>(c[1]) + static_cast<std::size_t>(g.n(1)) * static_cast<std::size_t>(c[2]));
}

Idx unflat(const Grid& g, std::size_t f) {
  const auto nx = static_cast<std::size_t>(g.n(0)), ny = static_cast<std::size_t>(g.n(1));
  return {static_cast<int>(f % nx), static_cast<int>(f / nx % ny), static_cast<int>(f / (nx * ny))};
}

// A velocity point on a non-periodic domain face (u_d at the high boundary): a boundary value.
bool on_domain_face(const Grid& g, int d, const Idx& c) {
  return !g.axes[d].periodic && c[static_cast<std::size_t>(d)] == g.n(d) - 1;
}

// The surface crossings of one segment of a lattice line: the nearest to either end and their bodies.
struct Crossing {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  int body_lo = -1, body_hi = -1;
};
// key: 3 × (flat index of the segment's low end) + m
using Crossings = std::unordered_map<std::size_t, Crossing>;

// Every crossing of body b's triangles with the lattice lines along m, recorded on the segment
// [X_q, X_q+1] that holds it (lines through an edge may see it twice: harmless, the same point).
void add_crossings(const Grid& g, const Lattice& X, const ImmersedBody& body, int b, int m, Crossings& out) {
  const int a = (m + 1) % 3, c = (m + 2) % 3;
  const auto& xa = X[static_cast<std::size_t>(a)];
  const auto& xc = X[static_cast<std::size_t>(c)];
  const auto& xm = X[static_cast<std::size_t>(m)];
  const auto& V = body.surface.vertices;
  for (const auto& t : body.surface.triangles) {
    const Eigen::Vector3d& p0 = V[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& p1 = V[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& p2 = V[static_cast<std::size_t>(t[2])];
    const double area = (p1[a] - p0[a]) * (p2[c] - p0[c]) - (p2[a] - p0[a]) * (p1[c] - p0[c]);
    if (!(std::abs(area) > 0)) continue;  // parallel to m, degenerate or not finite
    const double amin = std::min({p0[a], p1[a], p2[a]}), amax = std::max({p0[a], p1[a], p2[a]});
    const double cmin = std::min({p0[c], p1[c], p2[c]}), cmax = std::max({p0[c], p1[c], p2[c]});
    const auto ia0 = std::lower_bound(xa.begin(), xa.end(), amin) - xa.begin();
    const auto ia1 = std::upper_bound(xa.begin(), xa.end(), amax) - xa.begin();
    const auto ic0 = std::lower_bound(xc.begin(), xc.end(), cmin) - xc.begin();
    const auto ic1 = std::upper_bound(xc.begin(), xc.end(), cmax) - xc.begin();
    constexpr double tol = 1e-12;
    for (auto ic = ic0; ic < ic1; ++ic)
      for (auto ia = ia0; ia < ia1; ++ia) {
        const double pa = xa[static_cast<std::size_t>(ia)], pc = xc[static_cast<std::size_t>(ic)];
        const double l0 = ((p1[a] - pa) * (p2[c] - pc) - (p2[a] - pa) * (p1[c] - pc)) / area;
        const double l1 = ((p2[a] - pa) * (p0[c] - pc) - (p0[a] - pa) * (p2[c] - pc)) / area;
        const double l2 = 1.0 - l0 - l1;
        if (l0 < -tol || l1 < -tol || l2 < -tol) continue;
        const double x = l0 * p0[m] + l1 * p1[m] + l2 * p2[m];
        const auto it = std::upper_bound(xm.begin(), xm.end(), x);
        if (it == xm.begin() || it == xm.end()) continue;  // beyond the first or last point of the line
        Idx q{};
        q[static_cast<std::size_t>(m)] = static_cast<int>(it - xm.begin() - 1);
        q[static_cast<std::size_t>(a)] = static_cast<int>(ia);
        q[static_cast<std::size_t>(c)] = static_cast<int>(ic);
        Crossing& s = out[3 * flat(g, q) + static_cast<std::size_t>(m)];
        if (x < s.lo) s.lo = x, s.body_lo = b;
        if (x > s.hi) s.hi = x, s.body_hi = b;
      }
  }
}

// The surface seen from an interface point along ±e_m: distance (m) and body; delta < 0: none.
struct Wall {
  double delta = -1;
  int body = -1;
};
using Walls = std::array<Wall, 6>;  // [2 m + (s > 0)]

std::vector<std::uint8_t> inside_points(const Grid& g, const std::vector<ImmersedBody>& bodies, int d) {
  const Lattice X = lattice_of(g, d);
  const mesh::LatticeAxes axes{X[0], X[1], X[2]};
  std::vector<std::uint8_t> owner(static_cast<std::size_t>(g.cells()), 0), in(owner.size());
  // on a periodic d the last plane of points lies on the domain's high face, the image of its low
  // face: classified there, so that a body spanning the period (a cylinder's span) holds it
  const bool wrap = g.axes[d].periodic;
  const std::size_t plane = static_cast<std::size_t>(g.n(0)) * static_cast<std::size_t>(g.n(1)) *
                            static_cast<std::size_t>(g.n(2)) / static_cast<std::size_t>(g.n(d));
  const double low_face = g.axes[d].faces.front();
  Lattice Xlow = X;
  Xlow[static_cast<std::size_t>(d)].assign(1, low_face);
  const mesh::LatticeAxes axes_low{Xlow[0], Xlow[1], Xlow[2]};
  std::vector<std::uint8_t> in_low(plane);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    std::fill(in.begin(), in.end(), 0);
    mesh::classify_lattice_into(bodies[b].surface.vertices, bodies[b].surface.triangles, axes, in);
    if (wrap) {
      std::fill(in_low.begin(), in_low.end(), 0);
      mesh::classify_lattice_into(bodies[b].surface.vertices, bodies[b].surface.triangles, axes_low, in_low);
      const int n0 = d == 0 ? 1 : g.n(0), n1 = d == 1 ? 1 : g.n(1), n2 = d == 2 ? 1 : g.n(2);
      for (int k = 0; k < n2; ++k)
        for (int j = 0; j < n1; ++j)
          for (int i = 0; i < n0; ++i) {
            Idx c{i, j, k};
            c[static_cast<std::size_t>(d)] = g.n(d) - 1;
            in[flat(g, c)] = in_low[static_cast<std::size_t>(i + n0 * (j + n1 * k))];
          }
    }
    for (std::size_t f = 0; f < in.size(); ++f)
      if (in[f] && !owner[f] && !on_domain_face(g, d, unflat(g, f))) owner[f] = static_cast<std::uint8_t>(b + 1);
  }
  return owner;
}

}  // namespace

SolidMask build_sharp_mask(const Grid& g, const std::vector<ImmersedBody>& bodies, const MaskOptions& options) {
  MaskOptions o = options;
  o.require_solid_cell = false;
  SolidMask mask = build_solid_mask(g, bodies, o);
  for (int d = 0; d < 3; ++d) mask.face_body[static_cast<std::size_t>(d)] = inside_points(g, bodies, d);
  return mask;
}

SharpForcing::SharpForcing(const Grid& g, const std::vector<ImmersedBody>& bodies, const SolidMask& mask,
                           const Block* block)
    : inner_(g, bodies, mask, block), block_(block ? *block : Block::whole(g)) {
  const Idx lo = block ? block->offset : Idx{0, 0, 0};
  const Idx n = block ? block->local : Idx{g.n(0), g.n(1), g.n(2)};
  auto mine = [&](const Idx& c) {
    for (int m = 0; m < 3; ++m)
      if (c[static_cast<std::size_t>(m)] < lo[static_cast<std::size_t>(m)] ||
          c[static_cast<std::size_t>(m)] >= lo[static_cast<std::size_t>(m)] + n[static_cast<std::size_t>(m)])
        return false;
    return true;
  };
  std::vector<std::size_t> seen(bodies.size(), 0);
  for (int d = 0; d < 3; ++d) {
    const Lattice X = lattice_of(g, d);
    const auto& in = mask.face_body[static_cast<std::size_t>(d)];
    auto& forced = forced_[static_cast<std::size_t>(d)];
    forced = in;
    for (std::size_t f = 0; f < in.size(); ++f)
      if (in[f]) ++seen[in[f] - 1u];
    Crossings crossings;
    for (std::size_t b = 0; b < bodies.size(); ++b)
      for (int m = 0; m < 3; ++m) add_crossings(g, X, bodies[b], static_cast<int>(b), m, crossings);

    // the walls of every outside point next to a crossing (or, where the floating-point crossing
    // test missed one, next to an inside point: the surface taken half-way)
    std::unordered_map<std::size_t, Walls> walls;
    auto add_wall = [&](const Idx& p, int m, int s, double delta, int body) {
      const std::size_t f = flat(g, p);
      if (in[f] || on_domain_face(g, d, p)) return;
      ++seen[static_cast<std::size_t>(body)];
      Wall& w = walls[f][static_cast<std::size_t>(2 * m + (s > 0))];
      if (w.delta < 0 || delta < w.delta) w = Wall{std::max(delta, 0.0), body};
    };
    for (const auto& [key, s] : crossings) {
      const int m = static_cast<int>(key % 3);
      Idx p = unflat(g, key / 3), q = p;
      q[static_cast<std::size_t>(m)] += 1;
      const auto& xm = X[static_cast<std::size_t>(m)];
      add_wall(p, m, +1, s.lo - xm[static_cast<std::size_t>(p[static_cast<std::size_t>(m)])], s.body_lo);
      add_wall(q, m, -1, xm[static_cast<std::size_t>(q[static_cast<std::size_t>(m)])] - s.hi, s.body_hi);
    }
    for (std::size_t f = 0; f < in.size(); ++f) {
      if (!in[f]) continue;
      const Idx c = unflat(g, f);
      for (int m = 0; m < 3; ++m)
        for (int s : {-1, +1}) {
          Idx p = c;
          p[static_cast<std::size_t>(m)] -= s;  // the neighbour that sees this point on its side s
          const int pm = p[static_cast<std::size_t>(m)];
          if (pm < 0 || pm >= g.n(m)) continue;
          if (in[flat(g, p)]) continue;
          const auto it = walls.find(flat(g, p));
          if (it != walls.end() && it->second[static_cast<std::size_t>(2 * m + (s > 0))].delta >= 0) continue;
          const auto& xm = X[static_cast<std::size_t>(m)];
          add_wall(p, m, s, 0.5 * std::abs(xm[static_cast<std::size_t>(c[m])] - xm[static_cast<std::size_t>(pm)]),
                   in[f] - 1);
        }
    }

    // the targets of this block's interface points, in a fixed order
    std::vector<std::size_t> order;
    for (const auto& [f, w] : walls) {
      int nearest = -1;
      double dmin = std::numeric_limits<double>::infinity();
      for (const Wall& wl : w)
        if (wl.delta >= 0 && wl.delta < dmin) dmin = wl.delta, nearest = wl.body;
      forced[f] = static_cast<std::uint8_t>(nearest + 1);
      if (mine(unflat(g, f))) order.push_back(f);
    }
    std::sort(order.begin(), order.end());
    const int a = (d + 1) % 3, c = (d + 2) % 3;
    for (const std::size_t f : order) {
      const Walls& w = walls.at(f);
      const Idx p = unflat(g, f);
      Eigen::Vector3d x;
      for (int m = 0; m < 3; ++m) x[m] = X[static_cast<std::size_t>(m)][static_cast<std::size_t>(p[m])];
      auto wall_velocity = [&](const Wall& wl, int m, int s) {
        const ImmersedBody& body = bodies[static_cast<std::size_t>(wl.body)];
        Eigen::Vector3d xw = x;
        xw[m] += s * wl.delta;
        return body.spin.cross(xw - body.reference_point)[d];
      };
      Point pt{};
      pt.d = d;
      pt.i = p[0] - lo[0], pt.j = p[1] - lo[1], pt.k = p[2] - lo[2];
      double weights = 0, nearest = std::numeric_limits<double>::infinity();
      for (int m = 0; m < 3; ++m) {
        const Wall& wm = w[static_cast<std::size_t>(2 * m)];
        const Wall& wp = w[static_cast<std::size_t>(2 * m + 1)];
        if (wm.delta < 0 && wp.delta < 0) continue;
        const auto& xm = X[static_cast<std::size_t>(m)];
        const double spacing = g.axes[m].width(std::min(p[m], g.n(m) - 1));
        const double dmin = std::min(wm.delta < 0 ? wp.delta : wm.delta, wp.delta < 0 ? wm.delta : wp.delta);
        const double weight = 1.0 / std::max(dmin, 1e-6 * spacing);
        weights += weight;
        const Wall& near = (wm.delta >= 0 && (wp.delta < 0 || wm.delta <= wp.delta)) ? wm : wp;
        if (dmin < nearest) nearest = dmin, pt.body = near.body;
        if (wm.delta >= 0 && wp.delta >= 0) {  // a gap between two surfaces
          const double um = wall_velocity(wm, m, -1), up = wall_velocity(wp, m, +1);
          const double sum = wm.delta + wp.delta;
          pt.constant += weight * (sum > 0 ? (up * wm.delta + um * wp.delta) / sum : 0.5 * (up + um));
          continue;
        }
        const int s = wp.delta >= 0 ? +1 : -1;
        const Wall& wl = s > 0 ? wp : wm;
        const double uw = wall_velocity(wl, m, s);
        // the neighbour on the other side
        Idx r = p;
        int& rm = r[static_cast<std::size_t>(m)];
        rm -= s;
        bool usable = true;
        double h_r = 0;
        if (rm < 0 || rm >= g.n(m)) {
          if (!g.axes[m].periodic) {
            usable = false;
          } else {
            rm = (rm + g.n(m)) % g.n(m);
            h_r = g.axes[m].length() - std::abs(xm[static_cast<std::size_t>(rm)] - x[m]);
          }
        } else {
          h_r = std::abs(xm[static_cast<std::size_t>(rm)] - x[m]);
        }
        if (usable && in[flat(g, r)]) usable = false;  // inside without a crossing seen: no line to use
        if (!usable) {
          pt.constant += weight * uw;
          continue;
        }
        const double beta = wl.delta / (wl.delta + h_r);
        pt.constant += weight * (1 - beta) * uw;
        pt.terms[static_cast<std::size_t>(pt.n_terms++)] = Term{m, s, weight * beta};
      }
      pt.constant /= weights;
      for (int t = 0; t < pt.n_terms; ++t) pt.terms[static_cast<std::size_t>(t)].coefficient /= weights;
      pt.volume = g.metrics[d].h()[p[d]] * g.axes[a].width(p[a]) * g.axes[c].width(p[c]);
      pt.arm = x - bodies[static_cast<std::size_t>(pt.body)].reference_point;
      points_.push_back(pt);
    }

    // ghost points: an inside point G next to an outside point P across the surface continues the
    // line through the wall value and P's target into the body (the wall δ_P from P, δ_G from G)
    struct GhostPart {
      int m, s;      // P = G − s e_m
      double delta;  // δ_G, m
      double ratio;  // δ_G / δ_P: u_G = u_w (1 + ratio) − ratio T_P; < 0: P on the surface, u_G = u_w
      double uw;     // the wall's velocity, m/s
      int body;
    };
    std::map<std::size_t, std::vector<GhostPart>> ghosts;
    for (const auto& [f, w] : walls) {
      const Idx p = unflat(g, f);
      Eigen::Vector3d x;
      for (int m = 0; m < 3; ++m) x[m] = X[static_cast<std::size_t>(m)][static_cast<std::size_t>(p[m])];
      for (int m = 0; m < 3; ++m)
        for (int sp : {-1, +1}) {
          const Wall& wl = w[static_cast<std::size_t>(2 * m + (sp > 0))];
          if (wl.delta < 0) continue;
          Idx q = p;
          int& qm = q[static_cast<std::size_t>(m)];
          qm += sp;
          if (qm < 0 || qm >= g.n(m)) {
            if (!g.axes[m].periodic) continue;
            qm = (qm + g.n(m)) % g.n(m);
          }
          if (!in[flat(g, q)]) continue;  // outside: a body thinner than the spacing in between
          double h_pq = std::abs(X[static_cast<std::size_t>(m)][static_cast<std::size_t>(qm)] - x[m]);
          if (h_pq > 0.5 * g.axes[m].length()) h_pq = g.axes[m].length() - h_pq;
          const double delta_g = std::max(h_pq - wl.delta, 0.0);
          const double ratio = wl.delta > 1e-6 * h_pq ? delta_g / wl.delta : -1.0;
          const ImmersedBody& body = bodies[static_cast<std::size_t>(wl.body)];
          Eigen::Vector3d xw = x;
          xw[m] += sp * wl.delta;
          ghosts[flat(g, q)].push_back(
              GhostPart{m, sp, delta_g, ratio, body.spin.cross(xw - body.reference_point)[d], wl.body});
        }
    }
    for (const auto& [f, parts] : ghosts) {
      const Idx q = unflat(g, f);
      if (!mine(q)) continue;
      Eigen::Vector3d x;
      for (int m = 0; m < 3; ++m) x[m] = X[static_cast<std::size_t>(m)][static_cast<std::size_t>(q[m])];
      Point pt{};
      pt.d = d;
      pt.i = q[0] - lo[0], pt.j = q[1] - lo[1], pt.k = q[2] - lo[2];
      double weights = 0, nearest = std::numeric_limits<double>::infinity();
      for (const GhostPart& part : parts) {
        const double weight = 1.0 / std::max(part.delta, 1e-6 * g.axes[part.m].width(q[part.m]));
        weights += weight;
        if (part.delta < nearest) nearest = part.delta, pt.body = part.body;
        if (part.ratio < 0) {
          pt.constant += weight * part.uw;
          continue;
        }
        pt.constant += weight * (1 + part.ratio) * part.uw;
        pt.terms[static_cast<std::size_t>(pt.n_terms++)] = Term{part.m, part.s, -weight * part.ratio};
      }
      pt.constant /= weights;
      for (int t = 0; t < pt.n_terms; ++t) pt.terms[static_cast<std::size_t>(t)].coefficient /= weights;
      pt.volume = g.metrics[d].h()[q[d]] * g.axes[a].width(q[a]) * g.axes[c].width(q[c]);
      pt.arm = x - bodies[static_cast<std::size_t>(pt.body)].reference_point;
      ghosts_.push_back(pt);
    }
  }
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (seen[b] == 0)
      throw InputError(
          ErrorContext{.key = fmt::format("body '{}'", bodies[b].name),
                       .detail = "no velocity point lies inside it or next to its surface: it is smaller than the grid "
                                 "resolves there (refine the grid or check the scale)"});
  targets_.resize(points_.size());
  ghost_targets_.resize(ghosts_.size());
}

void SharpForcing::set_frame(const Grid& g, const RotatingFrame& frame, const Vec3d& v_inf) {
  inner_.set_frame(g, frame, v_inf);
  const std::size_t bodies = inner_.bodies().size();
  frame_force_.assign(bodies, Eigen::Vector3d::Zero());
  frame_moment_.assign(bodies, Eigen::Vector3d::Zero());
  if (!frame.active()) return;
  for (const auto* list : {&points_, &ghosts_})
    for (const Point& p : *list) {
      Eigen::Vector3d push = Eigen::Vector3d::Zero();
      push[p.d] = -frame_potential_gradient(g, frame, v_inf, p.d, p.i + block_.offset[0], p.j + block_.offset[1],
                                            p.k + block_.offset[2]) *
                  p.volume;
      frame_force_[static_cast<std::size_t>(p.body)] += push;
      frame_moment_[static_cast<std::size_t>(p.body)] += p.arm.cross(push);
    }
}

void SharpForcing::apply(const Grid& g, const ForcingStage& st, VelocityField& u, std::vector<BodyLoad>& loads) {
  for (std::size_t b = 0; b < frame_force_.size(); ++b)
    for (int c = 0; c < 3; ++c) {
      loads[b].momentum[static_cast<std::size_t>(c)] += st.dt_stage * frame_force_[b][c];
      loads[b].angular_momentum[static_cast<std::size_t>(c)] += st.dt_stage * frame_moment_[b][c];
    }
  auto targets = [&](const std::vector<Point>& points, std::vector<double>& out) {
    for (std::size_t q = 0; q < points.size(); ++q) {
      const Point& p = points[q];
      double v = p.constant;
      for (int t = 0; t < p.n_terms; ++t) {
        const Term& term = p.terms[static_cast<std::size_t>(t)];
        int idx[3] = {p.i, p.j, p.k};
        idx[term.m] -= term.s;
        v += term.coefficient * u[p.d](idx[0], idx[1], idx[2]);
      }
      out[q] = v;
    }
  };
  auto impose = [&](const std::vector<Point>& points, const std::vector<double>& target) {
    for (std::size_t q = 0; q < points.size(); ++q) {
      const Point& p = points[q];
      double& v = u[p.d](p.i, p.j, p.k);
      const double removed = (v - target[q]) * p.volume;  // m^4/s
      auto& load = loads[static_cast<std::size_t>(p.body)];
      load.momentum[static_cast<std::size_t>(p.d)] += removed;
      Eigen::Vector3d dm = Eigen::Vector3d::Zero();
      dm[p.d] = removed;
      const Eigen::Vector3d dl = p.arm.cross(dm);
      for (int c = 0; c < 3; ++c) load.angular_momentum[static_cast<std::size_t>(c)] += dl[c];
      v = target[q];
    }
  };
  // the interface targets from the predicted field (one Jacobi pass), the inside points, then the
  // ghosts from the interface values (their P may be a neighbour rank's: halos first)
  targets(points_, targets_);
  inner_.apply(g, st, u, loads);
  impose(points_, targets_);
  for (int d = 0; d < 3; ++d) exchange_halos(u[d], block_);
  targets(ghosts_, ghost_targets_);
  impose(ghosts_, ghost_targets_);
}

namespace {

// The global cell holding x along each axis (clamped to the domain).
Idx cell_of(const Grid& g, const Eigen::Vector3d& x) {
  Idx c{};
  for (int m = 0; m < 3; ++m) {
    const auto& fc = g.axes[m].faces;
    const auto it = std::upper_bound(fc.begin(), fc.end(), x[m]);
    c[static_cast<std::size_t>(m)] = std::clamp(static_cast<int>(it - fc.begin()) - 1, 0, g.n(m) - 1);
  }
  return c;
}

}  // namespace

std::vector<SurfaceLoad> triangle_surface_loads(const Block& block, const Grid& g,
                                                const std::vector<ImmersedBody>& bodies, const VelocityField& u,
                                                const Field& p, double nu) {
  // per body: pressure, viscous, moment (3 each)
  std::vector<double> sums(9 * bodies.size(), 0.0);
  std::vector<SurfaceLoad> out(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const ImmersedBody& body = bodies[b];
    out[b].name = body.name;
    const auto& V = body.surface.vertices;
    Eigen::Vector3d fp = Eigen::Vector3d::Zero(), fv = Eigen::Vector3d::Zero(), mo = Eigen::Vector3d::Zero();
    for (const auto& t : body.surface.triangles) {
      const Eigen::Vector3d& a = V[static_cast<std::size_t>(t[0])];
      const Eigen::Vector3d& b1 = V[static_cast<std::size_t>(t[1])];
      const Eigen::Vector3d& c = V[static_cast<std::size_t>(t[2])];
      const Eigen::Vector3d cr = (b1 - a).cross(c - a);
      const double area = 0.5 * cr.norm();
      if (!(area > 0)) continue;
      out[b].area += area;
      const Eigen::Vector3d n = cr.normalized(), xc = (a + b1 + c) / 3.0;
      const Idx cell = cell_of(g, xc);
      // the cell's width along the normal (a quasi-2-D grid's wide span cell does not count)
      double ell2 = 0;
      for (int m = 0; m < 3; ++m) ell2 += std::pow(n[m] * g.axes[m].width(cell[static_cast<std::size_t>(m)]), 2);
      const double ell = std::sqrt(ell2);
      const Eigen::Vector3d uw = body.spin.cross(xc - body.reference_point);
      auto tangential = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v - v.dot(n) * n); };
      const Eigen::Vector3d arm = xc - body.reference_point;
      for (int k = 1; k <= 2; ++k) {
        // this rank's shares of the probe's values (-0.0 where another rank owns a stencil)
        const Eigen::Vector3d xk = xc + k * ell * n;
        const std::array<double, 3> x{xk.x(), xk.y(), xk.z()};
        const double pk = interpolate_share(g, block, p, {false, false, false}, x);
        Eigen::Vector3d uk;
        for (int d = 0; d < 3; ++d) {
          std::array<bool, 3> staggered{false, false, false};
          staggered[static_cast<std::size_t>(d)] = true;
          uk[d] = interpolate_share(g, block, u[d], staggered, x);
        }
        // p_w = 2 p_1 − p_2; ∂u/∂n = (4 u_1 − u_2 − 3 u_w) / (2 ℓ)
        const Eigen::Vector3d dpk = (k == 1 ? -2.0 : 1.0) * pk * n * area;
        const Eigen::Vector3d dvk =
            nu * area / (2 * ell) *
            tangential(k == 1 ? Eigen::Vector3d(4.0 * uk - (block.reducer.rank() == 0 ? 3.0 : 0.0) * uw)
                              : Eigen::Vector3d(-uk));
        fp += dpk;
        fv += dvk;
        mo += arm.cross(dpk + dvk);
      }
    }
    for (int q = 0; q < 3; ++q) {
      sums[9 * b + static_cast<std::size_t>(q)] = fp[q];
      sums[9 * b + 3 + static_cast<std::size_t>(q)] = fv[q];
      sums[9 * b + 6 + static_cast<std::size_t>(q)] = mo[q];
    }
  }
  block.reducer.sum(sums);
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (int q = 0; q < 3; ++q) {
      out[b].pressure[q] = sums[9 * b + static_cast<std::size_t>(q)];
      out[b].viscous[q] = sums[9 * b + 3 + static_cast<std::size_t>(q)];
      out[b].moment[q] = sums[9 * b + 6 + static_cast<std::size_t>(q)];
    }
  return out;
}

}  // namespace fast::flow
