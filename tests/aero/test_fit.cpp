// Polynomial fits: recovery of a known polynomial, its standard errors, leave-one-out by brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "aero/fit.hpp"
#include "core/error.hpp"

using namespace fast::aero;

namespace {
// The truth: C(α, β) = 0.1 − 0.004 (α − 90) + 2e-4 (α − 90)² + 3e-3 β² (even in β), degrees.
double truth(double a, double b) {
  return 0.1 - 0.004 * (a - 90) + 2e-4 * (a - 90) * (a - 90) + 3e-3 * b * b;
}

std::vector<FitSample> samples(double sigma, std::mt19937& rng, bool varying_sigma = false) {
  std::normal_distribution<double> e(0, 1);
  std::vector<FitSample> s;
  int k = 0;
  for (double a = 60; a <= 120; a += 5)
    for (double b = -10; b <= 10; b += 5) {
      const double sk = varying_sigma ? sigma * (1 + (k++ % 4)) : sigma;
      s.push_back({a, b, truth(a, b) + sk * e(rng), sk});
    }
  return s;
}

double term(const PolynomialFit& f, int i, int j) {
  for (const auto& t : f.terms)
    if (t.alpha_power == i && t.beta_power == j) return t.coefficient;
  return 0.0;
}
}  // namespace

TEST(Fit, ExactDataGivesExactCoefficients) {
  std::mt19937 rng(1);
  auto s = samples(0.0, rng);
  auto f = fit_polynomial("CZ", s, {.order = 2, .symmetry = BetaSymmetry::none, .alpha_center_deg = 90});
  ASSERT_EQ(f.terms.size(), 6u);  // 1, a, b, a², ab, b²
  EXPECT_NEAR(term(f, 0, 0), 0.1, 1e-12);
  EXPECT_NEAR(term(f, 1, 0), -0.004, 1e-13);
  EXPECT_NEAR(term(f, 2, 0), 2e-4, 1e-14);
  EXPECT_NEAR(term(f, 0, 2), 3e-3, 1e-13);
  EXPECT_NEAR(term(f, 0, 1), 0, 1e-13);
  EXPECT_NEAR(term(f, 1, 1), 0, 1e-13);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  EXPECT_NEAR(f.evaluate(77, 3), truth(77, 3), 1e-12);
}

// Over 400 noisy realizations the true coefficients fall within ±2 reported standard errors about
// 95 % of the time (the Student-t quantile for 61 degrees of freedom is 2.0), and the mean squared
// residual estimates σ².
TEST(Fit, StandardErrorsHaveTheirNominalCoverage) {
  std::mt19937 rng(2);
  const double sigma = 0.01;
  int inside = 0, total = 0;
  double rmse2 = 0;
  for (int r = 0; r < 400; ++r) {
    auto f =
        fit_polynomial("CX", samples(sigma, rng), {.order = 2, .symmetry = BetaSymmetry::even, .alpha_center_deg = 90});
    ASSERT_EQ(f.terms.size(), 4u);  // even in β: 1, a, a², b²
    const double want[3][3] = {{0.1, 0, 3e-3}, {-0.004, 0, 0}, {2e-4, 0, 0}};
    for (const auto& t : f.terms) {
      ++total;
      if (std::abs(t.coefficient - want[t.alpha_power][t.beta_power]) <= 2 * t.standard_error) ++inside;
    }
    rmse2 += f.rmse * f.rmse * static_cast<double>(f.samples) / static_cast<double>(f.samples - f.terms.size());
  }
  const double coverage = static_cast<double>(inside) / total;
  EXPECT_GT(coverage, 0.92);
  EXPECT_LT(coverage, 0.975);
  EXPECT_NEAR(std::sqrt(rmse2 / 400), sigma, 0.03 * sigma);
}

// e_(k) = e_k/(1 − h_kk) against refitting without sample k and predicting it, weighted and not.
TEST(Fit, LeaveOneOutMatchesBruteForceRefits) {
  std::mt19937 rng(3);
  for (bool weighted : {false, true}) {
    auto s = samples(0.02, rng, true);
    FitOptions o{.order = 2, .symmetry = BetaSymmetry::none, .alpha_center_deg = 85, .weighted = weighted};
    auto f = fit_polynomial("Cm", s, o);
    double press = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      auto rest = s;
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(k));
      auto fk = fit_polynomial("Cm", rest, o);
      const double e = s[k].value - fk.evaluate(s[k].alpha_deg, s[k].beta_deg);
      EXPECT_NEAR(f.loo_residuals[k], e, 1e-10);
      press += e * e;
    }
    EXPECT_NEAR(f.loo_rmse, std::sqrt(press / static_cast<double>(s.size())), 1e-12);
    EXPECT_GT(f.loo_rmse, f.rmse);
  }
}

TEST(Fit, SymmetryAndUndeterminedPowers) {
  // Odd data fitted odd: only β, αβ terms; the even part of the truth is absent from the fit.
  std::vector<FitSample> s;
  for (double a = 70; a <= 110; a += 10)
    for (double b : {-8.0, -4.0, 0.0, 4.0, 8.0}) s.push_back({a, b, -0.01 * b + 2e-4 * (a - 90) * b, 0.001});
  auto f = fit_polynomial("CY", s, {.order = 2, .symmetry = BetaSymmetry::odd, .alpha_center_deg = 90});
  ASSERT_EQ(f.terms.size(), 2u);
  EXPECT_NEAR(term(f, 0, 1), -0.01, 1e-12);
  EXPECT_NEAR(term(f, 1, 1), 2e-4, 1e-13);
  // A test at β = 0 only: no β powers are fitted, an odd coefficient has no terms at all.
  std::vector<FitSample> a_only;
  for (double a = 60; a <= 120; a += 10) a_only.push_back({a, 0, truth(a, 0), 0.01});
  auto powers = fit_powers(a_only, {.order = 2});
  EXPECT_EQ(powers.size(), 3u);
  auto odd = fit_polynomial("Cn", a_only, {.order = 2, .symmetry = BetaSymmetry::odd});
  EXPECT_TRUE(odd.terms.empty());
  // Two α values determine only 1 and a, whatever the order.
  std::vector<FitSample> two{{60, 0, 1, 0.1}, {70, 0, 2, 0.1}};
  EXPECT_EQ(fit_polynomial("CX", two, {.order = 2}).terms.size(), 2u);
  // Scattered runs with fewer samples than terms, or a zero weight: clear errors.
  std::vector<FitSample> three{{60, 0, 1, 0.1}, {70, 5, 2, 0.1}, {80, -5, 2, 0.0}};
  EXPECT_THROW(fit_polynomial("CX", three, {.order = 2}), fast::InputError);
  EXPECT_THROW(fit_polynomial("CX", three, {.order = 1, .weighted = true}), fast::InputError);
}

// Rate slopes: a known line C = C0 + C_q q̂ sampled with Gaussian noise of known σ at q̂ = −0.05, 0,
// 0.05 (three runs) and, separately, at 0 and 0.05 (two). Over many draws the slopes scatter about
// C_q by the standard error fit_rate_slope gives (propagated from σ; √(σ₀² + σ₁²)/Δx for two), and
// about 68 % of them lie within one standard error of C_q.
TEST(Fit, RateSlopeStandardErrorMatchesTheScatter) {
  const double c0 = -0.05, cq = -0.8, sigma = 0.004;
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0, sigma);
  for (const std::vector<double>& xs : {std::vector<double>{-0.05, 0, 0.05}, std::vector<double>{0, 0.05}}) {
    const int trials = 4000;
    double sum = 0, sum2 = 0, se = 0;
    int within = 0;
    for (int t = 0; t < trials; ++t) {
      std::vector<RateSample> s;
      for (double x : xs) s.push_back({x, c0 + cq * x + noise(rng), sigma});
      const RateSlope r = fit_rate_slope(s);
      sum += r.slope;
      sum2 += r.slope * r.slope;
      se = r.standard_error;
      within += std::abs(r.slope - cq) <= r.standard_error;
    }
    const double mean = sum / trials, sd = std::sqrt(sum2 / trials - mean * mean);
    EXPECT_NEAR(mean, cq, 4 * sd / std::sqrt(trials)) << xs.size();
    // the three-point SE can grow by √(χ²/(n−2)); the two-point one is exactly the propagated value
    if (xs.size() == 2) {
      EXPECT_NEAR(se, std::sqrt(2.0) * sigma / 0.05, 1e-12);
      EXPECT_NEAR(sd, se, 0.05 * se);
    } else {
      EXPECT_NEAR(sd, sigma / std::sqrt(2 * 0.05 * 0.05), 0.05 * sd);
    }
    EXPECT_NEAR(static_cast<double>(within) / trials, 0.68, xs.size() == 2 ? 0.03 : 0.08) << xs.size();
  }
}

TEST(Fit, RateSlopeExactLineAndErrors) {
  // exact data: slope and intercept to rounding; unweighted (no standard errors) with three points
  const RateSlope r = fit_rate_slope({{-0.1, 0.3 + 0.04, 0}, {0, 0.3, 0}, {0.1, 0.3 - 0.04, 0}});
  EXPECT_NEAR(r.slope, -0.4, 1e-12);
  EXPECT_NEAR(r.intercept, 0.3, 1e-12);
  EXPECT_NEAR(r.standard_error, 0, 1e-12);
  EXPECT_EQ(r.samples, 3u);
  // a scatter larger than the averaging errors inflates the SE by √(χ²/(n − 2))
  const RateSlope s = fit_rate_slope({{-0.1, 0.0, 0.001}, {0, 0.01, 0.001}, {0.1, 0.0, 0.001}});
  EXPECT_GT(s.chi2_per_dof, 1);
  EXPECT_NEAR(s.standard_error, 0.001 / std::sqrt(0.02) * std::sqrt(s.chi2_per_dof), 1e-12);
  EXPECT_THROW(fit_rate_slope({{0.05, 1, 0.1}, {0.05, 1.1, 0.1}}), fast::InputError);  // one distinct rate
}
