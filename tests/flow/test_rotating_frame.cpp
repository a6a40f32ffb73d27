// Tests of the rotating frame (flow/rotating_frame.hpp): exact discrete solutions (a fluid turning
// with the frame stays at rest; the far field V∞ − Ω × r of a through-flow stays steady), the
// frame invariance of the subgrid model, the inflow values, and the checks of the [frame] section.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "core/config.hpp"
#include "core/error.hpp"
#include "flow/case.hpp"
#include "flow/immersed_bodies.hpp"
#include "flow/immersed_forcing.hpp"
#include "flow/momentum.hpp"
#include "flow/rotating_frame.hpp"
#include "flow/sgs_models.hpp"
#include "flow/solver.hpp"
#include "mesh/primitives.hpp"

using namespace fast::flow;

namespace {

Axis axis(int n, double lo, double hi, bool periodic, double stretch = 0.0) {
  AxisSpec s;
  s.kind = AxisSpec::Kind::coordinates;
  for (int i = 0; i <= n; ++i) {
    const double xi = static_cast<double>(i) / n;
    s.faces.push_back(lo + (hi - lo) * (xi + stretch * xi * (1 - xi)));
  }
  return build_axis(s, periodic, "grid");
}

// Position of the slot of component d at (i, j, k): its face along d, centres along the others.
Vec3d face_position(const Grid& g, int d, int i, int j, int k) {
  const int idx[3] = {i, j, k};
  Vec3d x{};
  for (int e = 0; e < 3; ++e) x[e] = e == d ? g.axes[e].faces[idx[e] + 1] : g.axes[e].centre(idx[e]);
  return x;
}

double max_abs_velocity(const FlowSolver& s) {
  double m = 0;
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < s.grid().n(2); ++k)
      for (int j = 0; j < s.grid().n(1); ++j)
        for (int i = 0; i < s.grid().n(0); ++i) m = std::max(m, std::abs(s.state().u[d](i, j, k)));
  return m;
}

// A box of walls, periodic along z, turning at Ω = 2 rad/s about z with the fluid at rest in it
// (n × n × n/2 cells on [−1, 1]² × [−0.5, 0.5]), and a ball of the radius at `centre` held by
// direct forcing with the frame's load term and the Coriolis exemption of its solid faces.
struct TurningTank {
  std::unique_ptr<FlowSolver> solver;
  std::vector<ImmersedBody> bodies;
  SolidMask mask;
};

TurningTank turning_tank(int n, double radius, const Eigen::Vector3d& centre, int n_lat) {
  BoundarySet bc;
  for (int f = 0; f < 4; ++f) bc.faces[f].type = BoundaryType::wall;
  bc.faces[4].type = bc.faces[5].type = BoundaryType::periodic;
  bc.frame.rotation = {0, 0, 2.0};
  SolverSettings st;
  st.nu = 0.01;
  TurningTank t;
  t.solver = std::make_unique<FlowSolver>(
      Grid({axis(n, -1, 1, false), axis(n, -1, 1, false), axis(n / 2, -0.5, 0.5, true)}), bc, st);
  BodyPlacement at;
  at.transform.translation = fast::Vec3<fast::frame::Cfd>(centre);
  t.bodies = {place_body(
      "ball", fast::mesh::uv_sphere<fast::frame::Body>(Eigen::Vector3d::Zero(), radius, n_lat, 2 * n_lat), at)};
  const Grid& g = t.solver->grid();
  t.mask = build_solid_mask(g, t.bodies);
  auto forcing = std::make_unique<DirectForcing>(g, t.bodies, t.mask);
  forcing->set_frame(g, bc.frame, bc.free_stream());
  t.solver->set_forcing(std::move(forcing));
  t.solver->set_frame_exempt_faces({t.mask.n, t.mask.face_body});
  t.solver->project_initial();
  return t;
}

}  // namespace

// A closed box of walls turning with the frame, the fluid at rest in it (solid-body rotation of
// the inertial frame): the centrifugal term is the discrete gradient of ψ, the projection takes it
// up, the velocity stays zero to round-off and the pressure is ψ + const — on a stretched grid and
// about an axis that is not a grid direction.
TEST(RotatingFrame, FluidTurningWithTheFrameStaysAtRest) {
  BoundarySet bc;
  for (auto& f : bc.faces) f.type = BoundaryType::wall;
  bc.frame.rotation = {0.3, -0.5, 0.7};
  bc.frame.center = {0.1, -0.2, 0.05};
  SolverSettings st;
  st.nu = 0.01;
  st.dt = 0.01;
  FlowSolver s(Grid({axis(12, -1, 1, false, 0.3), axis(10, -1, 1, false), axis(8, -0.5, 0.5, false, -0.2)}), bc, st);
  s.project_initial();
  for (int n = 0; n < 20; ++n) s.step(0.01);
  EXPECT_LT(max_abs_velocity(s), 1e-13);
  // p − ψ is uniform
  const Grid& g = s.grid();
  double lo = 1e300, hi = -1e300;
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i) {
        const double r = s.state().p(i, j, k) -
                         bc.frame.potential({g.axes[0].centre(i), g.axes[1].centre(j), g.axes[2].centre(k)}, {0, 0, 0});
        lo = std::min(lo, r), hi = std::max(hi, r);
      }
  EXPECT_LT(hi - lo, 1e-12);
}

// The same with a sphere on the axis of rotation, held by direct forcing: the fluid stays at rest
// and the force on the sphere (the pressure ψ, symmetric about the axis) is zero to round-off.
TEST(RotatingFrame, BodyOnTheAxisFeelsNoForce) {
  TurningTank t = turning_tank(16, 0.4, Eigen::Vector3d::Zero(), 12);
  FlowSolver& s = *t.solver;
  for (int n = 0; n < 10; ++n) s.step(0.01);
  EXPECT_LT(max_abs_velocity(s), 1e-13);
  for (double f : s.last_loads()[0].momentum) EXPECT_LT(std::abs(f), 1e-12);
}

// Off the axis the pressure ψ pushes the body towards it (centrifugal buoyancy, −V Ω² r_c per
// unit density). The load of the direct forcing (solver pressure p' plus the frame's term) equals
// the surface sum of the reported true pressure p at the fluid cells around the stair-step body
// (surface_loads, an independent evaluation), to round-off; and both are the buoyancy of a sphere
// to the stair-step surface's resolution.
TEST(RotatingFrame, OffAxisBodyFeelsTheCentrifugalBuoyancy) {
  const double omega = 2.0, a = 0.3;
  TurningTank t = turning_tank(40, a, Eigen::Vector3d(0.45, 0.1, 0.0), 24);
  FlowSolver& s = *t.solver;
  const auto& bodies = t.bodies;
  const SolidMask& mask = t.mask;
  for (int n = 0; n < 3; ++n) s.step(0.01);
  EXPECT_LT(max_abs_velocity(s), 1e-13);
  const auto surface =
      surface_loads(s.grid(), bodies, mask, s.state().u, s.state().p, s.settings().nu, SurfaceStress::discrete);
  const auto& load = s.last_loads()[0].momentum;
  const double buoyancy = 4.0 / 3.0 * M_PI * a * a * a * omega * omega;  // per unit distance from the axis
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(load[c], surface[0].pressure[c], 1e-12) << c;
  EXPECT_NEAR(load[0], -buoyancy * 0.45, 0.15 * buoyancy * 0.45);
  EXPECT_NEAR(load[1], -buoyancy * 0.1, 0.15 * buoyancy * 0.1);
  EXPECT_LT(std::abs(load[2]), 1e-12);
}

// A through-flow: inflow at x_min (and on the sides), outflow at x_max, the free stream V∞ and a
// rotation about all three axes. The far field V∞ − Ω × r is linear, so the central convection,
// the interpolated Coriolis term and the boundary values are exact for it on a uniform grid: it
// stays steady to round-off with a uniform pressure (p is the true pressure, not a modified one).
TEST(RotatingFrame, FarFieldOfAThroughFlowIsSteady) {
  BoundarySet bc;
  const Vec3d v_inf{2.0, 0.3, -0.2};
  for (auto& f : bc.faces) {
    f.type = BoundaryType::inflow;
    f.velocity = v_inf;
  }
  bc.faces[1].type = BoundaryType::outflow;
  bc.faces[1].velocity = {0, 0, 0};
  bc.frame.rotation = {0.2, 0.35, -0.25};
  bc.frame.center = {-0.2, 0.1, 0.0};
  SolverSettings st;
  st.nu = 0.01;
  FlowSolver s(Grid({axis(16, -1, 2, false), axis(10, -1, 1, false), axis(8, -1, 1, false)}), bc, st);
  const Grid& g = s.grid();
  auto far = [&](int d, int i, int j, int k) { return bc.far_field(face_position(g, d, i, j, k))[d]; };
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < g.n(2); ++k)
      for (int j = 0; j < g.n(1); ++j)
        for (int i = 0; i < g.n(0); ++i) s.state().u[d](i, j, k) = far(d, i, j, k);
  s.project_initial();
  for (int n = 0; n < 20; ++n) s.step(s.next_dt());
  double err = 0, plo = 1e300, phi = -1e300;
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < g.n(2); ++k)
      for (int j = 0; j < g.n(1); ++j)
        for (int i = 0; i < g.n(0); ++i) err = std::max(err, std::abs(s.state().u[d](i, j, k) - far(d, i, j, k)));
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i)
        plo = std::min(plo, s.state().p(i, j, k)), phi = std::max(phi, s.state().p(i, j, k));
  EXPECT_LT(err, 1e-12);
  EXPECT_LT(phi - plo, 1e-11);
}

// The Coriolis term of the momentum kernel does no work on any grid: Σ V_face u·C = 0 for a random
// field on a stretched periodic grid (C from the kernel with and without Ω).
TEST(RotatingFrame, CoriolisTermDoesNoWork) {
  const Grid g({axis(10, 0, 1, true, 0.4), axis(8, 0, 1, true, -0.3), axis(6, 0, 1, true, 0.2)});
  BoundarySet bc;  // periodic
  const Block b = whole_block(g, bc);
  VelocityField u(b.local, 1), r(b.local, 1), with(b.local, 1), without(b.local, 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 10; ++i) u[d](i, j, k) = noise(rng);
  apply_velocity_boundaries(b, bc, u);
  const Vec3d om{0.3, -1.1, 0.7};
  std::array<Box, 3> boxes;
  std::array<RkStage, 3> rk0, rk1;
  for (int d = 0; d < 3; ++d) {
    boxes[d] = update_box(b, d);
    rk0[d] = RkStage{1.0, 0.0, 0.0};
    rk1[d] = RkStage{1.0, 0.0, 0.0, 2.0 * om[(d + 2) % 3], -2.0 * om[(d + 1) % 3]};
  }
  momentum_rk_update_all(b, u, boxes, 0.01, nullptr, rk0, r, without);
  momentum_rk_update_all(b, u, boxes, 0.01, nullptr, rk1, r, with);
  double work = 0, scale = 0;
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 10; ++i) {
          const int idx[3] = {i, j, k};
          const double v = g.metrics[d].h()[idx[d]] * g.axes[(d + 1) % 3].width(idx[(d + 1) % 3]) *
                           g.axes[(d + 2) % 3].width(idx[(d + 2) % 3]);
          const double c = with[d](i, j, k) - without[d](i, j, k);
          work += v * u[d](i, j, k) * c;
          scale += v * std::abs(u[d](i, j, k) * c);
        }
  EXPECT_GT(scale, 0.1);
  EXPECT_LT(std::abs(work), 1e-13 * scale);
}

// The inflow face takes V∞ − Ω × r at each face slot, normal and tangential (through the ghost).
TEST(RotatingFrame, InflowValuesFollowTheRotation) {
  BoundarySet bc;
  for (auto& f : bc.faces) {
    f.type = BoundaryType::inflow;
    f.velocity = {1.0, 0, 0};
  }
  bc.faces[1].type = BoundaryType::outflow;
  bc.frame.rotation = {0, 0.4, 0.1};
  Grid g({axis(6, -1, 1, false), axis(5, -1, 1, false), axis(4, -1, 1, false)});
  const Block b = whole_block(g, bc);
  VelocityField u(b.local, 1);
  apply_velocity_boundaries(b, bc, u);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j) {
      const Vec3d xn{-1.0, g.axes[1].centre(j), g.axes[2].centre(k)};
      EXPECT_NEAR(u[0](-1, j, k), bc.far_field(xn)[0], 1e-15);
      // tangential v: the mean of ghost and first cell is the far field on the face
      const Vec3d xt{-1.0, g.axes[1].faces[j + 1], g.axes[2].centre(k)};
      EXPECT_NEAR(0.5 * (u[1](-1, j, k) + u[1](0, j, k)), bc.far_field(xt)[1], 1e-15);
    }
}

// The subgrid model sees the inertial gradient: the eddy viscosity of a relative field u in a
// frame turning at Ω equals that of u + Ω × r computed in the inertial frame, and a fluid at rest
// in the inertial frame (u = −Ω × r) gets none.
TEST(RotatingFrame, EddyViscosityDoesNotDependOnTheFrame) {
  const Grid g({axis(8, -1, 1, true), axis(8, -1, 1, true), axis(8, -1, 1, true)});
  const Vec3d omega{0.7, -0.4, 1.1};
  RotatingFrame frame;
  frame.rotation = omega;
  VelocityField u_rel({8, 8, 8}, 1), u_abs({8, 8, 8}, 1), u_still({8, 8, 8}, 1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  for (int d = 0; d < 3; ++d)
    for (int k = -1; k <= 8; ++k)
      for (int j = -1; j <= 8; ++j)
        for (int i = -1; i <= 8; ++i) {
          const int idx[3] = {i, j, k};
          Vec3d x{};
          for (int e = 0; e < 3; ++e)
            x[e] = g.metrics[e].xc()[idx[e]] + (e == d ? 0.5 * g.metrics[e].w()[idx[e]] : 0.0);
          const double w = frame.rotation_velocity(x)[d];
          const double v = noise(rng);
          u_rel[d](i, j, k) = v;
          u_abs[d](i, j, k) = v + w;
          u_still[d](i, j, k) = -w;
        }
  VremanSettings vs;
  VremanModel rotating(vs), inertial(vs), still(vs);
  rotating.set_frame_rotation(omega);
  still.set_frame_rotation(omega);
  Field nu_r({8, 8, 8}, 1), nu_i({8, 8, 8}, 1), nu_s({8, 8, 8}, 1);
  rotating.compute(Block::whole(g), u_rel, nu_r);
  inertial.compute(Block::whole(g), u_abs, nu_i);
  still.compute(Block::whole(g), u_still, nu_s);
  // interior cells (the linear Ω × r is not periodic: the wrapped neighbours of edge cells differ)
  for (int k = 1; k < 7; ++k)
    for (int j = 1; j < 7; ++j)
      for (int i = 1; i < 7; ++i) {
        EXPECT_NEAR(nu_r(i, j, k), nu_i(i, j, k), 1e-13 * std::abs(nu_i(i, j, k)) + 1e-16);
        EXPECT_LT(std::abs(nu_s(i, j, k)), 1e-14);
      }
}

// [frame] checks: one line naming the key, the value and what was expected.
namespace {

std::string through_flow_case(const std::string& frame, const std::string& sides = "inflow") {
  return R"([fluid]
nu_m2_s = 0.01
[boundary.x_min]
type = "inflow"
velocity_m_s = [2.0, 0.0, 0.0]
[boundary.x_max]
type = "outflow"
[boundary.y_min]
type = ")" +
         sides +
         R"("
velocity_m_s = [2.0, 0.0, 0.0]
[boundary.y_max]
type = ")" +
         sides +
         R"("
velocity_m_s = [2.0, 0.0, 0.0]
[boundary.z_min]
type = "periodic"
[boundary.z_max]
type = "periodic"
[grid.x]
min_m = -1.0
max_m = 2.0
cells = 12
[grid.y]
min_m = -1.0
max_m = 1.0
cells = 8
[grid.z]
min_m = 0.0
max_m = 1.0
cells = 4
[time]
end_s = 0.1
)" + frame;
}

std::string read_error(const std::string& text) {
  try {
    (void)read_case(fast::Config::from_string(text, "case.toml"));
  } catch (const fast::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RotatingFrame, CaseSectionIsRead) {
  const FlowCase c = read_case(fast::Config::from_string(
      through_flow_case("[frame]\nrotation_rad_s = [0.0, 0.0, 0.5]\ncenter_m = [0.0, 0.0, 0.5]\n"), "case.toml"));
  EXPECT_TRUE(c.boundaries.frame.active());
  EXPECT_DOUBLE_EQ(c.boundaries.frame.rotation[2], 0.5);
  EXPECT_DOUBLE_EQ(c.boundaries.frame.center[2], 0.5);
}

TEST(RotatingFrame, CenterOutsideTheDomainIsRefused) {
  const std::string e =
      read_error(through_flow_case("[frame]\nrotation_rad_s = [0.0, 0.0, 0.5]\ncenter_m = [0.0, 3.0, 0.5]\n"));
  EXPECT_NE(e.find("frame.center_m"), std::string::npos) << e;
  EXPECT_NE(e.find("inside the domain"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(RotatingFrame, RotationAcrossAPeriodicDirectionIsRefused) {
  const std::string e =
      read_error(through_flow_case("[frame]\nrotation_rad_s = [0.0, 0.5, 0.0]\ncenter_m = [0.0, 0.0, 0.5]\n"));
  EXPECT_NE(e.find("frame.rotation_rad_s"), std::string::npos) << e;
  EXPECT_NE(e.find("about z only"), std::string::npos) << e;
}

// Walls and an outflow: nowhere for the far field to enter.
TEST(RotatingFrame, RotationWithoutInflowFaceIsRefused) {
  std::string text = through_flow_case("[frame]\nrotation_rad_s = [0.0, 0.0, 0.5]\ncenter_m = [0.0, 0.0, 0.5]\n");
  const std::string inflow = "[boundary.x_min]\ntype = \"inflow\"\nvelocity_m_s = [2.0, 0.0, 0.0]\n";
  text.replace(text.find(inflow), inflow.size(), "[boundary.x_min]\ntype = \"wall\"\n");
  for (const char* side : {"[boundary.y_min]\ntype = \"inflow\"", "[boundary.y_max]\ntype = \"inflow\""}) {
    const std::string s = side;
    text.replace(text.find(s), s.size(), s.substr(0, s.find('\n')) + "\ntype = \"wall\"");
  }
  const std::string e = read_error(text);
  EXPECT_NE(e.find("frame.rotation_rad_s"), std::string::npos) << e;
  EXPECT_NE(e.find("no inflow face"), std::string::npos) << e;
}

// Ω z-axis, centre at x = 0: at the inflow face x = −1 the rotation takes Ω |y| away from the
// 2 m/s free stream at the corners y = ±1, so it reverses beyond |Ω| = 2 rad/s.
TEST(RotatingFrame, ReversingInflowIsRefusedWithTheLimit) {
  EXPECT_EQ(read_error(through_flow_case("[frame]\nrotation_rad_s = [0.0, 0.0, 1.9]\ncenter_m = [0.0, 0.0, 0.5]\n")),
            "");
  const std::string e =
      read_error(through_flow_case("[frame]\nrotation_rad_s = [0.0, 0.0, 2.5]\ncenter_m = [0.0, 0.0, 0.5]\n"));
  EXPECT_NE(e.find("frame.rotation_rad_s"), std::string::npos) << e;
  EXPECT_NE(e.find("x_min"), std::string::npos) << e;
  EXPECT_NE(e.find("below 2 rad/s"), std::string::npos) << e;
}
