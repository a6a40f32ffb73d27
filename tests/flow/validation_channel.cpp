// Turbulent channel flow at Re_tau = 180 with the Vreman model, on a coarse test
// grid (16 x 32 x 16 on 2 pi h x 2 h x pi h: dx+ = 71, dz+ = 35, first cell 3.2 wall units),
// started from the case's channel initial condition and averaged over t = 20..45 h/u_tau.
//
// What such a short coarse run can show, and is asserted:
//  1. the mean streamwise momentum balance, a consequence of the driving force f = u_tau^2/h alone:
//       d<U>/dt = f + d tau/dy,  tau = -<u'v'> + (nu + <nu_t>) dU/dy  (total shear stress),
//     so tau(y) = tau(0) + int_0^y (a(y') - f) dy' with a = <dU/dt> over the window, which is
//     exactly (U(y, t2) - U(y, t1)) / (t2 - t1) from the plane-averaged profiles at the ends. The
//     coarse LES is still drifting slowly at t = 20, so a is measured rather than assumed zero.
//     Checked to 0.08 u_tau^2 (the sampling error of -<u'v'> over 25 h/u_tau on this small box, and
//     <nu_t dU/dy> replaced by <nu_t> d<U>/dy, are a few percent of u_tau^2).
//  2. the wall shear: u_tau from the mean wall gradient of both walls, sqrt(nu dU/dy|wall), within
//     5 % of the nominal 1 m/s once corrected for the mean acceleration: tau_w = h (f - <dU_b/dt>).
//  3. U+ against Moser, Kim & Mansour (1999) in the viscous sublayer (y+ < 5: U+ = y+ holds at any
//     resolution once the wall shear is right), within 10 %; the error across the whole channel is
//     recorded, with the bound this grid reaches (the coarse LES over-predicts the outer U+, the
//     well-known effect of an under-resolved near-wall region, by about 20-25 %); the 5 % target of
//     the issue is checked at the benchmark resolution by scripts/validation/channel.sh.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/validation_record.hpp"
#include "flow/case.hpp"
#include "flow/field_statistics.hpp"
#include "flow/immersed_case.hpp"
#include "flow/solver.hpp"

using namespace fast::flow;
namespace fs = std::filesystem;

namespace {

const fs::path case_file = "examples/validation/channel-retau180/case.toml";
const fs::path mkm_file = "../shared/data/channel-retau180/chan180.means";

// MKM columns y, y+, U+ (normalised by u_tau and h).
struct Mkm {
  std::vector<double> y_plus, u_plus;
  double at(double yp) const {
    if (yp <= y_plus.front()) return u_plus.front();
    for (std::size_t i = 0; i + 1 < y_plus.size(); ++i)
      if (yp <= y_plus[i + 1]) {
        const double f = (yp - y_plus[i]) / (y_plus[i + 1] - y_plus[i]);
        return u_plus[i] + f * (u_plus[i + 1] - u_plus[i]);
      }
    return u_plus.back();
  }
};
Mkm read_mkm(const fs::path& file) {
  Mkm m;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double y, yp, up;
    if (s >> y >> yp >> up) m.y_plus.push_back(yp), m.u_plus.push_back(up);
  }
  return m;
}

// Plane average of the x velocity at each cell-centre row j (m/s); x and z are uniform here.
std::vector<double> plane_mean_u(const FlowSolver& s) {
  const Grid& g = s.grid();
  std::vector<double> U(g.n(1), 0.0);
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i) U[j] += s.cell_velocity(i, j, k)[0];
  for (double& u : U) u /= g.n(0) * g.n(2);
  return U;
}

}  // namespace

TEST(ValidationChannel, Retau180VremanMomentumBalanceWallShearAndSublayer) {
  if (!fs::exists(mkm_file)) GTEST_SKIP() << "reference data " << mkm_file << " not found (run from the project root)";
  const auto wall0 = std::chrono::steady_clock::now();
  // wall-normal faces y_j = 1 - tanh(1.6 (1 - 2j/32)) / tanh(1.6) (scripts/validation/channel_faces.py 32)
  const std::string faces =
      "[0, 0.0179243402442, 0.0394034341636, 0.0650400784605, 0.0954941415474, 0.131467578086, 0.173678919266, "
      "0.222824879102, 0.279527583866, 0.344267769332, 0.41730726905, 0.498608089589, 0.587759655639, 0.68392909679, "
      "0.785850000761, 0.891861348477, 1, 1.10813865152, 1.21414999924, 1.31607090321, 1.41224034436, 1.50139191041, "
      "1.58269273095, 1.65573223067, 1.72047241613, 1.7771751209, 1.82632108073, 1.86853242191, 1.90450585845, "
      "1.93495992154, 1.96059656584, 1.98207565976, 2]";
  const double t1 = 20.0, t2 = 45.0;
  FlowCase c = read_case_file(
      case_file, {"grid.x.cells=16", "grid.z.cells=16", "grid.growth_limit=1.25", "grid.y.faces_m=" + faces,
                  "les.model=\"vreman\"", "time.end_s=45.0", "statistics.start_s=20.0", "statistics.every=4"});
  const double nu = c.solver.nu, f = c.solver.body_force[0], h = 1.0;
  ASSERT_NEAR(1.0 * h / nu, 180.0, 1e-9);  // Re_tau = u_tau h / nu with u_tau = sqrt(f h) = 1
  FlowSolver solver(c.grid, c.boundaries, c.solver);
  ImmersedSetup imm = setup_immersed(c.immersed, solver);
  apply_initial_condition(c.initial, solver);
  FieldStatistics stats(c.statistics, c.grid);
  std::vector<double> U1;
  while (solver.state().time < t2 - 1e-9) {
    const double dt = std::min(solver.next_dt(), t2 - solver.state().time);
    solver.step(dt);
    ASSERT_TRUE(std::isfinite(solver.kinetic_energy())) << "blew up at t = " << solver.state().time;
    if (U1.empty() && solver.state().time > t1) U1 = plane_mean_u(solver);  // profile at the window's start
    stats.after_step(solver);
  }
  const std::vector<double> U2 = plane_mean_u(solver);
  const Grid& g = c.grid;
  const int ny = g.n(1);
  const double T = stats.sums().weight;
  ASSERT_NEAR(T, t2 - t1, 0.05);
  Profile pr = plane_average(g, stats.sums(), 1);
  const auto& U = pr.mean[int(Moment::u)];
  const auto& uv = pr.mean[int(Moment::uv)];
  const auto& nut = pr.mean[int(Moment::nu_t)];
  const std::vector<double>& y = pr.coordinate;

  // 2. wall shear from the first cell of each wall (U is linear there: y+ = 1.6 at the centre)
  const double tau_bottom = nu * U[0] / y[0], tau_top = nu * U[ny - 1] / (2.0 * h - y[ny - 1]);
  // mean acceleration of the bulk over the window (trapezoid over the cell widths)
  double dUb = 0.0;
  for (int j = 0; j < ny; ++j) dUb += (U2[j] - U1[j]) * g.axes[1].width(j);
  dUb /= 2.0 * h * T;
  const double tau_w = 0.5 * (tau_bottom + tau_top);
  const double u_tau = std::sqrt(tau_w / (1.0 - dUb / f));  // corrected for the acceleration
  std::cout << "tau_w bottom " << tau_bottom << " top " << tau_top << ", <dUb/dt> " << dUb << " m/s^2, u_tau " << u_tau
            << " m/s\n";
  EXPECT_NEAR(u_tau, 1.0, 0.05);
  fast::validation::record({.section = "channel",
                            .case_name = "channel-retau180 (Vreman, 16x32x16, t 20-45)",
                            .quantity = "u_tau from the mean wall gradient",
                            .value = u_tau,
                            .reference = 1.0,
                            .tolerance = 0.05,
                            .unit = "m/s",
                            .source = "driving force u_tau^2/h (Re_tau = 180)",
                            .grid = "16x32x16",
                            .passed = std::abs(u_tau - 1.0) < 0.05});

  // 1. total shear stress against the momentum balance, at the interior cell centres
  double worst = 0.0;
  double tau_pred = tau_bottom;  // tau at y = 0
  double y_prev = 0.0;
  for (int j = 1; j < ny - 1; ++j) {
    // integrate (a - f) from the previous point (a at cell centres, piecewise constant per cell)
    const double a_prev = (U2[j - 1] - U1[j - 1]) / T, a_here = (U2[j] - U1[j]) / T;
    if (j == 1) tau_pred += (a_prev - f) * (y[0] - 0.0);
    tau_pred += (0.5 * (a_prev + a_here) - f) * (y[j] - (j == 1 ? y[0] : y_prev));
    y_prev = y[j];
    const double dUdy = (U[j + 1] - U[j - 1]) / (y[j + 1] - y[j - 1]);
    const double tau = -uv[j] + (nu + nut[j]) * dUdy;
    worst = std::max(worst, std::abs(tau - tau_pred));
  }
  std::cout << "max |total stress - momentum balance| = " << worst << " u_tau^2\n";
  EXPECT_LT(worst, 0.08);
  fast::validation::record({.section = "channel",
                            .case_name = "channel-retau180 (Vreman, 16x32x16, t 20-45)",
                            .quantity = "max |total shear stress - mean momentum balance|",
                            .value = worst,
                            .reference = 0.0,
                            .tolerance = 0.08,
                            .unit = "u_tau^2",
                            .source = "mean momentum balance (driving force, measured acceleration)",
                            .grid = "16x32x16",
                            .passed = worst < 0.08});

  // 3. U+ against MKM (both halves, y+ from the nearer wall, nominal u_tau = 1)
  const Mkm mkm = read_mkm(mkm_file);
  ASSERT_GT(mkm.y_plus.size(), 60u);  // 65 rows, wall to centre line
  double sublayer = 0.0, across = 0.0;
  for (int j = 0; j < ny; ++j) {
    const double yp = std::min(y[j], 2.0 * h - y[j]) / nu;
    const double ref = mkm.at(yp);
    const double err = std::abs(U[j] - ref) / ref;
    if (yp < 5.0) sublayer = std::max(sublayer, err);
    across = std::max(across, err);
  }
  std::cout << "U+ vs MKM: sublayer " << sublayer << ", across the channel " << across << "\n";
  EXPECT_LT(sublayer, 0.10);
  EXPECT_LT(across, 0.35);
  fast::validation::record({.section = "channel",
                            .case_name = "channel-retau180 (Vreman, 16x32x16, t 20-45)",
                            .quantity = "max |U+ - MKM| / MKM, y+ < 5",
                            .value = sublayer,
                            .reference = 0.0,
                            .tolerance = 0.10,
                            .source = "Moser, Kim & Mansour 1999",
                            .grid = "16x32x16",
                            .passed = sublayer < 0.10});
  fast::validation::record({.section = "channel",
                            .case_name = "channel-retau180 (Vreman, 16x32x16, t 20-45)",
                            .quantity = "max |U+ - MKM| / MKM across the channel (coarse test grid)",
                            .value = across,
                            .reference = 0.0,
                            .tolerance = 0.35,
                            .source = "Moser, Kim & Mansour 1999",
                            .grid = "16x32x16",
                            .passed = across < 0.35});
  std::cout << "wall time " << std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() << " s, "
            << solver.state().step << " steps\n";
}
