// Tests of the time integration and spatial discretisation of FlowSolver against exact solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "flow/sgs_models.hpp"
#include "flow/solver.hpp"

using namespace fast::flow;
constexpr double pi = std::numbers::pi;

namespace {

Grid uniform_grid(std::array<int, 3> n, std::array<double, 3> len, std::array<bool, 3> periodic) {
  std::array<Axis, 3> a;
  for (int d = 0; d < 3; ++d) {
    AxisSpec s;
    s.kind = AxisSpec::Kind::uniform;
    s.min = 0;
    s.max = len[d];
    s.cells = n[d];
    a[d] = build_axis(s, periodic[d], "grid");
  }
  return Grid(a);
}

BoundarySet all_periodic() {
  return BoundarySet{};
}

// 2-D Taylor–Green vortex in x-y, periodic box (2 pi)^2 x one cell: u = sin x cos y e^{-2 nu t},
// v = -cos x sin y e^{-2 nu t} (exact solution of the Navier–Stokes equations).
struct Tgv2d {
  double nu;
  double u(double x, double y, double t) const { return std::sin(x) * std::cos(y) * std::exp(-2 * nu * t); }
  double v(double x, double y, double t) const { return -std::cos(x) * std::sin(y) * std::exp(-2 * nu * t); }
};

void set_tgv2d(FlowSolver& s, const Tgv2d& e) {
  const auto& g = s.grid();
  auto& u = s.state().u;
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i) {
        u[0](i, j, k) = e.u(g.axes[0].faces[i + 1], g.axes[1].centre(j), 0);
        u[1](i, j, k) = e.v(g.axes[0].centre(i), g.axes[1].faces[j + 1], 0);
        u[2](i, j, k) = 0;
      }
  s.project_initial();
}

double tgv2d_error(const FlowSolver& s, const Tgv2d& e) {
  const auto& g = s.grid();
  const auto& u = s.state().u;
  const double t = s.state().time;
  double m = 0;
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i) {
        m = std::max(m, std::abs(u[0](i, j, k) - e.u(g.axes[0].faces[i + 1], g.axes[1].centre(j), t)));
        m = std::max(m, std::abs(u[1](i, j, k) - e.v(g.axes[0].centre(i), g.axes[1].faces[j + 1], t)));
      }
  return m;
}

double run_tgv2d(int n, double dt, double t_end, double nu) {
  SolverSettings st;
  st.nu = nu;
  FlowSolver s(uniform_grid({n, n, 1}, {2 * pi, 2 * pi, 1.0}, {true, true, true}), all_periodic(), st);
  Tgv2d e{nu};
  set_tgv2d(s, e);
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int i = 0; i < steps; ++i) s.step(t_end / steps);
  EXPECT_LT(s.max_divergence(), 1e-10);
  return tgv2d_error(s, e);
}

}  // namespace

// Second order in space: the error of the 2-D Taylor–Green vortex falls by ~4 per halving of h
// (time step small enough that the time error is negligible).
TEST(FlowSolver, TaylorGreen2dSecondOrderInSpace) {
  const double nu = 0.1, t = 0.5;
  const double e16 = run_tgv2d(16, 0.005, t, nu);
  const double e32 = run_tgv2d(32, 0.005, t, nu);
  const double order = std::log2(e16 / e32);
  std::printf("TGV 2-D space: e16 %.3e e32 %.3e order %.2f\n", e16, e32, order);
  EXPECT_GT(order, 1.85) << "e16 " << e16 << " e32 " << e32;
  EXPECT_LT(e32, 5e-3);
}

// Second order (or better) in time: fixed grid, the difference to a reference run with a much
// smaller step falls by >= 4 per halving of dt.
TEST(FlowSolver, TaylorGreen2dSecondOrderInTime) {
  const double nu = 0.05, t = 1.0;
  const int n = 16;
  const double ref = run_tgv2d(n, 0.005, t, nu);
  const double e1 = std::abs(run_tgv2d(n, 0.2, t, nu) - ref);
  const double e2 = std::abs(run_tgv2d(n, 0.1, t, nu) - ref);
  std::printf("TGV 2-D time: e(dt=0.2) %.3e e(dt=0.1) %.3e order %.2f\n", e1, e2, std::log2(e1 / e2));
  EXPECT_GT(std::log2(e1 / e2), 1.9) << e1 << " " << e2;
}

namespace {

// Periodic axis on [0, 2 pi] stretched smoothly: x = xi - a sin(xi), xi uniform.
Axis stretched_periodic(int n, double a) {
  AxisSpec s;
  s.kind = AxisSpec::Kind::coordinates;
  for (int i = 0; i <= n; ++i) {
    const double xi = 2 * pi * i / n;
    s.faces.push_back(xi - a * std::sin(xi));
  }
  return build_axis(s, true, "grid");
}

// Arnold–Beltrami–Childress flow: a Beltrami field (curl u = u), so u . grad u = grad |u|^2/2 and
// u(t) = u(0) e^{-nu t} solves the Navier–Stokes equations exactly in the periodic box (2 pi)^3.
struct Abc {
  double A = 1.0, B = 0.7, C = 0.4, nu = 0.1;
  std::array<double, 3> u(double x, double y, double z, double t) const {
    const double f = std::exp(-nu * t);
    return {f * (A * std::sin(z) + C * std::cos(y)), f * (B * std::sin(x) + A * std::cos(z)),
            f * (C * std::sin(y) + B * std::cos(x))};
  }
};

double face_coord(const Grid& g, int d, int comp, int idx) {
  return d == comp ? g.axes[d].faces[idx + 1] : g.axes[d].centre(idx);
}

double run_abc(int n, double stretch, double cfl, double t_end) {
  SolverSettings st;
  Abc e;
  st.nu = e.nu;
  st.cfl = cfl;
  Grid g({stretched_periodic(n, stretch), stretched_periodic(n, stretch * 0.5), stretched_periodic(n, stretch)});
  FlowSolver s(g, BoundarySet{}, st);
  auto set = [&](bool compare) {
    double err = 0;
    auto& u = s.state().u;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          for (int c = 0; c < 3; ++c) {
            const auto v = e.u(face_coord(s.grid(), 0, c, i), face_coord(s.grid(), 1, c, j),
                               face_coord(s.grid(), 2, c, k), s.state().time);
            if (compare)
              err = std::max(err, std::abs(u[c](i, j, k) - v[c]));
            else
              u[c](i, j, k) = v[c];
          }
    return err;
  };
  set(false);
  s.project_initial();
  while (s.state().time < t_end - 1e-12) s.step(std::min(s.next_dt(), t_end - s.state().time));
  EXPECT_LT(s.max_divergence(), 1e-9);
  return set(true);
}

}  // namespace

// 3-D exact solution on a grid stretched in all three directions: second order in space.
TEST(FlowSolver, BeltramiFlow3dStretchedSecondOrder) {
  const double e12 = run_abc(12, 0.3, 0.25, 0.5);
  const double e24 = run_abc(24, 0.3, 0.25, 0.5);
  std::printf("Beltrami 3-D stretched: e12 %.3e e24 %.3e order %.2f\n", e12, e24, std::log2(e12 / e24));
  EXPECT_GT(std::log2(e12 / e24), 1.8) << e12 << " " << e24;
  EXPECT_LT(e24, 2e-2);
}

// Inviscid periodic flow on a stretched grid: the discrete kinetic energy does not grow (the
// convective operator is skew-symmetric; RK3 adds only a tiny dissipation).
TEST(FlowSolver, InviscidEnergyDoesNotGrow) {
  SolverSettings st;
  st.nu = 0.0;
  st.cfl = 0.5;
  const int n = 16;
  Grid g({stretched_periodic(n, 0.4), stretched_periodic(n, 0.2), stretched_periodic(n, 0.3)});
  FlowSolver s(g, BoundarySet{}, st);
  unsigned seed = 7;
  auto rnd = [&] {
    seed = seed * 1103515245u + 12345u;
    return ((seed >> 8) & 0xffff) / 32768.0 - 1.0;
  };
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) s.state().u[c](i, j, k) = rnd();
  s.project_initial();
  const double e0 = s.kinetic_energy();
  double prev = e0;
  for (int step = 0; step < 60; ++step) {
    s.step(s.next_dt());
    const double e = s.kinetic_energy();
    EXPECT_LE(e, prev * (1 + 1e-13)) << "step " << step;
    prev = e;
  }
  // and it is conserved to the time-integration error, not dissipated by the space discretisation
  std::printf("inviscid energy: E0 %.6e E60 %.6e relative change %.2e\n", e0, prev, prev / e0 - 1);
  EXPECT_GT(prev, 0.99 * e0);
}

namespace {

// Poiseuille: body force f in x between walls at y = 0, H; exact u = f y (H - y) / (2 nu).
double run_poiseuille(int n) {
  SolverSettings st;
  st.nu = 0.01;
  st.fourier = 0.5;
  st.body_force = {0.08, 0, 0};
  BoundarySet bc;
  bc.faces[2].type = BoundaryType::wall;
  bc.faces[3].type = BoundaryType::wall;
  FlowSolver s(uniform_grid({2, n, 1}, {1.0, 1.0, 1.0}, {true, false, true}), bc, st);
  s.project_initial();
  while (s.state().time < 150.0) s.step(s.next_dt());
  double err = 0;
  for (int j = 0; j < n; ++j) {
    const double y = s.grid().axes[1].centre(j);
    err = std::max(err, std::abs(s.state().u[0](0, j, 0) - 0.08 * y * (1 - y) / 0.02));
    EXPECT_NEAR(s.state().u[1](0, j, 0), 0.0, 1e-12);
  }
  return err;
}

}  // namespace

TEST(FlowSolver, PoiseuilleExactToSecondOrder) {
  const double e8 = run_poiseuille(8);
  const double e16 = run_poiseuille(16);
  // of a centreline speed of 1 m/s; the wall ghost (u_g = -u_0) makes the error f h^2 / (8 nu)
  EXPECT_LT(e16, 1.05 * 0.08 / 256 / 0.08);
  std::printf("Poiseuille: e8 %.3e e16 %.3e order %.2f\n", e8, e16, std::log2(e8 / e16));
  EXPECT_GT(std::log2(e8 / e16), 1.9) << e8 << " " << e16;
}

namespace {

// nu_t = constant everywhere (an eddy-viscosity model for the hook test).
class ConstantEddyViscosity : public EddyViscosityModel {
 public:
  explicit ConstantEddyViscosity(double v) : v_(v) {}
  std::string name() const override { return "constant"; }
  void compute(const Block& b, const VelocityField&, Field& nu_t) override {
    for (int k = 0; k < b.n(2); ++k)
      for (int j = 0; j < b.n(1); ++j)
        for (int i = 0; i < b.n(0); ++i) nu_t(i, j, k) = v_;
    ++calls;
  }
  int calls = 0;

 private:
  double v_;
};

// Removes all x-velocity (a "body" filling the box) and accounts for the momentum.
class RemoveX : public ForcingHook {
 public:
  std::string name() const override { return "remove-x"; }
  std::vector<std::string> bodies() const override { return {"box"}; }
  void apply(const Grid& g, const ForcingStage&, VelocityField& u, std::vector<BodyLoad>& loads) override {
    for (int k = 0; k < g.n(2); ++k)
      for (int j = 0; j < g.n(1); ++j)
        for (int i = 0; i < g.n(0); ++i) {
          const double vol = g.metrics[0].h()[i] * g.axes[1].width(j) * g.axes[2].width(k);
          loads[0].momentum[0] += u[0](i, j, k) * vol;
          u[0](i, j, k) = 0.0;
        }
  }
};

}  // namespace

// Hook (a): the full-stress variable-viscosity diffusion with nu + nu_t equals the constant-
// viscosity Laplacian of nu + nu_t on a divergence-free field; the model is called once per stage.
TEST(FlowSolver, EddyViscosityHookMatchesConstantViscosity) {
  SolverSettings a;
  a.nu = 0.05;
  SolverSettings b;
  b.nu = 0.1;
  Grid g({stretched_periodic(12, 0.3), stretched_periodic(12, 0.2), stretched_periodic(8, 0.1)});
  FlowSolver with_model(g, BoundarySet{}, a);
  FlowSolver plain(g, BoundarySet{}, b);
  auto model = std::make_unique<ConstantEddyViscosity>(0.05);
  auto* m = model.get();
  with_model.set_eddy_viscosity(std::move(model));
  Abc e;
  for (FlowSolver* s : {&with_model, &plain}) {
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 12; ++i)
          for (int c = 0; c < 3; ++c) {
            const auto v = e.u(face_coord(g, 0, c, i), face_coord(g, 1, c, j), face_coord(g, 2, c, k), 0);
            s->state().u[c](i, j, k) = v[c];
          }
    s->project_initial();
  }
  for (int n = 0; n < 5; ++n) {
    with_model.step(0.01);
    plain.step(0.01);
  }
  EXPECT_EQ(m->calls, 15);
  double d = 0;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 12; ++i)
          d = std::max(d, std::abs(with_model.state().u[c](i, j, k) - plain.state().u[c](i, j, k)));
  EXPECT_LT(d, 1e-10);
  EXPECT_NE(with_model.effective_viscosity(), nullptr);
}

// ν_t once per step: after a step the solver's ν_t is the model's ν_t of the velocity the step
// started from (a second model applied to a copy of it), bitwise; with the default (every stage)
// it is that of the last stage's velocity, which differs.
TEST(FlowSolver, EddyViscosityOncePerStepComesFromTheStepsInitialVelocity) {
  SolverSettings st;
  st.nu = 0.01;
  Grid g({stretched_periodic(12, 0.3), stretched_periodic(10, 0.2), stretched_periodic(8, 0.1)});
  Abc e;
  std::map<bool, double> differs;
  for (const bool once : {true, false}) {
    FlowSolver s(g, BoundarySet{}, st);
    s.set_eddy_viscosity(
        std::make_unique<VremanModel>(VremanSettings{}),
        once ? FlowSolver::EddyViscosityUpdate::once_per_step : FlowSolver::EddyViscosityUpdate::every_stage);
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 12; ++i)
          for (int c = 0; c < 3; ++c) {
            const auto v = e.u(face_coord(g, 0, c, i), face_coord(g, 1, c, j), face_coord(g, 2, c, k), 0);
            s.state().u[c](i, j, k) = v[c] * (1.0 + 0.3 * std::sin(1.0 + i + 2 * j + 3 * k));
          }
    s.project_initial();
    s.step(0.02);
    const VelocityField start = s.state().u;  // the next step starts here
    s.step(0.02);
    VremanModel reference(VremanSettings{});
    Field nu_t(s.block().local, 1);
    reference.compute(s.block(), start, nu_t);
    double d = 0, scale = 0;
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 12; ++i) {
          d = std::max(d, std::abs((*s.eddy_viscosity())(i, j, k) - nu_t(i, j, k)));
          scale = std::max(scale, nu_t(i, j, k));
        }
    EXPECT_GT(scale, 0.0);
    differs[once] = d / scale;
  }
  EXPECT_EQ(differs[true], 0.0);
  EXPECT_GT(differs[false], 1e-6);
}

// Hook (b): the forcing sees the predicted velocity; the momentum it removes, divided by dt, is
// the load: a uniform stream U in a periodic box of volume V loses U V in the first stage.
TEST(FlowSolver, ForcingHookAccumulatesRemovedMomentum) {
  SolverSettings st;
  st.nu = 0.01;
  FlowSolver s(uniform_grid({8, 4, 4}, {2.0, 1.0, 1.0}, {true, true, true}), BoundarySet{}, st);
  s.set_forcing(std::make_unique<RemoveX>());
  for (double& v : s.state().u[0].storage()) v = 1.5;
  s.project_initial();
  s.step(0.02);
  ASSERT_EQ(s.last_loads().size(), 1u);
  EXPECT_EQ(s.last_loads()[0].name, "box");
  EXPECT_NEAR(s.last_loads()[0].momentum[0], 1.5 * 2.0 / 0.02, 1e-9);
  EXPECT_NEAR(s.state().u[0](3, 2, 2), 0.0, 1e-14);
}
