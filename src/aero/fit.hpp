#pragma once
// Least-squares polynomial fits of aerodynamic coefficients in α and β.
//
// Model: C(α, β) = Σ c_ij (α − α_c)^i β^j over the terms of total degree i + j ≤ order, with α and β
// in degrees (the dynamics aero-model form: terms [i, j, c], alpha_unit = "deg"). Symmetry in β:
// `even` keeps only even j (C_X, C_Z, C_m, C_L, C_D of a left–right symmetric configuration),
// `odd` only odd j (C_Y, C_l, C_n). Powers a test cannot determine are left out automatically:
// i ≤ (number of distinct α) − 1, j ≤ (number of distinct β) − 1.
//
// Weighted least squares with weights w_k = 1/σ_k² when the samples' standard errors are used
// (FitOptions::weighted), else w_k = 1. With X the n×p design matrix and W = diag(w):
//   ĉ = (XᵀWX)⁻¹ XᵀW y,   residuals e = y − Xĉ,   s² = Σ w e² / (n − p)
//   Cov(ĉ) = s² (XᵀWX)⁻¹  (standard errors: square roots of its diagonal)
//   R² = 1 − Σ w e² / Σ w (y − ȳ_w)²,   RMSE = √(Σ e² / n)  (unweighted, in coefficient units)
//   hat matrix H = X (XᵀWX)⁻¹ XᵀW, leave-one-out residual e_(k) = e_k / (1 − h_kk)  (the PRESS
//   identity, e.g. Montgomery, Peck & Vining, "Introduction to Linear Regression Analysis", §4.3),
//   LOO RMSE = √(Σ e_(k)² / n).
// Solved by a column-pivoted QR of W^½X (no normal equations).

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace fast::aero {

enum class BetaSymmetry { none, even, odd };
const char* to_string(BetaSymmetry s);

// The default symmetry of a coefficient by name (CX, CZ, Cm, CL, CD: even; CY, Cl, Cn, CYw: odd).
BetaSymmetry default_symmetry(const std::string& coefficient);

struct FitSample {
  double alpha_deg = 0;
  double beta_deg = 0;
  double value = 0;
  double standard_error = 0;  // of `value`; used as weight 1/σ² when FitOptions::weighted
};

struct FitOptions {
  int order = 2;  // maximum total degree i + j
  BetaSymmetry symmetry = BetaSymmetry::none;
  double alpha_center_deg = 0;  // α_c
  bool weighted = false;        // weights 1/σ² from the samples' standard errors
};

struct FitTerm {
  int alpha_power = 0;  // i
  int beta_power = 0;   // j
  double coefficient = 0;
  double standard_error = std::numeric_limits<double>::quiet_NaN();  // NaN when n == p
};

struct PolynomialFit {
  std::string name;
  FitOptions options;
  std::vector<FitTerm> terms;
  std::size_t samples = 0;  // n
  double r_squared = std::numeric_limits<double>::quiet_NaN();
  double rmse = 0;
  double loo_rmse = std::numeric_limits<double>::quiet_NaN();  // NaN when some h_kk = 1
  std::vector<double> residuals;                               // e_k = y_k − ŷ_k, per sample
  std::vector<double> loo_residuals;                           // e_(k)
  double evaluate(double alpha_deg, double beta_deg) const;
};

// Fit one coefficient. InputError when there are fewer samples than terms or a weight is not
// positive and finite.
PolynomialFit fit_polynomial(const std::string& name, const std::vector<FitSample>& samples, const FitOptions& options);

// --- rate derivatives ------------------------------------------------------------------------------
// The slope of one coefficient against one non-dimensional rate at one (α, β): the rate runs there
// and the static run (rate 0). Straight line C = C0 + C_r r̂ by weighted least squares, weights
// 1/σ² from the runs' averaging standard errors (averaging.hpp):
//   slope = Σw(x − x̄)(y − ȳ) / Σw(x − x̄)²,  SE = 1/√(Σw(x − x̄)²)  (x̄, ȳ weighted means)
// — the standard error propagated from the runs' own uncertainties; with more than two rates it is
// multiplied by √(χ²/(n − 2)) when that is > 1 (the scatter about the line exceeds the averaging
// errors: a non-linear response or underestimated errors). With two samples the line goes through
// both: slope = Δy/Δx, SE = √(σ₁² + σ₂²)/|Δx|. When a standard error is missing (NaN, ≤ 0) the fit is
// unweighted and the SE is the residual one (NaN with two samples).
struct RateSample {
  double rate_hat = 0;  // x: p̂, q̂ or r̂
  double value = 0;     // y: the coefficient's mean
  double standard_error = 0;
};
struct RateSlope {
  double slope = std::numeric_limits<double>::quiet_NaN();
  double standard_error = std::numeric_limits<double>::quiet_NaN();
  double intercept = std::numeric_limits<double>::quiet_NaN();     // C at r̂ = 0
  double chi2_per_dof = std::numeric_limits<double>::quiet_NaN();  // NaN with two samples or no weights
  std::size_t samples = 0;
};
// InputError with fewer than two distinct rates.
RateSlope fit_rate_slope(const std::vector<RateSample>& samples);

// The (i, j) powers a fit of this order and symmetry uses for the given sample set.
std::vector<std::pair<int, int>> fit_powers(const std::vector<FitSample>& samples, const FitOptions& options);

}  // namespace fast::aero
