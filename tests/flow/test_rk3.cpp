// Tests of the RK3 table (flow/rk3.hpp): the stage weights against the scheme's defining
// conditions, and its third order on y' = λ y against the exponential.
#include <gtest/gtest.h>

#include <cmath>

#include "flow/rk3.hpp"

namespace rk3 = fast::flow::rk3;

TEST(Rk3, StageWeightsSumToOneAndStageTimesAreKnown) {
  EXPECT_NEAR(rk3::alpha(0) + rk3::alpha(1) + rk3::alpha(2), 1.0, 1e-15);
  EXPECT_NEAR(rk3::stage_end(0), 8.0 / 15.0, 1e-15);
  EXPECT_NEAR(rk3::stage_end(1), 2.0 / 3.0, 1e-15);
  EXPECT_EQ(rk3::stage_end(2), 1.0);
  EXPECT_NEAR(rk3::stage_end(1), rk3::alpha(0) + rk3::alpha(1), 1e-15);
}

namespace {
// One low-storage step of y' = λ y as the solver takes it: y_k = y_{k-1} + dt (γ_k R_k + ζ_k R_{k-1}).
double step(double y, double lambda, double dt) {
  double r_old = 0;
  for (int k = 0; k < rk3::stages; ++k) {
    const double r = lambda * y;
    y += dt * (rk3::gamma[k] * r + rk3::zeta[k] * r_old);
    r_old = r;
  }
  return y;
}
}  // namespace

TEST(Rk3, ThirdOrderOnTheLinearTestEquation) {
  // error after T = 1 falls by 2^3 per halving of dt (global order 3)
  double err[3];
  for (int m = 0; m < 3; ++m) {
    const int n = 20 << m;
    double y = 1.0;
    for (int s = 0; s < n; ++s) y = step(y, -1.0, 1.0 / n);
    err[m] = std::abs(y - std::exp(-1.0));
  }
  EXPECT_NEAR(std::log2(err[0] / err[1]), 3.0, 0.1);
  EXPECT_NEAR(std::log2(err[1] / err[2]), 3.0, 0.1);
}
