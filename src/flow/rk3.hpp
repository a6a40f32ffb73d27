#pragma once
// The low-storage three-stage Runge–Kutta scheme of the solver (Wray 1990; Spalart, Moser & Rogers,
// J. Comput. Phys. 96 (1991) 297): the one table read by the solver, the forcing and the tests.
// Stage k = 0, 1, 2 advances u_k = u_{k-1} + dt (gamma_k R(u_{k-1}) + zeta_k R(u_{k-2})) and
// projects with alpha_k dt, alpha_k = gamma_k + zeta_k (the alphas sum to 1).

namespace fast::flow::rk3 {

inline constexpr int stages = 3;
inline constexpr double gamma[stages] = {8.0 / 15.0, 5.0 / 12.0, 3.0 / 4.0};
inline constexpr double zeta[stages] = {0.0, -17.0 / 60.0, -5.0 / 12.0};

constexpr double alpha(int k) {
  return gamma[k] + zeta[k];
}
// Time at the end of stage k as a fraction of the step: 8/15, 2/3, 1.
constexpr double stage_end(int k) {
  return k == 0 ? gamma[0] : k == 1 ? gamma[0] + gamma[1] + zeta[1] : 1.0;
}

}  // namespace fast::flow::rk3
