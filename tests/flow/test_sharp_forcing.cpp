// Unit tests of the sharp-interface forcing (flow/sharp_forcing.hpp): the interface targets
// reproduce a velocity field that is linear in space and vanishes on a tilted plane (the method's
// exactness), a body thinner than the spacing is seen from both sides with the distances of the
// geometry, a gap narrower than two spacings takes the two walls, and the triangle surface
// integration against analytic pressure and shear fields (exact for a linear pressure; second-order
// convergence of the shear of a field quadratic in the wall distance).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <numbers>

#include "core/error.hpp"
#include "flow/sharp_forcing.hpp"
#include "flow/solver.hpp"
#include "mesh/mass_properties.hpp"
#include "mesh/primitives.hpp"

namespace fast::flow {
namespace {

Axis uniform(int n, double lo, double hi, bool periodic = false) {
  Axis a;
  for (int i = 0; i <= n; ++i) a.faces.push_back(lo + (hi - lo) * i / n);
  a.periodic = periodic;
  return a;
}

// A closed mesh moved rigidly by x → R x + t (already in CFD axes), reference point `ref`.
ImmersedBody body_from(const std::string& name, mesh::TriangleMesh<frame::Body> m, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& t, const Eigen::Vector3d& ref = Eigen::Vector3d::Zero()) {
  for (auto& v : m.vertices) v = R * v + t;
  BodyPlacement p;
  p.reference_point_body = ref;
  return place_body(name, m, p);
}

// Position of the velocity point of component d with global index (i, j, k).
Eigen::Vector3d point_of(const Grid& g, int d, int i, int j, int k) {
  const int idx[3] = {i, j, k};
  Eigen::Vector3d x;
  for (int m = 0; m < 3; ++m)
    x[m] = m == d ? g.axes[m].faces[static_cast<std::size_t>(idx[m] + 1)] : g.axes[m].centre(idx[m]);
  return x;
}

void fill(const Grid& g, VelocityField& u, const std::function<double(int, const Eigen::Vector3d&)>& f) {
  for (int d = 0; d < 3; ++d)
    for (int k = -1; k <= g.n(2); ++k)
      for (int j = -1; j <= g.n(1); ++j)
        for (int i = -1; i <= g.n(0); ++i) {
          const int idx[3] = {i, j, k};
          Eigen::Vector3d x;
          for (int m = 0; m < 3; ++m)
            x[m] = m == d ? g.axes[m].min() + (g.axes[m].max() - g.axes[m].min()) * (idx[m] + 1) / g.n(m)
                          : g.axes[m].min() + (g.axes[m].max() - g.axes[m].min()) * (idx[m] + 0.5) / g.n(m);
          u[d](i, j, k) = f(d, x);
        }
}

TEST(SharpForcing, InterfaceTargetsReproduceALinearFieldThatVanishesOnATiltedPlane) {
  // a slab tilted by 17° about y and 9° about x: its top face is the plane n·(x − x0) = 0
  const Grid g({uniform(24, 0, 2), uniform(24, 0, 2), uniform(18, 0, 1.5)});
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.30, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(0.16, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d t(1.0, 1.0, 0.75);
  const std::vector<ImmersedBody> bodies{
      body_from("slab", mesh::box<frame::Body>({-0.75, -0.75, -0.3}, {0.75, 0.75, 0.1}), R, t)};
  const Eigen::Vector3d n = R.col(2), x0 = R * Eigen::Vector3d(0, 0, 0.1) + t;
  const Eigen::Vector3d a(0.7, -1.3, 0.4);  // u_d = a_d n·(x − x0)
  const SolidMask mask = build_sharp_mask(g, bodies);
  SharpForcing forcing(g, bodies, mask);
  ASSERT_GT(forcing.interface_points(), 100u);
  VelocityField u({24, 24, 18}, 1);
  fill(g, u, [&](int d, const Eigen::Vector3d& x) { return a[d] * n.dot(x - x0); });
  const VelocityField exact = u;
  // the targets are computed from the neighbours R (not from the point's own value): a disturbed
  // point value must come back exact
  for (const auto& p : forcing.points()) {
    bool is_r = false;  // a neighbour some other point reads
    for (const auto& q : forcing.points())
      for (int t = 0; t < q.n_terms; ++t) {
        int idx[3] = {q.i, q.j, q.k};
        idx[q.terms[static_cast<std::size_t>(t)].m] -= q.terms[static_cast<std::size_t>(t)].s;
        is_r = is_r || (q.d == p.d && idx[0] == p.i && idx[1] == p.j && idx[2] == p.k);
      }
    if (!is_r) u[p.d](p.i, p.j, p.k) += 0.5;
  }
  std::vector<BodyLoad> loads(1);
  forcing.apply(g, ForcingStage{}, u, loads);
  int checked = 0;
  for (const auto& p : forcing.points()) {
    const Eigen::Vector3d x = point_of(g, p.d, p.i, p.j, p.k);
    // points that see only the top face: above it, within its extent, away from its edges
    const Eigen::Vector3d local = R.transpose() * (x - t);
    if (local.z() < 0.1 || std::abs(local.x()) > 0.5 || std::abs(local.y()) > 0.5) continue;
    ++checked;
    EXPECT_NEAR(u[p.d](p.i, p.j, p.k), exact[p.d](p.i, p.j, p.k), 1e-12) << "d " << p.d << " at " << x.transpose();
  }
  EXPECT_GT(checked, 50);
  // the ghost points continue the field into the body; the inside points behind them hold the
  // body's velocity (at rest)
  std::vector<std::vector<bool>> ghost(3, std::vector<bool>(mask.face_body[0].size(), false));
  int ghosts_checked = 0;
  for (const auto& p : forcing.ghosts()) {
    ghost[static_cast<std::size_t>(p.d)][mask.index(p.i, p.j, p.k)] = true;
    const Eigen::Vector3d local = R.transpose() * (point_of(g, p.d, p.i, p.j, p.k) - t);
    if (std::abs(local.x()) > 0.5 || std::abs(local.y()) > 0.5 || local.z() < -0.1) continue;
    ++ghosts_checked;
    EXPECT_NEAR(u[p.d](p.i, p.j, p.k), exact[p.d](p.i, p.j, p.k), 1e-12);
  }
  EXPECT_GT(ghosts_checked, 50);
  int zero = 0;
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < 18; ++k)
      for (int j = 0; j < 24; ++j)
        for (int i = 0; i < 24; ++i) {
          const std::size_t f = mask.index(i, j, k);
          if (!mask.face_body[static_cast<std::size_t>(d)][f] || ghost[static_cast<std::size_t>(d)][f]) continue;
          ++zero;
          if (u[d](i, j, k) != 0.0) ADD_FAILURE() << "inside point " << d << " " << i << " " << j << " " << k;
        }
  EXPECT_GT(zero, 100);
}

TEST(SharpForcing, SeesAPlateThinnerThanTheSpacingFromBothSides) {
  // a plate 0.03 m thick (x from 0.46 to 0.49, spacing 0.1): no velocity point inside it
  const Grid g({uniform(10, 0, 1), uniform(10, 0, 1), uniform(10, 0, 1)});
  const std::vector<ImmersedBody> bodies{body_from("plate",
                                                   mesh::box<frame::Body>({0.46, 0.22, 0.22}, {0.49, 0.78, 0.78}),
                                                   Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero())};
  EXPECT_THROW(build_solid_mask(g, bodies), InputError);  // the stair-step method cannot see it
  const SolidMask mask = build_sharp_mask(g, bodies);
  SharpForcing forcing(g, bodies, mask);
  EXPECT_EQ(forcing.inside_points(), 0u);
  // the points on the last x-line before the plate (x = 0.45, or 0.4 for u_x) and the first after
  // it (0.55, or 0.5): the wall at δ = 0.46 − x or x − 0.49, the neighbour R 0.1 further away,
  // β = δ / (δ + 0.1); lines y, z in (0.22, 0.78): 5 faces × 6 centres (u_y, u_z), 6 × 6 (u_x)
  int left = 0, right = 0;
  for (const auto& p : forcing.points()) {
    const double x = point_of(g, p.d, p.i, p.j, p.k).x();
    ASSERT_EQ(p.n_terms, 1);
    const auto& term = p.terms[0];
    EXPECT_EQ(term.m, 0);
    EXPECT_EQ(p.constant, 0.0);
    const bool is_left = x < 0.46;
    const double delta = is_left ? 0.46 - x : x - 0.49;
    (is_left ? left : right) += 1;
    EXPECT_EQ(term.s, is_left ? +1 : -1);
    EXPECT_NEAR(term.coefficient, delta / (delta + 0.1), 1e-12) << "d " << p.d << " x " << x;
    EXPECT_NEAR(x, is_left ? (p.d == 0 ? 0.4 : 0.45) : (p.d == 0 ? 0.5 : 0.55), 1e-12);
  }
  EXPECT_EQ(left, 30 + 30 + 36);
  EXPECT_EQ(right, 30 + 30 + 36);
}

TEST(SharpForcing, AGapNarrowerThanTwoSpacingsTakesBothWalls) {
  // two blocks 0.13 m apart along x with one x-line of points (x = 0.45) between them; the right
  // block spins about z, so its wall velocity is spin × (x_w − ref)
  const Grid g({uniform(10, 0, 1), uniform(10, 0, 1), uniform(10, 0, 1)});
  std::vector<ImmersedBody> bodies{body_from("a", mesh::box<frame::Body>({0.22, 0.22, 0.22}, {0.41, 0.78, 0.78}),
                                             Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
                                   body_from("b", mesh::box<frame::Body>({0.54, 0.22, 0.22}, {0.73, 0.78, 0.78}),
                                             Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), {0.7, 0.5, 0.5})};
  bodies[1].spin = {0, 0, 2.0};
  const SolidMask mask = build_sharp_mask(g, bodies);
  SharpForcing forcing(g, bodies, mask);
  int checked = 0;
  for (const auto& p : forcing.points()) {
    const Eigen::Vector3d x = point_of(g, p.d, p.i, p.j, p.k);
    if (p.d != 1 || std::abs(x.x() - 0.45) > 1e-12 || std::abs(x.y() - 0.5) > 1e-12 || std::abs(x.z() - 0.55) > 1e-12)
      continue;
    ++checked;
    // walls at 0.41 (δ 0.04, at rest) and 0.54 (δ 0.09, v_y = 2 (0.54 − 0.7) = −0.32)
    EXPECT_EQ(p.n_terms, 0);
    EXPECT_NEAR(p.constant, -0.32 * 0.04 / 0.13, 1e-12);
    EXPECT_EQ(p.body, 0);  // the nearer wall's
  }
  EXPECT_EQ(checked, 1);
}

// Surface integration over a sphere of radius 0.3 m: (a) p = g·x gives −∮ p n dA = −g V_mesh to
// round-off (trilinear interpolation and linear extrapolation are exact for it); (b) the velocity
// u = ((r² − R²) / R, 0, 0), zero on the sphere, has ∂u/∂n = 2 e_x there, so its viscous force is
// ν ∮ 2 (e_x − n_x n) dA = (16π/3) ν R² e_x: second order in h (quadratic along the normal, the
// interpolation's error O(h²)).
Eigen::Vector3d shear_force(int cells, const ImmersedBody& body, const Eigen::Vector3d& gp, double* pressure_error) {
  const Grid g({uniform(cells, 0, 1), uniform(cells, 0, 1), uniform(cells, 0, 1)});
  const Block block = Block::whole(g);
  const double R = 0.3;
  const Eigen::Vector3d c(0.5, 0.5, 0.5);
  VelocityField u({cells, cells, cells}, 1);
  fill(g, u, [&](int d, const Eigen::Vector3d& x) { return d == 0 ? ((x - c).squaredNorm() - R * R) / R : 0.0; });
  Field p({cells, cells, cells}, 1);
  for (int k = 0; k < cells; ++k)
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i)
        p(i, j, k) = gp.dot(Eigen::Vector3d(g.axes[0].centre(i), g.axes[1].centre(j), g.axes[2].centre(k))) + 3.0;
  const double nu = 0.01;
  const auto loads = triangle_surface_loads(block, g, {body}, u, p, nu);
  const double volume = mesh::volume_moments(body.surface).volume;
  *pressure_error = (loads[0].pressure + gp * volume).norm() / (gp.norm() * volume);
  return loads[0].viscous / nu;
}

TEST(SharpForcing, TriangleSurfaceIntegrationIsExactForALinearPressureAndSecondOrderForTheShear) {
  const double R = 0.3;
  const ImmersedBody sphere = body_from("sphere", mesh::uv_sphere<frame::Body>({0, 0, 0}, R, 48, 96),
                                        Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, 0.5, 0.5));
  // the mesh's own shear integral, ∮ 2 (e_x − n_x n) dA over its triangles (the analytic value of
  // the polyhedron, which differs from the sphere's by the tessellation)
  Eigen::Vector3d mesh_exact = Eigen::Vector3d::Zero();
  for (const auto& t : sphere.surface.triangles) {
    const auto& V = sphere.surface.vertices;
    const Eigen::Vector3d cr = (V[static_cast<std::size_t>(t[1])] - V[static_cast<std::size_t>(t[0])])
                                   .cross(V[static_cast<std::size_t>(t[2])] - V[static_cast<std::size_t>(t[0])]);
    const Eigen::Vector3d nn = cr.normalized();
    mesh_exact += 2.0 * (Eigen::Vector3d::UnitX() - nn.x() * nn) * 0.5 * cr.norm();
  }
  EXPECT_NEAR(mesh_exact.x(), 16 * std::numbers::pi / 3 * R * R, 0.01 * 16 * std::numbers::pi / 3 * R * R);
  double e_coarse = 0, e_fine = 0, perr = 0;
  const Eigen::Vector3d gp(0.8, -0.5, 1.1);
  const Eigen::Vector3d coarse = shear_force(20, sphere, gp, &perr);
  EXPECT_LT(perr, 1e-12);
  const Eigen::Vector3d fine = shear_force(40, sphere, gp, &perr);
  EXPECT_LT(perr, 1e-12);
  e_coarse = (coarse - mesh_exact).norm() / mesh_exact.norm();
  e_fine = (fine - mesh_exact).norm() / mesh_exact.norm();
  EXPECT_LT(e_coarse, 0.08);
  EXPECT_LT(e_fine, 0.4 * e_coarse) << "errors " << e_coarse << " and " << e_fine;  // second order: 0.25
}

TEST(SharpForcing, ABodyNoVelocityPointSeesIsRejected) {
  const Grid g({uniform(10, 0, 1), uniform(10, 0, 1), uniform(10, 0, 1)});
  // 0.02 m cube between all lattice lines
  const std::vector<ImmersedBody> bodies{body_from("speck",
                                                   mesh::box<frame::Body>({0.41, 0.41, 0.41}, {0.43, 0.43, 0.43}),
                                                   Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero())};
  const SolidMask mask = build_sharp_mask(g, bodies);
  try {
    SharpForcing forcing(g, bodies, mask);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("speck"), std::string::npos) << e.what();
  }
}

// Plane Poiseuille flow between two slab bodies whose surfaces lie off the grid's points (y = a, b),
// driven by a uniform body force G along x, x and z periodic: the steady profile is
// u = G / (2ν) (y − a)(b − y). The largest error of u over the fluid points falls as h² with the
// sharp method (observed order ≥ 1.8 from 16 to 32 cells across the domain), and the sharp method
// at 16 cells beats the stair-step one at 32 (whose walls sit on the nearest cell faces).
double poiseuille_error(int n, bool sharp) {
  const double a = 0.2 + 0.37 / 16, b = 0.8 - 0.21 / 16, G = 1.0, nu = 1.0, lx = 0.25, lz = 0.125;
  const Grid g({uniform(2, 0, lx, true), uniform(n, 0, 1), uniform(2, 0, lz, true)});
  BoundarySet bc;
  bc.faces[0].type = bc.faces[1].type = bc.faces[4].type = bc.faces[5].type = BoundaryType::periodic;
  bc.faces[2].type = bc.faces[3].type = BoundaryType::wall;
  SolverSettings st;
  st.nu = nu;
  st.body_force = {G, 0, 0};
  st.dt = 0.2 / (nu * n * n);
  FlowSolver s(g, bc, st);
  const std::vector<ImmersedBody> bodies{body_from("low", mesh::box<frame::Body>({0, 0, 0}, {lx, a, lz}),
                                                   Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
                                         body_from("high", mesh::box<frame::Body>({0, b, 0}, {lx, 1, lz}),
                                                   Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero())};
  MaskOptions options;
  options.min_fluid_cells = 0;
  const SolidMask mask = sharp ? build_sharp_mask(g, bodies, options) : build_solid_mask(g, bodies, options);
  if (sharp)
    s.set_forcing(std::make_unique<SharpForcing>(g, bodies, mask));
  else
    s.set_forcing(std::make_unique<DirectForcing>(g, bodies, mask));
  s.project_initial();
  const double t_end = 1.5;  // ≈ 4 diffusion times (b − a)² / ν: the start-up decays as e^{−π² ν t/(b−a)²}
  while (s.state().time < t_end - 1e-12) s.step(*st.dt);
  double err = 0, peak = G / (8 * nu) * (b - a) * (b - a);
  for (int j = 0; j < n; ++j) {
    const double y = g.axes[1].centre(j);
    if (y <= a || y >= b) continue;
    const double exact = G / (2 * nu) * (y - a) * (b - y);
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < 2; ++i) err = std::max(err, std::abs(s.state().u[0](i, j, k) - exact));
  }
  return err / peak;
}

TEST(SharpForcing, PoiseuilleFlowBetweenOffGridWallsConvergesAtSecondOrder) {
  const double e16 = poiseuille_error(16, true), e32 = poiseuille_error(32, true);
  const double order = std::log2(e16 / e32);
  const double stair32 = poiseuille_error(32, false);
  ::testing::Test::RecordProperty("sharp_error_16", std::to_string(e16));
  ::testing::Test::RecordProperty("sharp_error_32", std::to_string(e32));
  ::testing::Test::RecordProperty("stair_step_error_32", std::to_string(stair32));
  EXPECT_GE(order, 1.8) << "errors " << e16 << " " << e32;
  EXPECT_LT(e16, stair32) << "sharp 16: " << e16 << ", stair-step 32: " << stair32;
  EXPECT_LT(e32, 0.02);
}

}  // namespace
}  // namespace fast::flow
