// Tests of direct forcing and of the two load methods: removed momentum on a synthetic field
// (independent sums), the stair-step surface integral for a linear pressure and a linear shear
// (exact), the per-stage momentum identity (the surface fluxes of the stage velocities reproduce the
// forcing integral to round-off; a probe written here re-projects each stage itself), the library's
// step-by-step split (BalancedDirectForcing), and a run past a cube (divergence at round-off, the
// end-of-step surface balance within 6 % of the forcing integral).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "flow/immersed_forcing.hpp"
#include "flow/poisson.hpp"
#include "flow/projection.hpp"
#include "flow/rk3.hpp"
#include "flow/sgs_models.hpp"
#include "flow/solver.hpp"
#include "mesh/primitives.hpp"

namespace fast::flow {
namespace {

Axis uniform(int n, double lo, double hi, bool periodic = false) {
  Axis a;
  for (int i = 0; i <= n; ++i) a.faces.push_back(lo + (hi - lo) * i / n);
  a.periodic = periodic;
  return a;
}

ImmersedBody box_body(const std::string& name, Eigen::Vector3d lo, Eigen::Vector3d hi, Eigen::Vector3d ref) {
  BodyPlacement p;
  p.reference_point_body = ref;
  return place_body(name, mesh::box<frame::Body>(lo, hi), p);
}

// The flow past a cube of the solver tests: a 4 x 2 x 2 m box of 32 x 16 x 16 cells, uniform inflow
// of 1 m/s at x_min, convective outflow at x_max, free-slip sides, nu = 0.02 m^2/s; the 0.5 m cube at
// x = 1.0-1.5 m (Re = U D / nu = 25, 4 cells across), moments about its centre.
constexpr double kCubeFlowNu = 0.02;  // m^2/s

BoundarySet cube_flow_boundaries() {
  BoundarySet bc;
  bc.faces[0] = {BoundaryType::inflow, {1.0, 0, 0}};
  bc.faces[1] = {BoundaryType::outflow, {}};
  for (int f = 2; f < 6; ++f) bc.faces[static_cast<std::size_t>(f)].type = BoundaryType::free_slip;
  return bc;
}

FlowSolver cube_flow_solver() {
  SolverSettings st;
  st.nu = kCubeFlowNu;
  return FlowSolver(Grid({uniform(32, 0, 4), uniform(16, 0, 2), uniform(16, 0, 2)}), cube_flow_boundaries(), st);
}

std::vector<ImmersedBody> cube_flow_body() {
  return {box_body("cube", {1.0, 0.75, 0.75}, {1.5, 1.25, 1.25}, {1.25, 1.0, 1.0})};
}

TEST(ImmersedForcing, RemovesTheMomentumOfSolidFacesAndZeroesThem) {
  const Grid g({uniform(10, 0, 1), uniform(10, 0, 1), uniform(10, 0, 1)});
  // 4×2×4 solid cells; reference point 0.2 m below the body's centre in y
  const std::vector<ImmersedBody> bodies{box_body("box", {0.3, 0.3, 0.2}, {0.7, 0.5, 0.6}, {0.5, 0.2, 0.4})};
  const SolidMask mask = build_solid_mask(g, bodies);
  DirectForcing forcing(g, bodies, mask);
  EXPECT_EQ(forcing.solid_faces(), 40u + 48u + 40u);
  VelocityField u({10, 10, 10}, 1);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        u[0](i, j, k) = 2.0;
        u[1](i, j, k) = -1.0;
        u[2](i, j, k) = 0.0;
      }
  VelocityField copy = u;
  impose_bodies(Block::whole(g, {false, false, false}), g, bodies, mask, copy);
  std::vector<BodyLoad> loads(1);
  forcing.apply(g, ForcingStage{}, u, loads);
  for (int d = 0; d < 3; ++d)
    for (std::size_t n = 0; n < u[d].storage().size(); ++n) EXPECT_EQ(copy[d].storage()[n], u[d].storage()[n]);
  // 40 x-faces and 48 y-faces of volume 0.1³ each
  EXPECT_NEAR(loads[0].momentum[0], 2.0 * 40 * 1e-3, 1e-15);
  EXPECT_NEAR(loads[0].momentum[1], -1.0 * 48 * 1e-3, 1e-15);
  EXPECT_EQ(loads[0].momentum[2], 0.0);
  // moment about (0.5, 0.2, 0.4): the x-faces sit at y centres 0.35, 0.45 (arm_y 0.15, 0.25; mean 0.2),
  // so L_z = −Σ arm_y m_x = −0.2 × 0.08; the y-faces are symmetric in x about 0.5 (L_z from m_y = 0)
  EXPECT_NEAR(loads[0].angular_momentum[2], -0.2 * 0.08, 1e-14);
  EXPECT_NEAR(loads[0].angular_momentum[0], 0.0, 1e-14);  // y-faces symmetric in z about 0.4
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        for (int d = 0; d < 3; ++d) {
          const bool solid = mask.face_body[static_cast<std::size_t>(d)][mask.index(i, j, k)] != 0;
          if (solid) {
            EXPECT_EQ(u[d](i, j, k), 0.0);
          }
        }
        if (!mask.face_body[0][mask.index(i, j, k)]) {
          EXPECT_EQ(u[0](i, j, k), 2.0);
        }
      }
}

TEST(ImmersedForcing, SurfaceIntegralIsExactForLinearPressureAndShear) {
  // a slab through the whole periodic x–z extent, y in [0.4, 0.6]: only its two y-faces are surface
  const Grid g({uniform(8, 0, 1, true), uniform(20, 0, 1), uniform(6, 0, 0.6, true)});
  const std::vector<ImmersedBody> bodies{box_body("slab", {0, 0.4, 0}, {1, 0.6, 0.6}, {0.5, 0.5, 0.3})};
  const SolidMask mask = build_solid_mask(g, bodies);
  ASSERT_EQ(mask.solid_cells(), 8u * 4u * 6u);
  const std::array<int, 3> dec = {8, 20, 6};
  VelocityField u(dec, 1);
  Field p(dec, 1);
  const double G = 3.0, gamma = 2.0, nu = 0.01;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 8; ++i) {
        const double y = g.axes[1].centre(j);
        p(i, j, k) = 1.5 + G * y;
        u[0](i, j, k) = y > 0.6 ? gamma * (y - 0.6) : (y < 0.4 ? gamma * (0.4 - y) : 0.0);
      }
  const auto loads = surface_loads(g, bodies, mask, u, p, nu, SurfaceStress::extrapolated);
  ASSERT_EQ(loads.size(), 1u);
  const double area = 1.0 * 0.6;
  // −∮ p n dA = −G V e_y (divergence theorem, p linear); V = 0.2 × area
  EXPECT_NEAR(loads[0].pressure.y(), -G * 0.2 * area, 1e-12);
  EXPECT_NEAR(loads[0].pressure.x(), 0.0, 1e-12);
  // both faces dragged along +x by ν γ per unit area
  EXPECT_NEAR(loads[0].viscous.x(), 2 * nu * gamma * area, 1e-12);
  EXPECT_NEAR(loads[0].area, 2 * area, 1e-12);
  // moment about the centre: the shear on the top (+0.1 m) and bottom (−0.1 m) faces cancels
  EXPECT_NEAR(loads[0].moment.z(), 0.0, 1e-12);
  // the discrete evaluation: p at the fluid centres y = 0.625 and 0.375; the x-faces of the first
  // fluid cells (u = γ × 0.025) shear against the solid x-faces one centre distance (0.05 m) away
  const auto disc = surface_loads(g, bodies, mask, u, p, nu, SurfaceStress::discrete);
  EXPECT_NEAR(disc[0].pressure.y(), -G * 0.25 * area, 1e-12);
  EXPECT_NEAR(disc[0].viscous.x(), 2 * nu * gamma * 0.025 / 0.05 * area, 1e-12);
}

// Wraps DirectForcing and, at every Runge–Kutta stage k, predicts the momentum the forcing is about
// to remove from the surface fluxes alone (surface_loads, momentum_balance) of the stage velocities:
//   Σ_solid V u*_k = α_{k−1} dt_{k−1} P(φ_{k−1}) + dt γ_k F(u_{k−1}) + dt ζ_k F(u_{k−2}),
// where P is the pressure part (the previous stage's projection left u = −α dt Gφ on the solid
// faces) and F the convective + viscous flux into the solid faces' control volumes. The stage
// velocities and φ come from its own projection of the forced u* (the same operators the solver
// uses, flow/projection.hpp), checked against the solver's state after every step.
class BalanceProbe : public ForcingHook {
 public:
  BalanceProbe(const Grid& g, const BoundarySet& bc, const std::vector<ImmersedBody>& bodies, const SolidMask& mask,
               double nu)
      : bc_(bc), block_(whole_block(g, bc)), bodies_(bodies), mask_(mask), nu_(nu), inner_(g, bodies, mask) {
    PoissonOptions opt;
    opt.threads = 1;
    opt.planning = PoissonPlanning::estimate;
    poisson_ = std::make_unique<PoissonSolver>(make_poisson_axes(g, bc), opt);
  }
  std::string name() const override { return "balance-probe"; }
  std::vector<std::string> bodies() const override { return inner_.bodies(); }
  void apply(const Grid& g, const ForcingStage& st, VelocityField& u, std::vector<BodyLoad>& loads) override {
    using rk3::gamma, rk3::zeta;
    const int k = st.stage;
    const double alpha = rk3::alpha(k), dt = st.dt_stage / alpha;
    const Field* nu_now = st.effective_viscosity;  // ν + ν_t of u_{k−1} (null without a model)
    const std::array<double, 3> before = loads[0].momentum;
    inner_.apply(g, st, u, loads);
    Eigen::Vector3d removed;
    for (int c = 0; c < 3; ++c)
      removed[c] = loads[0].momentum[static_cast<std::size_t>(c)] - before[static_cast<std::size_t>(c)];
    if (stages_seen_ >= 2) {
      Eigen::Vector3d predicted = prev_alpha_dt_ * pressure_prev_ + dt * gamma[k] * flux(g, u_prev_, nu_now);
      if (k > 0) predicted += dt * zeta[k] * flux(g, u_prev2_, nu_prev_ ? &*nu_prev_ : nullptr);
      worst = std::max(worst, (predicted - removed).norm() / removed.norm());
      ++checked;
    }
    // the stage's projection, as the solver does it: u_k = u* − α dt G φ
    u_prev2_ = u_prev_;
    nu_prev_.reset();
    if (nu_now) nu_prev_ = *nu_now;
    u_prev_ = u;
    auto work = poisson_->workspace();
    divergence_to_array(block_, u_prev_, 1.0 / (alpha * dt), work);
    poisson_->solve(work);
    correct_velocity_flat(block_, work, alpha * dt, u_prev_);
    apply_velocity_boundaries(block_, bc_, u_prev_);
    Field phi({g.n(0), g.n(1), g.n(2)}, 1);
    array_to_field(work, phi);
    pressure_prev_ = surface_loads(g, bodies_, mask_, u_prev_, phi, nu_, SurfaceStress::momentum_balance)[0].pressure;
    prev_alpha_dt_ = alpha * dt;
    ++stages_seen_;
  }
  // max |u_k(probe) − u(solver)| over the faces: the probe's stage velocities are the solver's
  double state_mismatch(const VelocityField& u) const {
    double m = 0;
    for (int d = 0; d < 3; ++d)
      for (std::size_t n = 0; n < u[d].storage().size(); ++n)
        m = std::max(m, std::abs(u[d].storage()[n] - u_prev_[d].storage()[n]));
    return m;
  }

  double worst = 0;  // largest relative residual |predicted − removed| / |removed| over the stages
  int checked = 0;

 private:
  Eigen::Vector3d flux(const Grid& g, const VelocityField& u, const Field* nuf) const {
    const Field zero({g.n(0), g.n(1), g.n(2)}, 1);
    const SurfaceLoad l = surface_loads(g, bodies_, mask_, u, zero, nu_, SurfaceStress::momentum_balance, nuf)[0];
    return l.convective + l.viscous;
  }

  BoundarySet bc_;
  Block block_;
  std::vector<ImmersedBody> bodies_;
  SolidMask mask_;
  double nu_;
  DirectForcing inner_;
  std::unique_ptr<PoissonSolver> poisson_;
  VelocityField u_prev_, u_prev2_;
  std::optional<Field> nu_prev_;
  Eigen::Vector3d pressure_prev_ = Eigen::Vector3d::Zero();
  double prev_alpha_dt_ = 0;
  int stages_seen_ = 0;
};

// The per-stage momentum identity on a cube at Re 25 (4 cells across), without and with the Vreman
// eddy viscosity (full stress form, variable ν): round-off, not a truncation error.
void check_balance(bool les) {
  const BoundarySet bc = cube_flow_boundaries();
  FlowSolver s = cube_flow_solver();
  const std::vector<ImmersedBody> bodies = cube_flow_body();
  const SolidMask mask = build_solid_mask(s.grid(), bodies);
  auto probe = std::make_unique<BalanceProbe>(s.grid(), bc, bodies, mask, kCubeFlowNu);
  BalanceProbe* pr = probe.get();
  s.set_forcing(std::move(probe));
  if (les) {
    auto model = std::make_unique<VremanModel>(VremanSettings{.constant = 0.2});
    model->set_solid_cells(mask.solid_cells_mask());
    s.set_eddy_viscosity(std::move(model));
  }
  for (double& x : s.state().u[0].storage()) x = 1.0;
  s.project_initial();
  double mismatch = 0;
  for (int n = 0; n < 25; ++n) {
    s.step(s.next_dt());
    mismatch = std::max(mismatch, pr->state_mismatch(s.state().u));
  }
  std::printf("%s: %d stages checked, largest relative residual %.3g, probe/solver velocity mismatch %.3g m/s\n",
              les ? "Vreman LES" : "no model", pr->checked, pr->worst, mismatch);
  EXPECT_EQ(pr->checked, 3 * 25 - 2);
  EXPECT_LT(mismatch, 1e-12);
  EXPECT_LT(pr->worst, 1e-10);
}

TEST(ImmersedForcing, SurfaceMomentumBalanceEqualsTheForcingIntegralEveryStage) {
  check_balance(false);
}
TEST(ImmersedForcing, SurfaceMomentumBalanceEqualsTheForcingIntegralWithEddyViscosity) {
  check_balance(true);
}

// The library's step-by-step split (BalancedDirectForcing): the forcing integral the solver reports
// equals pressure + convective + viscous parts every step (from the second on), to round-off.
TEST(ImmersedForcing, BalancedForcingSplitsTheForcingIntegralEveryStep) {
  FlowSolver s = cube_flow_solver();
  const std::vector<ImmersedBody> bodies = cube_flow_body();
  const SolidMask mask = build_solid_mask(s.grid(), bodies);
  auto hook = std::make_unique<BalancedDirectForcing>(s.grid(), s.boundaries(), s.settings().nu, bodies, mask);
  const BalancedDirectForcing* h = hook.get();
  s.set_forcing(std::move(hook));
  auto model = std::make_unique<VremanModel>(VremanSettings{.constant = 0.1});
  model->set_solid_cells(mask.solid_cells_mask());
  s.set_eddy_viscosity(std::move(model));
  for (double& x : s.state().u[0].storage()) x = 1.0;
  s.project_initial();
  s.step(s.next_dt());
  EXPECT_FALSE(h->ready());
  double worst = 0;
  for (int n = 0; n < 20; ++n) {
    s.step(s.next_dt());
    ASSERT_TRUE(h->ready());
    const Eigen::Vector3d forcing(s.last_loads()[0].momentum[0], s.last_loads()[0].momentum[1],
                                  s.last_loads()[0].momentum[2]);
    const SurfaceLoad& b = h->breakdown()[0];
    worst = std::max(worst, (forcing - b.force()).norm() / forcing.norm());
    EXPECT_NEAR(h->residual()[0].norm() / forcing.norm(), 0.0, 1e-12);
    EXPECT_GT(b.pressure.x(), 0.0);  // drag from the pressure and from the shear
    EXPECT_GT(b.viscous.x(), 0.0);
  }
  std::printf("forcing integral vs its surface split: largest relative difference %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(ImmersedForcing, SolverRunPastACube) {
  // Re = U D / ν = 1 × 0.5 / 0.02 = 25; 4 cells across the cube; inflow / convective outflow
  FlowSolver s = cube_flow_solver();
  const std::vector<ImmersedBody> bodies = cube_flow_body();
  const SolidMask mask = build_solid_mask(s.grid(), bodies);
  ASSERT_EQ(mask.solid_cells(), 64u);
  s.set_forcing(std::make_unique<DirectForcing>(s.grid(), bodies, mask));
  for (double& x : s.state().u[0].storage()) x = 1.0;
  s.project_initial();
  double forcing_drag = 0, surface_drag = 0, geometric_drag = 0;
  int samples = 0;
  for (int n = 0; n < 160; ++n) {
    s.step(s.next_dt());
    ASSERT_LT(s.max_divergence(), 1e-9) << "step " << n;
    if (n >= 120) {
      forcing_drag += s.last_loads()[0].momentum[0];
      surface_drag += surface_loads(s.grid(), bodies, mask, s.state().u, s.state().p, kCubeFlowNu)[0].force().x();
      geometric_drag +=
          surface_loads(s.grid(), bodies, mask, s.state().u, s.state().p, kCubeFlowNu, SurfaceStress::extrapolated)[0]
              .force()
              .x();
      ++samples;
    }
  }
  forcing_drag /= samples;
  surface_drag /= samples;
  geometric_drag /= samples;
  const double q_s = 0.5 * 0.25;
  const double cd_forcing = forcing_drag / q_s, cd_surface = surface_drag / q_s;
  std::printf(
      "cube at Re 25 (4 cells across, t = %.2f s): Cd forcing %.4f, surface (momentum balance, end of step) %.4f, "
      "surface "
      "(extrapolated) %.4f\n",
      s.state().time, cd_forcing, cd_surface, geometric_drag / q_s);
  EXPECT_GT(cd_forcing, 0.5);
  EXPECT_GT(cd_surface, 0.5);
  // the step's pressure Σ α_k φ_k in the end-of-step balance: within 2 % (the last stage's φ alone
  // is not the step's pressure, docs/les.md)
  EXPECT_NEAR(cd_surface / cd_forcing, 1.0, 0.02);
  // symmetric flow: no side force
  EXPECT_NEAR(s.last_loads()[0].momentum[1] / forcing_drag, 0.0, 1e-6);
}

}  // namespace
}  // namespace fast::flow
