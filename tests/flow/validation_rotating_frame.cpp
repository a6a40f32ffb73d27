// Validation of the rotating frame (flow/rotating_frame.hpp) against two independent references:
//   1. a sphere spinning about its diameter in fluid at rest, Re_Ω = Ω a² / ν = 0.05, against
//      Stokes' torque T = −8 π μ a³ Ω (Lamb, Hydrodynamics § 334) corrected for the confinement of
//      the box: for a sphere in a concentric spherical shell of radius R at rest the torque is
//      T / (1 − (a/R)³); the cube of half-width L lies between the shells R = L and R = √3 L;
//   2. the same problems solved twice, in the frame turning with the body (body at rest, far field
//      −Ω × r or V∞ − Ω × r, Coriolis) and in the inertial frame (a body whose surface moves at
//      Ω × r, ImmersedBody::spin): the same physics through different terms of the discrete
//      equations; torque and force must agree within 2 %. Cases: the Stokes sphere above, and a
//      sphere spinning about the free-stream direction at Re 50, Ω* = Ω D / (2 V) = 0.5.
// FAST_ROTATING_CELLS="8,16" (environment): cells per diameter of the Stokes sphere (for
// docs/validation/rates.md; slow beyond 12).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "core/validation_record.hpp"
#include "flow/immersed_forcing.hpp"
#include "flow/sharp_forcing.hpp"
#include "flow/solver.hpp"
#include "mesh/primitives.hpp"

namespace fast::flow {
namespace {

constexpr double pi = 3.14159265358979323846;

Axis uniform(int n, double lo, double hi) {
  Axis a;
  for (int i = 0; i <= n; ++i) a.faces.push_back(lo + (hi - lo) * i / n);
  return a;
}

struct Loads {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();  // per unit density
  double seconds = 0;
};

// A sphere of radius a at the origin of the box; spin Ω about it, either as the frame's rotation
// (turning = true) or as the body's surface velocity. v_inf along +x (0: fluid at rest, every face
// Dirichlet). Loads averaged over the last quarter of [0, t_end].
Loads spinning_sphere(bool turning, double a, const Eigen::Vector3d& omega, double v_inf, double nu, int cells_per_d,
                      std::array<double, 6> box, double t_end, bool sharp = false) {
  const auto t0 = std::chrono::steady_clock::now();
  BoundarySet bc;
  for (auto& f : bc.faces) f = {BoundaryType::inflow, {v_inf, 0, 0}};
  if (v_inf > 0) bc.faces[1] = {BoundaryType::outflow, {}};
  if (turning) bc.frame.rotation = {omega.x(), omega.y(), omega.z()};
  SolverSettings st;
  st.nu = nu;
  const double h = 2 * a / cells_per_d;
  auto axis = [&](int d) {
    return uniform(static_cast<int>(std::lround((box[2 * d + 1] - box[2 * d]) / h)), box[2 * d], box[2 * d + 1]);
  };
  FlowSolver s(Grid({axis(0), axis(1), axis(2)}), bc, st);
  std::vector<ImmersedBody> bodies{
      place_body("sphere", mesh::uv_sphere<frame::Body>(Eigen::Vector3d::Zero(), a, 32, 64), BodyPlacement{})};
  if (!turning) bodies[0].spin = omega;
  const SolidMask mask = sharp ? build_sharp_mask(s.grid(), bodies) : build_solid_mask(s.grid(), bodies);
  if (sharp) {
    auto forcing = std::make_unique<SharpForcing>(s.grid(), bodies, mask);
    forcing->set_frame(s.grid(), bc.frame, bc.free_stream());
    if (turning) s.set_frame_exempt_faces({mask.n, forcing->forced_points()});
    s.set_forcing(std::move(forcing));
  } else {
    auto forcing = std::make_unique<DirectForcing>(s.grid(), bodies, mask);
    forcing->set_frame(s.grid(), bc.frame, bc.free_stream());
    s.set_forcing(std::move(forcing));
    if (turning) s.set_frame_exempt_faces({mask.n, mask.face_body});
  }
  // the fluid at rest in the inertial frame (plus the free stream), seen from the frame used
  const Grid& g = s.grid();
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < g.n(2); ++k)
      for (int j = 0; j < g.n(1); ++j)
        for (int i = 0; i < g.n(0); ++i) {
          const int idx[3] = {i, j, k};
          Vec3d x{};
          for (int e = 0; e < 3; ++e) x[e] = e == d ? g.axes[e].faces[idx[e] + 1] : g.axes[e].centre(idx[e]);
          s.state().u[d](i, j, k) = bc.far_field(x)[d];
        }
  impose_bodies(s.block(), g, bodies, mask, s.state().u);
  s.project_initial();
  Loads out;
  int samples = 0;
  while (s.state().time < t_end) {
    s.step(s.next_dt());
    if (s.state().time > 0.75 * t_end) {
      const auto& l = s.last_loads()[0];
      for (int c = 0; c < 3; ++c) {
        out.force[c] += l.momentum[static_cast<std::size_t>(c)];
        out.moment[c] += l.angular_momentum[static_cast<std::size_t>(c)];
      }
      ++samples;
    }
  }
  EXPECT_LT(s.max_divergence(), 1e-8);
  out.force /= samples;
  out.moment /= samples;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void record(const std::string& case_name, const std::string& quantity, double value, double reference, double tolerance,
            const std::string& source, const std::string& grid) {
  validation::record({.section = "rates",
                      .case_name = case_name,
                      .quantity = quantity,
                      .value = value,
                      .reference = reference,
                      .tolerance = tolerance,
                      .unit = "",
                      .source = source,
                      .grid = grid,
                      .passed = std::abs(value - reference) <= tolerance});
}

std::vector<int> cells_from_env(const char* name, std::vector<int> def) {
  const char* env = std::getenv(name);
  if (!env) return def;
  std::vector<int> out;
  std::stringstream ss(env);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

TEST(RotatingFrameValidation, StokesTorqueOfASpinningSphere) {
  const double a = 0.5, nu = 1.0, om = 0.2, half = 2.0;  // Re_Ω = 0.05, box half-width 4 a
  const Eigen::Vector3d omega(0, 0, om);
  const double stokes = -8 * pi * nu * a * a * a * om;  // torque per unit density, m^5/s^2
  const double r3 = std::pow(a / half, 3), r3_far = std::pow(a / (std::sqrt(3.0) * half), 3);
  const double confined_lo = stokes / (1 - r3_far), confined_hi = stokes / (1 - r3);
  std::printf("Stokes torque %.5f; confined between %.5f (R = sqrt 3 L) and %.5f (R = L)\n", stokes, confined_lo,
              confined_hi);
  const std::array<double, 6> box{-half, half, -half, half, -half, half};
  for (int n : cells_from_env("FAST_ROTATING_CELLS", {8})) {
    const Loads rot = spinning_sphere(true, a, omega, 0.0, nu, n, box, 4.0);
    const Loads ine = spinning_sphere(false, a, omega, 0.0, nu, n, box, 4.0);
    const double confined = 0.5 * (confined_lo + confined_hi);
    std::printf(
        "%d cells/D: torque rotating frame %.5f (%.1f s), inertial %.5f (%.1f s); / confined Stokes %.4f, %.4f; "
        "frames differ by %.2e\n",
        n, rot.moment.z(), rot.seconds, ine.moment.z(), ine.seconds, rot.moment.z() / confined,
        ine.moment.z() / confined, rot.moment.z() / ine.moment.z() - 1);
    const std::string grid = std::to_string(n) + " cells/D, box 8 a";
    record("stokes-sphere", "T / T_Stokes,confined (rotating frame)", rot.moment.z() / confined, 1.0, 0.12,
           "Lamb (1932) § 334, shell correction", grid);
    record("stokes-sphere", "T_rotating / T_inertial", rot.moment.z() / ine.moment.z(), 1.0, 0.02,
           "the same problem in the inertial frame", grid);
    EXPECT_NEAR(rot.moment.z() / ine.moment.z(), 1.0, 0.02);
    // stair-step sphere at 8 cells/D: its torque within 12 % of the confined Stokes value
    EXPECT_NEAR(rot.moment.z() / confined, 1.0, 0.12);
    for (int c = 0; c < 3; ++c) EXPECT_LT(std::abs(rot.force[c]), 1e-3 * std::abs(stokes) / a) << c;
  }
}

// The same Stokes problem with the sharp-interface method (flow/sharp_forcing.hpp): issue 17 asks
// for the torque within 3 % of Stokes' (confinement included). The turning frame at 8 and 12
// cells/D (the stair-step sphere is 5 % off at 8 and does not converge regularly): the torque at 12
// within 3 %, the observed order of its error ≥ 1.5, and the inertial run (surface velocity Ω × r)
// equal to the rotating-frame one at 8 cells/D within 2 %.
TEST(RotatingFrameValidation, StokesTorqueOfASpinningSphereSharpInterface) {
  const double a = 0.5, nu = 1.0, om = 0.2, half = 2.0;
  const Eigen::Vector3d omega(0, 0, om);
  const double stokes = -8 * pi * nu * a * a * a * om;
  const double r3 = std::pow(a / half, 3), r3_far = std::pow(a / (std::sqrt(3.0) * half), 3);
  const double confined = 0.5 * (stokes / (1 - r3_far) + stokes / (1 - r3));
  const std::array<double, 6> box{-half, half, -half, half, -half, half};
  const Loads coarse = spinning_sphere(true, a, omega, 0.0, nu, 8, box, 4.0, true);
  const Loads inertial = spinning_sphere(false, a, omega, 0.0, nu, 8, box, 4.0, true);
  const Loads fine = spinning_sphere(true, a, omega, 0.0, nu, 12, box, 4.0, true);
  const double e8 = coarse.moment.z() / confined - 1, e12 = fine.moment.z() / confined - 1;
  const double order = std::log(std::abs(e8 / e12)) / std::log(1.5);
  std::printf("sharp: T / T_confined - 1 = %.4f (8 cells/D), %.4f (12), order %.2f; inertial / rotating %.6f\n", e8,
              e12, order, inertial.moment.z() / coarse.moment.z());
  record("stokes-sphere-sharp", "T / T_Stokes,confined (rotating frame)", 1 + e12, 1.0, 0.03,
         "Lamb (1932) § 334, shell correction", "12 cells/D, box 8 a, sharp interface");
  record("stokes-sphere-sharp", "T_rotating / T_inertial", coarse.moment.z() / inertial.moment.z(), 1.0, 0.02,
         "the same problem in the inertial frame", "8 cells/D, sharp interface");
  EXPECT_NEAR(e12, 0.0, 0.03);
  EXPECT_GE(order, 1.5) << "errors " << e8 << ", " << e12;
  EXPECT_NEAR(coarse.moment.z() / inertial.moment.z(), 1.0, 0.02);
}

// The torque about the stream differs between the frames by 5 % at 8 cells/D and 2.5 % at 12 in a
// larger box (the truncation errors of different terms: convection of the far field's swirl in
// the turning frame, of the surface's motion in the inertial one; docs/validation/rates.md): the
// test compares each frame's Richardson estimate (second order) from 8 and 12 cells/D, and C_d per grid.
TEST(RotatingFrameValidation, SphereSpinningAboutTheStreamSameInBothFrames) {
  const double a = 0.5, v = 1.0, nu = 0.02;                  // Re = V D / ν = 50
  const Eigen::Vector3d omega(0.5 * 2 * v / (2 * a), 0, 0);  // Ω* = Ω D / (2 V) = 0.5
  const std::array<double, 6> box{-1.5, 4.0, -1.5, 1.5, -1.5, 1.5};
  const double q_s = 0.5 * v * v * pi * a * a;
  const std::vector<int> cells = cells_from_env("FAST_ROTATING_SPIN_CELLS", {8, 12});
  std::vector<double> m_rot, m_ine, h;
  for (int n : cells) {
    const Loads rot = spinning_sphere(true, a, omega, v, nu, n, box, 8.0);
    const Loads ine = spinning_sphere(false, a, omega, v, nu, n, box, 8.0);
    std::printf(
        "Re 50, Ω* 0.5, %d cells/D: C_d %.4f / %.4f, C_Mx (D) %.5f / %.5f (rotating / inertial; %.1f s, %.1f s)\n", n,
        rot.force.x() / q_s, ine.force.x() / q_s, rot.moment.x() / (q_s * 2 * a), ine.moment.x() / (q_s * 2 * a),
        rot.seconds, ine.seconds);
    record("sphere-spin-re50", "C_d rotating / inertial", rot.force.x() / ine.force.x(), 1.0, 0.02,
           "the same problem in the inertial frame", std::to_string(n) + " cells/D");
    EXPECT_NEAR(rot.force.x() / ine.force.x(), 1.0, 0.02) << n;
    EXPECT_LT(ine.moment.x(), 0.0);  // the fluid brakes the spin
    m_rot.push_back(rot.moment.x());
    m_ine.push_back(ine.moment.x());
    h.push_back(1.0 / n);
  }
  if (cells.size() < 2) return;
  const std::size_t f = cells.size() - 1, c = f - 1;
  const double r = h[c] / h[f], k = r * r - 1;
  const double ext_rot = m_rot[f] + (m_rot[f] - m_rot[c]) / k, ext_ine = m_ine[f] + (m_ine[f] - m_ine[c]) / k;
  std::printf("torque about the stream, Richardson (2nd order) from %d and %d cells/D: rotating %.5f, inertial %.5f\n",
              cells[c], cells[f], ext_rot / (q_s * 2 * a), ext_ine / (q_s * 2 * a));
  const std::string grids = std::to_string(cells[c]) + " and " + std::to_string(cells[f]) + " cells/D, Richardson";
  record("sphere-spin-re50", "M_x rotating / inertial", ext_rot / ext_ine, 1.0, 0.02,
         "the same problem in the inertial frame", grids);
  EXPECT_NEAR(ext_rot / ext_ine, 1.0, 0.02);
}

}  // namespace fast::flow
