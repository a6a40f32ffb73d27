// The flow solver on 1-4 MPI ranks (x-pencils) against the same solver on the whole grid in the
// same process (SolverSettings::single_rank): after 20 adaptive steps every velocity face and
// pressure cell agrees to round-off, and so do Δt, the kinetic energy and the divergence. Cases:
// the 3-D Taylor–Green vortex (periodic), a lid-driven cavity (walls, periodic span), and a grid
// stretched in all three directions with inflow, convective outflow, free-slip and wall faces;
// immersed bodies and the subgrid models on blocks.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "core/error.hpp"
#include "flow/case.hpp"
#include "flow/immersed_forcing.hpp"
#include "flow/sgs_models.hpp"
#include "flow/sharp_forcing.hpp"
#include "flow/solver.hpp"
#include "mesh/primitives.hpp"
#include "stretched_axis.hpp"

using namespace fast::flow;
using fast::flow::test::stretched_axis;

namespace {

Axis uniform(int n, double length, bool periodic) {
  Axis a;
  for (int i = 0; i <= n; ++i) a.faces.push_back(length * i / n);
  a.periodic = periodic;
  return a;
}

// Initial velocity component c at a point (m/s).
using Initial = std::function<double(int c, double x, double y, double z)>;

void set_initial(FlowSolver& s, const Initial& f) {
  const Block& b = s.block();
  const Grid& g = s.grid();
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < b.n(2); ++k)
      for (int j = 0; j < b.n(1); ++j)
        for (int i = 0; i < b.n(0); ++i) {
          const int gi[3] = {b.offset[0] + i, b.offset[1] + j, b.offset[2] + k};
          double x[3];
          for (int d = 0; d < 3; ++d) x[d] = d == c ? g.axes[d].faces[gi[d] + 1] : g.axes[d].centre(gi[d]);
          s.state().u[c](i, j, k) = f(c, x[0], x[1], x[2]);
        }
  s.project_initial();
}

// Largest difference between this rank's cells and the same global cells of the reference,
// relative to the reference's largest magnitude, over all ranks.
double mismatch(const FlowSolver& s, const FlowSolver& ref) {
  const Block& b = s.block();
  double diff = 0, scale = 0;
  const auto compare = [&](const Field& mine, const Field& whole) {
    for (int k = 0; k < b.n(2); ++k)
      for (int j = 0; j < b.n(1); ++j)
        for (int i = 0; i < b.n(0); ++i) {
          const double r = whole(b.offset[0] + i, b.offset[1] + j, b.offset[2] + k);
          scale = std::max(scale, std::abs(r));
          diff = std::max(diff, std::abs(mine(i, j, k) - r));
        }
  };
  for (int c = 0; c < 3; ++c) compare(s.state().u[c], ref.state().u[c]);
  const double du = b.reducer.max(diff) / b.reducer.max(scale);
  diff = scale = 0;
  compare(s.state().p, ref.state().p);
  return std::max(du, b.reducer.max(diff) / std::max(b.reducer.max(scale), 1e-300));
}

void run_and_compare(const std::string& name, const Grid& g, const BoundarySet& bc, double nu, const Initial& init) {
  SolverSettings st;
  st.nu = nu;
  SolverSettings whole = st;
  whole.single_rank = true;
  FlowSolver s(g, bc, st), ref(g, bc, whole);
  set_initial(s, init);
  set_initial(ref, init);
  for (int n = 0; n < 20; ++n) {
    const double dt = s.next_dt();
    EXPECT_NEAR(dt, ref.next_dt(), 1e-12 * dt) << name << " step " << n;
    s.step(dt);
    ref.step(dt);
  }
  EXPECT_LT(mismatch(s, ref), 1e-12) << name << " on " << s.block().reducer.ranks() << " ranks";
  EXPECT_NEAR(s.kinetic_energy(), ref.kinetic_energy(), 1e-13 * ref.kinetic_energy()) << name;
  EXPECT_LT(s.max_divergence(), 1e-10) << name;
  EXPECT_NEAR(s.max_speed(), ref.max_speed(), 1e-12 * ref.max_speed()) << name;
}

// A sphere of radius 0.4 m centred at (1, 1, 1) m, the body that spans every rank's block.
std::vector<ImmersedBody> ball() {
  fast::flow::BodyPlacement at;
  at.transform.translation = fast::Vec3<fast::frame::Cfd>(Eigen::Vector3d(1.0, 1.0, 1.0));
  return {place_body("ball", fast::mesh::uv_sphere<fast::frame::Body>(Eigen::Vector3d::Zero(), 0.4, 16, 32), at)};
}

}  // namespace

TEST(MpiSolver, TaylorGreenMatchesTheWholeGrid) {
  const double L = 2 * M_PI;
  BoundarySet bc;  // all periodic
  run_and_compare("taylor-green", Grid({uniform(12, L, true), uniform(10, L, true), uniform(8, L, true)}), bc, 0.01,
                  [](int c, double x, double y, double z) {
                    if (c == 0) return std::sin(x) * std::cos(y) * std::cos(z);
                    if (c == 1) return -std::cos(x) * std::sin(y) * std::cos(z);
                    return 0.0;
                  });
}

TEST(MpiSolver, LidDrivenCavityMatchesTheWholeGrid) {
  BoundarySet bc;
  for (int f = 0; f < 4; ++f) bc.faces[f].type = BoundaryType::wall;
  bc.faces[3].velocity = {1.0, 0, 0};  // the lid
  run_and_compare("cavity", Grid({uniform(10, 1, false), uniform(12, 1, false), uniform(6, 0.5, true)}), bc, 0.01,
                  [](int, double, double, double) { return 0.0; });
}

TEST(MpiSolver, StretchedInflowOutflowMatchesTheWholeGrid) {
  BoundarySet bc;
  bc.faces[0] = {BoundaryType::inflow, {1.0, 0.1, -0.05}};
  bc.faces[1] = {BoundaryType::outflow, {}};
  bc.faces[2] = {BoundaryType::free_slip, {}};
  bc.faces[3] = {BoundaryType::wall, {}};
  bc.faces[4] = {BoundaryType::wall, {}};
  bc.faces[5] = {BoundaryType::free_slip, {}};
  const Grid g({stretched_axis(12, 0.0, 1.06), stretched_axis(10, -0.5, 1.1), stretched_axis(9, 0.0, 0.95)});
  run_and_compare("stretched", g, bc, 0.005, [](int c, double x, double y, double z) {
    return c == 0 ? 1.0 + 0.1 * std::sin(3 * y) * std::cos(2 * z) : 0.05 * std::sin(2 * x + c);
  });
}

// A rotating frame on a stretched grid: Coriolis term, far field V∞ − Ω × r on the inflow faces and
// the true pressure p' + ψ, all from the block's own metrics.
TEST(MpiSolver, RotatingFrameMatchesTheWholeGrid) {
  BoundarySet bc;
  for (auto& f : bc.faces) f = {BoundaryType::inflow, {1.0, 0.1, 0.0}};
  bc.faces[1] = {BoundaryType::outflow, {}};
  bc.frame.rotation = {0.1, 0.3, -0.2};
  bc.frame.center = {0.5, 0.2, 0.4};
  const Grid g({stretched_axis(12, 0.0, 1.06), stretched_axis(10, -0.5, 1.1), stretched_axis(9, 0.0, 0.95)});
  run_and_compare("rotating", g, bc, 0.005, [](int c, double x, double y, double z) {
    return c == 0 ? 1.0 + 0.1 * std::sin(3 * y) * std::cos(2 * z) : 0.05 * std::sin(2 * x + c);
  });
}

// Immersed bodies on blocks, stair-step and sharp: a sphere that spans every rank's block, held by
// direct forcing with each rank's share of the solid (and interface and ghost) points, in a through-flow and then in a
// turning frame (the Coriolis term taken back on the rank's own solid faces). The fields and the reduced loads are the
// whole grid's.
TEST(MpiSolver, ImmersedBodySpanningRanksMatchesTheWholeGrid) {
  for (const bool sharp : {false, true})
    for (const bool turning : {false, true}) {
      SCOPED_TRACE(turning ? "rotating frame" : "inertial");
      SCOPED_TRACE(sharp ? "sharp interface" : "stair-step");
      BoundarySet bc;
      for (auto& f : bc.faces) f = {BoundaryType::inflow, {1.0, 0.0, 0.0}};
      bc.faces[1] = {BoundaryType::outflow, {}};
      if (turning) {
        bc.frame.rotation = {0.0, 0.2, 0.1};
        bc.frame.center = {1.0, 1.0, 1.0};
      }
      const Grid g({uniform(24, 3.0, false), uniform(16, 2.0, false), uniform(16, 2.0, false)});
      SolverSettings st;
      st.nu = 0.02;
      SolverSettings whole = st;
      whole.single_rank = true;
      FlowSolver s(g, bc, st), ref(g, bc, whole);
      const std::vector<ImmersedBody> bodies = ball();
      const SolidMask mask = sharp ? build_sharp_mask(g, bodies) : build_solid_mask(g, bodies);
      for (FlowSolver* x : {&s, &ref}) {
        if (sharp) {
          auto forcing = std::make_unique<SharpForcing>(g, bodies, mask, &x->block());
          forcing->set_frame(g, bc.frame, bc.free_stream());
          if (turning) x->set_frame_exempt_faces({mask.n, forcing->forced_points()});
          x->set_forcing(std::move(forcing));
        } else {
          auto forcing = std::make_unique<DirectForcing>(g, bodies, mask, &x->block());
          forcing->set_frame(g, bc.frame, bc.free_stream());
          x->set_forcing(std::move(forcing));
          if (turning) x->set_frame_exempt_faces({mask.n, mask.face_body});
        }
        set_initial(*x, [&](int c, double px, double py, double pz) { return bc.far_field({px, py, pz})[c]; });
        impose_bodies(x->block(), g, bodies, mask, x->state().u);
        x->apply_boundaries();  // the neighbours' halos of the imposed faces
      }
      for (int n = 0; n < 12; ++n) {
        const double dt = ref.next_dt();
        s.step(dt);
        ref.step(dt);
      }
      EXPECT_LT(mismatch(s, ref), 1e-12) << s.block().reducer.ranks() << " ranks";
      for (int c = 0; c < 3; ++c) {
        const double f = ref.last_loads()[0].momentum[static_cast<std::size_t>(c)];
        const double m = ref.last_loads()[0].angular_momentum[static_cast<std::size_t>(c)];
        EXPECT_NEAR(s.last_loads()[0].momentum[static_cast<std::size_t>(c)], f, 1e-11 * (1 + std::abs(f))) << c;
        EXPECT_NEAR(s.last_loads()[0].angular_momentum[static_cast<std::size_t>(c)], m, 1e-11 * (1 + std::abs(m))) << c;
      }
      EXPECT_GT(ref.last_loads()[0].momentum[0], 0.01);  // the drag is there
      if (sharp) {  // the surface integration, each rank's share of the probes reduced
        const auto mine = triangle_surface_loads(s.block(), g, bodies, s.state().u, s.state().p, st.nu);
        const auto all = triangle_surface_loads(ref.block(), g, bodies, ref.state().u, ref.state().p, st.nu);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(mine[0].force()[c], all[0].force()[c], 1e-11 * (1 + std::abs(all[0].force()[c]))) << c;
          EXPECT_NEAR(mine[0].moment[c], all[0].moment[c], 1e-11 * (1 + std::abs(all[0].moment[c]))) << c;
        }
      }
    }
}

// The case's initial condition with random noise: every rank draws the global sequence and keeps
// its cells, so the projected field is the whole grid's whatever the decomposition.
TEST(MpiSolver, NoisyInitialConditionIsTheWholeGrids) {
  const double L = 2 * M_PI;
  const Grid g({uniform(12, L, true), uniform(10, L, true), uniform(8, L, true)});
  BoundarySet bc;
  SolverSettings whole;
  whole.single_rank = true;
  FlowSolver s(g, bc, SolverSettings{}), ref(g, bc, whole);
  InitialCondition ic;
  ic.kind = InitialCondition::Kind::taylor_green;
  ic.noise = 0.2;
  apply_initial_condition(ic, s);
  apply_initial_condition(ic, ref);
  EXPECT_LT(mismatch(s, ref), 1e-12);
}

// The bytes a rank sends in one step against the written model (docs/performance.md, "The solver
// on MPI"): per Runge–Kutta stage two halo exchanges of the velocity (after the update, after the
// correction; a third after the forcing only with a body or an outflow face, neither here), plus
// p once per step: 19 field exchanges, each sending, along every split direction and to each
// existing neighbour, one ghost plane spanning the other two directions with their ghosts,
// (n_a + 2)(n_b + 2) doubles; and per stage φ's first plane to the low neighbour, n_a n_b doubles.
TEST(MpiSolver, BytesPerStepMatchTheTrafficModel) {
  BoundarySet bc;
  for (int f = 2; f < 4; ++f) bc.faces[f].type = BoundaryType::wall;  // y bounded: its ends send nothing
  const Grid g({uniform(12, 1, true), uniform(10, 1, false), uniform(8, 1, true)});
  FlowSolver s(g, bc, SolverSettings{});
  set_initial(s, [](int c, double x, double y, double) { return c == 0 ? std::sin(6 * y) : 0.1 * std::cos(6 * x); });
  const Block& b = s.block();
  const double halo_before = static_cast<double>(b.reducer.halo_bytes_sent());
  s.step(s.next_dt());
  const double halo = static_cast<double>(b.reducer.halo_bytes_sent()) - halo_before;
  double per_field = 0, phi_plane = 0;
  for (int d = 1; d < 3; ++d) {
    if (b.ranks[d] == 1) continue;
    const int other = d == 1 ? 2 : 1;
    const double plane = (b.n(0) + 2.0) * (b.n(other) + 2.0);
    per_field += ((b.neighbour[d][0] >= 0) + (b.neighbour[d][1] >= 0)) * plane * sizeof(double);
    phi_plane += (b.neighbour[d][0] >= 0) * b.n(0) * b.n(other) * sizeof(double);
  }
  EXPECT_EQ(halo, 19 * per_field + 3 * phi_plane) << "rank " << b.reducer.rank();
}

// The subgrid models on blocks: a channel between walls (periodic x and z, stretched across) with
// the fixed and the dynamic Vreman model, and the sphere spanning every block with both (ν_t = 0
// in its solid cells, which the dynamic procedure leaves out of its global average). ν_t of every cell and the dynamic
// coefficient are the whole grid's.
TEST(MpiSolver, SubgridModelsMatchTheWholeGrid) {
  struct Run {
    std::string name;
    bool dynamic, body;
  };
  for (const Run& run : {Run{"vreman channel", false, false}, Run{"dynamic channel", true, false},
                         Run{"vreman sphere", false, true}, Run{"dynamic sphere", true, true}}) {
    SCOPED_TRACE(run.name);
    BoundarySet bc;
    Grid g({uniform(12, 4.0, true), stretched_axis(10, 0.0, 1.1), uniform(8, 2.0, true)});
    if (run.body) {
      for (auto& f : bc.faces) f = {BoundaryType::inflow, {1.0, 0.0, 0.0}};
      bc.faces[1] = {BoundaryType::outflow, {}};
      g = Grid({uniform(24, 3.0, false), uniform(16, 2.0, false), uniform(16, 2.0, false)});
    } else {
      bc.faces[2].type = bc.faces[3].type = BoundaryType::wall;
      for (int f : {0, 1, 4, 5}) bc.faces[f].type = BoundaryType::periodic;
    }
    SolverSettings st;
    st.nu = 0.002;
    st.body_force = {run.body ? 0.0 : 0.05, 0.0, 0.0};
    SolverSettings whole = st;
    whole.single_rank = true;
    FlowSolver s(g, bc, st), ref(g, bc, whole);
    const std::vector<ImmersedBody> bodies = ball();
    const SolidMask mask = run.body ? build_solid_mask(g, bodies) : SolidMask{};
    std::vector<const VremanModel*> models;
    for (FlowSolver* x : {&s, &ref}) {
      auto model = std::make_unique<VremanModel>(VremanSettings{.dynamic = run.dynamic});
      model->set_viscosity(st.nu);
      const Block& b = x->block();
      if (run.body) {
        model->set_solid_cells(mask.solid_cells_mask(b.offset, b.local));
        x->set_forcing(std::make_unique<DirectForcing>(g, bodies, mask, &b));
      }
      models.push_back(model.get());
      x->set_eddy_viscosity(std::move(model));
      // a sheared start with a perturbation that is not a linear field (its gradient varies)
      set_initial(*x, [&](int c, double px, double py, double pz) {
        if (run.body)
          return bc.far_field({px, py, pz})[c] +
                 0.3 * std::sin(4.1 * px + c) * std::sin(3.7 * py) * std::cos(4.3 * pz - c);
        const double shear = c == 0 ? py * (2 - py) : 0.0;
        return shear + 0.2 * std::sin(1.7 * px + c) * std::sin(2.3 * py) * std::cos(3.1 * pz - c);
      });
      if (run.body) {
        impose_bodies(b, g, bodies, mask, x->state().u);
        x->apply_boundaries();
      }
    }
    // Round-off, for the dynamic procedure around the sphere, is 1e-10: there the denominator
    // ⟨(Π^g S̄:S̄)~ − Π^t S̃:S̃⟩ changes by 1.5e-10 (relative) when u changes by 1e-15 on one rank
    // (Π = sqrt(B_β / α:α) at cells where B_β is a difference of nearly equal products), and the
    // pencil and the one-rank pressure solvers differ by that much.
    const double tol = run.name == "dynamic sphere" ? 1e-9 : 1e-12;
    for (int n = 0; n < 20; ++n) {
      const double dt = ref.next_dt();
      EXPECT_NEAR(s.next_dt(), dt, tol * dt) << "step " << n;
      s.step(dt);
      ref.step(dt);
    }
    EXPECT_LT(mismatch(s, ref), tol) << s.block().reducer.ranks() << " ranks";
    const Block& b = s.block();
    double diff = 0, scale = 0;
    for (int k = 0; k < b.n(2); ++k)
      for (int j = 0; j < b.n(1); ++j)
        for (int i = 0; i < b.n(0); ++i) {
          const double r = (*ref.eddy_viscosity())(b.offset[0] + i, b.offset[1] + j, b.offset[2] + k);
          scale = std::max(scale, r);
          diff = std::max(diff, std::abs((*s.eddy_viscosity())(i, j, k) - r));
        }
    EXPECT_LE(b.reducer.max(diff), tol * b.reducer.max(scale));
    EXPECT_NEAR(models[0]->coefficient(), models[1]->coefficient(), tol * models[1]->coefficient());
    if (run.dynamic) {  // the unclipped value too (around the sphere it comes out negative: C = 0)
      const double raw = models[1]->last_dynamic().raw;
      EXPECT_NEAR(models[0]->last_dynamic().raw, raw, tol * std::abs(raw));
      EXPECT_NE(raw, 0.0);
    }
    if (run.name != "dynamic sphere") {
      EXPECT_GT(b.reducer.max(scale), 0.0);  // the model is at work
    }
  }
}
