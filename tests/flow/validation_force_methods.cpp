// Validation: the forcing integral (the primary force, forces.csv) against the stair-step surface
// evaluations (surface_loads) on the mean drag, for a sphere at Re = 100 (steady, axisymmetric
// wake) at 8 and 12 cells per diameter and a cube at Re = 25 at 4 and 6 cells across.
// Case: inflow U = 1 m/s, convective outflow, free-slip sides; sphere D = 1 m in a 6 × 3 × 3 m box
// (blockage 8.7 %: C_d is above the unbounded 1.09), cube 0.5 m in a 4 × 2 × 2 m box; drag averaged
// over the last quarter of the run (2 flow-throughs for the sphere, t = 4 s for the cube).
// Evaluations, each from the end-of-step u and p:
//   balance       SurfaceStress::momentum_balance: the fluxes the solver applies (convective,
//                 viscous, pressure) through the stair-step surface; stage by stage it equals the
//                 forcing integral to round-off (unit test); from the end-of-step fields, with the
//                 step's pressure p = Σ α_k φ_k, it must agree within 2 % on the mean drag (the last
//                 stage's φ alone is not the step's pressure: docs/les.md, "Forces");
//   discrete      pressure + tangential wall shear only (no convective, no normal viscous flux);
//   extrapolated  the geometric wall (p extrapolated, shear ν u_t / (w/2)): must approach the
//                 forcing integral as the grid is refined (sphere).
// FAST_FORCE_METHODS_SPHERE_CELLS="16,24" (environment) runs the sphere at other resolutions
// (cells per diameter, coarse first; slow: for docs/validation/les.md, not for the test suite).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/validation_record.hpp"
#include "flow/immersed_forcing.hpp"
#include "flow/solver.hpp"
#include "mesh/primitives.hpp"

namespace fast::flow {
namespace {

Axis uniform(int n, double lo, double hi) {
  Axis a;
  for (int i = 0; i <= n; ++i) a.faces.push_back(lo + (hi - lo) * i / n);
  return a;
}

struct Drag {
  double forcing = 0, balance = 0, discrete = 0, extrapolated = 0;
  double split_pressure = 0, split_convective = 0, split_viscous = 0;  // BalancedDirectForcing, stage fields
  double rel(double v) const { return v / forcing - 1.0; }
};

// n cells per reference length L_ref; box (lx, ly, lz) in units of L_ref
Drag run_case(const ImmersedBody& body_in_unit_box, double l_ref, double frontal_area, int n, double nu, double t_end,
              std::array<double, 3> box) {
  BoundarySet bc;
  bc.faces[0] = {BoundaryType::inflow, {1.0, 0, 0}};
  bc.faces[1] = {BoundaryType::outflow, {}};
  for (int f = 2; f < 6; ++f) bc.faces[static_cast<std::size_t>(f)].type = BoundaryType::free_slip;
  SolverSettings st;
  st.nu = nu;
  const int nx = static_cast<int>(std::lround(box[0] * n)), ny = static_cast<int>(std::lround(box[1] * n)),
            nz = static_cast<int>(std::lround(box[2] * n));
  FlowSolver s(Grid({uniform(nx, 0, box[0] * l_ref), uniform(ny, 0, box[1] * l_ref), uniform(nz, 0, box[2] * l_ref)}),
               bc, st);
  const std::vector<ImmersedBody> bodies{body_in_unit_box};
  const SolidMask mask = build_solid_mask(s.grid(), bodies);
  auto hook = std::make_unique<BalancedDirectForcing>(s.grid(), s.boundaries(), s.settings().nu, bodies, mask);
  const BalancedDirectForcing* split = hook.get();
  s.set_forcing(std::move(hook));
  for (double& x : s.state().u[0].storage()) x = 1.0;
  impose_bodies(s.block(), s.grid(), bodies, mask, s.state().u);
  s.project_initial();
  Drag sum;
  int samples = 0;
  while (s.state().time < t_end) {
    s.step(s.next_dt());
    if (s.state().time > 0.75 * t_end) {
      const auto& u = s.state().u;
      const auto& p = s.state().p;
      sum.forcing += s.last_loads()[0].momentum[0];
      sum.balance += surface_loads(s.grid(), bodies, mask, u, p, nu, SurfaceStress::momentum_balance)[0].force().x();
      sum.discrete += surface_loads(s.grid(), bodies, mask, u, p, nu, SurfaceStress::discrete)[0].force().x();
      sum.extrapolated += surface_loads(s.grid(), bodies, mask, u, p, nu, SurfaceStress::extrapolated)[0].force().x();
      EXPECT_TRUE(split->ready());
      sum.split_pressure += split->breakdown()[0].pressure.x();
      sum.split_convective += split->breakdown()[0].convective.x();
      sum.split_viscous += split->breakdown()[0].viscous.x();
      ++samples;
    }
  }
  EXPECT_LT(s.max_divergence(), 1e-9);
  const double q_s = 0.5 * frontal_area * samples;
  return {sum.forcing / q_s,        sum.balance / q_s,          sum.discrete / q_s,     sum.extrapolated / q_s,
          sum.split_pressure / q_s, sum.split_convective / q_s, sum.split_viscous / q_s};
}

void print(const char* name, int n, const Drag& d) {
  std::printf(
      "%s, %d cells: C_d forcing %.4f | balance %.4f (%+.2f %%) | discrete %.4f (%+.2f %%) | extrapolated %.4f "
      "(%+.2f %%)\n",
      name, n, d.forcing, d.balance, 100 * d.rel(d.balance), d.discrete, 100 * d.rel(d.discrete), d.extrapolated,
      100 * d.rel(d.extrapolated));
  std::printf(
      "    split of the forcing integral (stage fields): pressure %.4f + convective %.4f + viscous %.4f = %.4f "
      "(%+.1e)\n",
      d.split_pressure, d.split_convective, d.split_viscous, d.split_pressure + d.split_convective + d.split_viscous,
      d.rel(d.split_pressure + d.split_convective + d.split_viscous));
}

TEST(ForceMethods, SphereAtRe100) {
  const auto t0 = std::chrono::steady_clock::now();
  BodyPlacement p;
  p.reference_point_body = {1.5, 1.5, 1.5};
  const ImmersedBody sphere = place_body("sphere", mesh::uv_sphere<frame::Body>({1.5, 1.5, 1.5}, 0.5, 24, 48), p);
  const double area = 3.14159265358979323846 / 4;
  int nc = 8, nf = 12;
  if (const char* env = std::getenv("FAST_FORCE_METHODS_SPHERE_CELLS")) std::sscanf(env, "%d,%d", &nc, &nf);
  const Drag c = run_case(sphere, 1.0, area, nc, 0.01, 12.0, {6, 3, 3});
  const Drag f = run_case(sphere, 1.0, area, nf, 0.01, 12.0, {6, 3, 3});
  print("sphere Re 100", nc, c);
  print("sphere Re 100", nf, f);
  std::printf("sphere: %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  for (const Drag& d : {c, f}) {
    // the surface split of the stage fields is the forcing integral (the identity, on the mean)
    EXPECT_NEAR(d.split_pressure + d.split_convective + d.split_viscous, d.forcing, 1e-10 * d.forcing);
    // the end-of-step surface balance (pressure + viscous + convective fluxes of u and p after the
    // step): within 2 %
    EXPECT_NEAR(d.balance / d.forcing, 1.0, 0.02);
    // without the convective and normal viscous fluxes the surface sum is further off
    EXPECT_GT(std::abs(d.rel(d.discrete)), std::abs(d.rel(d.balance)));
    // the geometric stair-step wall: within 12 % (its shear on a staircase does not converge to
    // the shear of the smooth surface)
    EXPECT_NEAR(d.extrapolated / d.forcing, 1.0, 0.12);
    EXPECT_GT(d.forcing, 1.09);  // unbounded 1.09 (Johnson & Patel 1999); more with 8.7 % blockage
    EXPECT_LT(d.forcing, 1.6);
  }
  // the forcing integral changes by < 2 % from 8 to 12 cells/D
  if (nc == 8 && nf == 12) {
    EXPECT_NEAR(f.forcing / c.forcing, 1.0, 0.02);
  }
  validation::record({.section = "les",
                      .case_name = "sphere-re100 force methods",
                      .quantity = "balance / forcing - 1, fine grid",
                      .value = f.rel(f.balance),
                      .reference = 0.0,
                      .tolerance = 0.02,
                      .unit = "",
                      .source = "identity of the discrete momentum balance",
                      .grid = std::to_string(nf) + " cells/D, blockage 8.7 %"});
  validation::record({.section = "les",
                      .case_name = "sphere-re100 force methods",
                      .quantity = "extrapolated / forcing - 1, fine grid",
                      .value = f.rel(f.extrapolated),
                      .reference = 0.0,
                      .tolerance = 0.12,
                      .unit = "",
                      .source = "geometric stair-step wall vs the forcing integral",
                      .grid = std::to_string(nf) + " cells/D"});
  validation::record({.section = "les",
                      .case_name = "sphere-re100 force methods",
                      .quantity = "surface split of the stage fields / forcing - 1",
                      .value = f.rel(f.split_pressure + f.split_convective + f.split_viscous),
                      .reference = 0.0,
                      .tolerance = 1e-10,
                      .unit = "",
                      .source = "discrete momentum identity",
                      .grid = std::to_string(nf) + " cells/D"});
}

TEST(ForceMethods, CubeAtRe25) {
  const auto t0 = std::chrono::steady_clock::now();
  BodyPlacement p;
  p.reference_point_body = {1.25, 1.0, 1.0};
  const ImmersedBody cube = place_body("cube", mesh::box<frame::Body>({1.0, 0.75, 0.75}, {1.5, 1.25, 1.25}), p);
  const Drag c = run_case(cube, 0.5, 0.25, 4, 0.02, 4.0, {8, 4, 4});
  const Drag f = run_case(cube, 0.5, 0.25, 6, 0.02, 4.0, {8, 4, 4});
  print("cube Re 25", 4, c);
  print("cube Re 25", 6, f);
  std::printf("cube: %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  for (const Drag& d : {c, f}) {
    EXPECT_NEAR(d.balance / d.forcing, 1.0, 0.02);
    // without the convective and normal viscous fluxes: further off
    EXPECT_GT(std::abs(d.rel(d.discrete)), std::abs(d.rel(d.balance)));
    // the geometric wall lies half a cell outside the solid faces' no-slip: above
    EXPECT_GT(d.extrapolated, d.forcing);
  }
  // (the cube's sharp edges keep the geometric evaluation from converging at 4–6 cells across:
  //  +27 % and +29 %)
}

}  // namespace
}  // namespace fast::flow
