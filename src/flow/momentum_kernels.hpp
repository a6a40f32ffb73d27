#pragma once
// Point kernels of the momentum right-hand side on the staggered (MAC) grid: pure functions of
// plain arrays, strides and local metrics; they never allocate and read no global state, so the
// same kernel runs in the OpenMP drivers (momentum.cpp) and, later, on a GPU.
//
// Notation for the velocity component a (u_a) on its control volume around the face between
// cells i and i+1 along a (b and c are the two other directions, cyclic: b = a+1, c = a+2):
//   o               offset of the point in every field (all fields share one layout)
//   sa, sb, sc      strides along a, b, c
//   ub, uc          the other two velocity components (same layout)
//
// Convection, energy-conserving divergence form (the finite-volume form of the symmetry-
// preserving discretisation of Verstappen & Veldman, J. Comput. Phys. 187 (2003) 343-368): every
// face of the u_a control volume carries a mass flux consistent with the discrete continuity of
// the two cells it overlaps, and the transported velocity is the plain mean of the two neighbours,
// so the discrete convective operator is skew-symmetric and conserves kinetic energy exactly
// (in space) for a discretely divergence-free field without boundaries.
//   dir a: fluxes at the cell centres,      U = (u_a[i] + u_a[i+1]) / 2, transported the same;
//   dir b: fluxes at the edges (i+1/2, j+1/2), U_b = (w_i u_b[i] + w_{i+1} u_b[i+1]) / (2 h_{i+1/2}),
//          transported (u_a[j] + u_a[j+1]) / 2.
// Diffusion: div(2 nu S) per component; for constant nu it is nu * Laplacian (equal on a discretely
// divergence-free field because the MAC difference operators commute).

#include <cstddef>

namespace fast::flow::kernels {

// Metrics of one u_a control volume (all in m or 1/m).
struct MomentumMetrics {
  double wa0, wa1;         // widths of the two cells the control volume overlaps (i, i+1)
  double iwa0, iwa1;       // their inverses
  double iha;              // 1 / distance between their centres (the control volume's length)
  double iwb, ihb0, ihb1;  // 1 / width of cell j along b; 1 / centre distances j-1..j, j..j+1
  double iwc, ihc0, ihc1;  // the same along c
};

// Convective term -div(u u_a) of u_a at offset o (m/s^2).
inline double convection(const double* __restrict ua, const double* __restrict ub, const double* __restrict uc,
                         std::ptrdiff_t o, std::ptrdiff_t sa, std::ptrdiff_t sb, std::ptrdiff_t sc,
                         const MomentumMetrics& m) noexcept {
  const double a = ua[o];
  // along a: at the centres of cells i+1 and i
  const double u1 = 0.5 * (a + ua[o + sa]);
  const double u0 = 0.5 * (ua[o - sa] + a);
  const double fa = (u1 * u1 - u0 * u0) * m.iha;
  // along b: at the edges j+1/2 and j-1/2
  const double wb = 0.5 * m.iha;
  const double vb1 = wb * (m.wa0 * ub[o] + m.wa1 * ub[o + sa]);
  const double vb0 = wb * (m.wa0 * ub[o - sb] + m.wa1 * ub[o + sa - sb]);
  const double fb = (vb1 * (a + ua[o + sb]) - vb0 * (ua[o - sb] + a)) * 0.5 * m.iwb;
  // along c
  const double vc1 = wb * (m.wa0 * uc[o] + m.wa1 * uc[o + sa]);
  const double vc0 = wb * (m.wa0 * uc[o - sc] + m.wa1 * uc[o + sa - sc]);
  const double fc = (vc1 * (a + ua[o + sc]) - vc0 * (ua[o - sc] + a)) * 0.5 * m.iwc;
  return -(fa + fb + fc);
}

// Coriolis term −2 (Ω × ū)_a = cb ū_b + cc ū_c at the a-face (m/s^2; cb = 2 Ω_c, cc = −2 Ω_b):
// ū_b, ū_c the four neighbouring faces of each, weighted as the convection interpolates them (each
// cell's two faces by its width along a), which makes the term do no work, Σ V u·C = 0, on any
// stretched grid, and exact for a linear field on a uniform one.
inline double coriolis(const double* __restrict ub, const double* __restrict uc, std::ptrdiff_t o, std::ptrdiff_t sa,
                       std::ptrdiff_t sb, std::ptrdiff_t sc, const MomentumMetrics& m, double cb, double cc) noexcept {
  const double w0 = 0.25 * m.iha * m.wa0, w1 = 0.25 * m.iha * m.wa1;
  const double vb = w0 * (ub[o] + ub[o - sb]) + w1 * (ub[o + sa] + ub[o + sa - sb]);
  const double vc = w0 * (uc[o] + uc[o - sc]) + w1 * (uc[o + sa] + uc[o + sa - sc]);
  return cb * vb + cc * vc;
}

// Diffusive term nu * Laplacian(u_a) for a constant kinematic viscosity nu (m^2/s) (m/s^2).
inline double diffusion_constant(const double* __restrict ua, std::ptrdiff_t o, std::ptrdiff_t sa, std::ptrdiff_t sb,
                                 std::ptrdiff_t sc, const MomentumMetrics& m, double nu) noexcept {
  const double a = ua[o];
  const double da = ((ua[o + sa] - a) * m.iwa1 - (a - ua[o - sa]) * m.iwa0) * m.iha;
  const double db = ((ua[o + sb] - a) * m.ihb1 - (a - ua[o - sb]) * m.ihb0) * m.iwb;
  const double dc = ((ua[o + sc] - a) * m.ihc1 - (a - ua[o - sc]) * m.ihc0) * m.iwc;
  return nu * (da + db + dc);
}

// Diffusive term div(2 nu S)_a with a cell-centred viscosity field nu (m^2/s) of the same layout
// (its ghosts valid); nu at cell edges is the mean of the four cells around the edge (m/s^2).
inline double diffusion_variable(const double* __restrict ua, const double* __restrict ub, const double* __restrict uc,
                                 const double* __restrict nu, std::ptrdiff_t o, std::ptrdiff_t sa, std::ptrdiff_t sb,
                                 std::ptrdiff_t sc, const MomentumMetrics& m) noexcept {
  const double a = ua[o];
  // normal stress along a, nu at the centres of cells i and i+1
  const double da = 2.0 * (nu[o + sa] * (ua[o + sa] - a) * m.iwa1 - nu[o] * (a - ua[o - sa]) * m.iwa0) * m.iha;
  // shear stress on the b faces: du_a/db + du_b/da at the edges j+1/2, j-1/2
  const double nb1 = 0.25 * (nu[o] + nu[o + sa] + nu[o + sb] + nu[o + sa + sb]);
  const double nb0 = 0.25 * (nu[o - sb] + nu[o + sa - sb] + nu[o] + nu[o + sa]);
  const double sb1 = (ua[o + sb] - a) * m.ihb1 + (ub[o + sa] - ub[o]) * m.iha;
  const double sb0 = (a - ua[o - sb]) * m.ihb0 + (ub[o + sa - sb] - ub[o - sb]) * m.iha;
  const double db = (nb1 * sb1 - nb0 * sb0) * m.iwb;
  // the same on the c faces
  const double nc1 = 0.25 * (nu[o] + nu[o + sa] + nu[o + sc] + nu[o + sa + sc]);
  const double nc0 = 0.25 * (nu[o - sc] + nu[o + sa - sc] + nu[o] + nu[o + sa]);
  const double sc1 = (ua[o + sc] - a) * m.ihc1 + (uc[o + sa] - uc[o]) * m.iha;
  const double sc0 = (a - ua[o - sc]) * m.ihc0 + (uc[o + sa - sc] - uc[o - sc]) * m.iha;
  const double dc = (nc1 * sc1 - nc0 * sc0) * m.iwc;
  return da + db + dc;
}

// Low-storage Runge–Kutta update of one value: u += dt (gamma r + zeta r_old).
inline double rk_update(double u, double r, double r_old, double dt_gamma, double dt_zeta) noexcept {
  return u + dt_gamma * r + dt_zeta * r_old;
}

}  // namespace fast::flow::kernels
