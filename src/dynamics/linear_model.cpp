#include "dynamics/linear_model.hpp"

#include <Eigen/LU>
#include <cmath>

#include "dynamics/equations_of_motion.hpp"

namespace fast::dynamics {

Eigen::MatrixXd numerical_jacobian(const AeroModel& m, const TrimPoint& t) {
  State8 x0;
  x0 << t.velocity_m_s.x(), t.velocity_m_s.y(), t.velocity_m_s.z(), 0, 0, 0, t.phi_rad, t.theta_rad;
  // steps: 1e-4 of the airspeed for velocities, 1e-5 rad/s for rates, 1e-6 rad for angles
  const double hv = 1e-4 * std::max(t.airspeed_m_s, 1.0);
  const double h[8] = {hv, hv, hv, 1e-5, 1e-5, 1e-5, 1e-6, 1e-6};
  Eigen::MatrixXd J(8, 8);
  for (int j = 0; j < 8; ++j) {
    State8 xp = x0, xm = x0;
    xp(j) += h[j];
    xm(j) -= h[j];
    J.col(j) = (euler_state_rate(m, t.density_kg_m3, xp) - euler_state_rate(m, t.density_kg_m3, xm)) / (2 * h[j]);
  }
  return J;
}

LinearModel linearize(const AeroModel& m, const TrimPoint& t) {
  LinearModel L;
  L.trim = t;
  L.density_kg_m3 = t.density_kg_m3;
  L.gravity_m_s2 = m.gravity_m_s2;
  const double rho = t.density_kg_m3, S = m.reference.area_m2, c = m.reference.length_m, b = m.reference.span_m;
  const double V0 = t.airspeed_m_s, U0 = t.velocity_m_s.x(), W0 = t.velocity_m_s.z(), g = m.gravity_m_s2;
  const double Th = t.theta_rad;
  const Eigen::Matrix3d& I = m.inertia_kg_m2;
  const double Ixx = I(0, 0), Iyy = I(1, 1), Izz = I(2, 2);

  // non-dimensional pieces at trim
  const BodyCoefficients C = t.coefficients;
  const BodyCoefficients Ca = m.alpha_derivatives(t.alpha_rad, t.beta_rad);
  const BodyCoefficients Cb = m.beta_derivatives(t.alpha_rad, t.beta_rad);
  NondimensionalDerivatives& nd = L.nondimensional;
  nd.CX = C.CX;
  nd.CZ = C.CZ;
  nd.Cm = C.Cm;
  nd.CX_alpha = Ca.CX;
  nd.CZ_alpha = Ca.CZ;
  nd.Cm_alpha = Ca.Cm;
  nd.CY_beta = Cb.CY;
  nd.Cl_beta = Cb.Cl;
  nd.Cn_beta = Cb.Cn;
  double* nd_rate[rate_count] = {&nd.CXq, &nd.CZq, &nd.Cmq, &nd.CYp, &nd.CYr, &nd.Clp, &nd.Clr, &nd.Cnp, &nd.Cnr};
  for (int r = 0; r < rate_count; ++r)
    *nd_rate[r] = m.nondimensional_rate(static_cast<RateIndex>(r), V0, rho, t.alpha_rad);

  // dimensional derivatives (the paper's formulas, body axes)
  DimensionalDerivatives& d = L.dimensional;
  const double k = rho * S * V0 / m.mass_kg;
  const double km = rho * S * V0 * c / Iyy;
  d.Xu = k * (U0 / V0 * C.CX - W0 / (2 * V0) * Ca.CX);
  d.Xw = k * (W0 / V0 * C.CX + U0 / (2 * V0) * Ca.CX);
  d.Zu = k * (U0 / V0 * C.CZ - W0 / (2 * V0) * Ca.CZ);
  d.Zw = k * (W0 / V0 * C.CZ + U0 / (2 * V0) * Ca.CZ);
  d.Mu = km * (U0 / V0 * C.Cm - W0 / (2 * V0) * Ca.Cm);
  d.Mw = km * (W0 / V0 * C.Cm + U0 / (2 * V0) * Ca.Cm);
  d.Xq = m.dimensional_rate(rXq, V0, rho, t.alpha_rad);
  d.Zq = m.dimensional_rate(rZq, V0, rho, t.alpha_rad);
  d.Mq = m.dimensional_rate(rMq, V0, rho, t.alpha_rad);
  d.Yv = rho * S * V0 / (2 * m.mass_kg) * Cb.CY;
  d.Lv = rho * S * V0 * b / (2 * Ixx) * Cb.Cl;
  d.Nv = rho * S * V0 * b / (2 * Izz) * Cb.Cn;
  d.Yp = m.dimensional_rate(rYp, V0, rho, t.alpha_rad);
  d.Yr = m.dimensional_rate(rYr, V0, rho, t.alpha_rad);
  d.Lp = m.dimensional_rate(rLp, V0, rho, t.alpha_rad);
  d.Lr = m.dimensional_rate(rLr, V0, rho, t.alpha_rad);
  d.Np = m.dimensional_rate(rNp, V0, rho, t.alpha_rad);
  d.Nr = m.dimensional_rate(rNr, V0, rho, t.alpha_rad);
  // primed: the roll and yaw equations solved together with the product of inertia
  Eigen::Matrix2d Ilat;
  Ilat << Ixx, I(0, 2), I(2, 0), Izz;
  const Eigen::Matrix2d Iinv = Ilat.inverse();
  auto primed = [&](double l, double n) { return Eigen::Vector2d(Iinv * Eigen::Vector2d(Ixx * l, Izz * n)); };
  const Eigen::Vector2d pv = primed(d.Lv, d.Nv), pp = primed(d.Lp, d.Np), pr = primed(d.Lr, d.Nr);
  d.Lv_primed = pv(0);
  d.Nv_primed = pv(1);
  d.Lp_primed = pp(0);
  d.Np_primed = pp(1);
  d.Lr_primed = pr(0);
  d.Nr_primed = pr(1);

  L.longitudinal.states = {"u", "w", "q", "theta"};
  L.longitudinal.units = {"m/s", "m/s", "rad/s", "rad"};
  L.longitudinal.A.resize(4, 4);
  L.longitudinal.A << d.Xu, d.Xw, d.Xq - W0, -g * std::cos(Th), d.Zu, d.Zw, U0 + d.Zq, -g * std::sin(Th), d.Mu, d.Mw,
      d.Mq, 0, 0, 0, 1, 0;
  L.lateral.states = {"v", "p", "r", "phi"};
  L.lateral.units = {"m/s", "rad/s", "rad/s", "rad"};
  L.lateral.A.resize(4, 4);
  L.lateral.A << d.Yv, d.Yp + W0, d.Yr - U0, g * std::cos(Th), d.Lv_primed, d.Lp_primed, d.Lr_primed, 0, d.Nv_primed,
      d.Np_primed, d.Nr_primed, 0, 0, 1, std::tan(Th), 0;

  L.coupled.states = {"u", "v", "w", "p", "q", "r", "phi", "theta"};
  L.coupled.units = {"m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad", "rad"};
  L.coupled.A = numerical_jacobian(m, t);

  // compare the analytic blocks with the Jacobian
  const Eigen::MatrixXd& J = L.coupled.A;
  const double scale = std::max(J.cwiseAbs().maxCoeff(), 1e-300);
  double mismatch = 0, coupling = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      mismatch = std::max(mismatch, std::abs(J(longitudinal_index[i], longitudinal_index[j]) - L.longitudinal.A(i, j)));
      mismatch = std::max(mismatch, std::abs(J(lateral_index[i], lateral_index[j]) - L.lateral.A(i, j)));
      coupling = std::max(coupling, std::abs(J(longitudinal_index[i], lateral_index[j])));
      coupling = std::max(coupling, std::abs(J(lateral_index[i], longitudinal_index[j])));
    }
  L.block_mismatch = mismatch / scale;
  L.coupling = coupling / scale;

  L.approximations.heave_subsidence_per_s = rho * V0 * S * t.wind.CD / m.mass_kg;
  L.approximations.phugoid_wn_rad_s = std::sqrt(2.0) * g / V0;
  return L;
}

}  // namespace fast::dynamics
