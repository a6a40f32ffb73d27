#include "aero/fit.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.hpp"

namespace fast::aero {

const char* to_string(BetaSymmetry s) {
  switch (s) {
    case BetaSymmetry::even:
      return "even";
    case BetaSymmetry::odd:
      return "odd";
    default:
      return "none";
  }
}

BetaSymmetry default_symmetry(const std::string& c) {
  if (c == "CX" || c == "CZ" || c == "Cm" || c == "CL" || c == "CD") return BetaSymmetry::even;
  if (c == "CY" || c == "Cl" || c == "Cn" || c == "CYw") return BetaSymmetry::odd;
  return BetaSymmetry::none;
}

std::vector<std::pair<int, int>> fit_powers(const std::vector<FitSample>& samples, const FitOptions& o) {
  // Distinct angle values (to 1e-9 deg) bound the powers the data can determine.
  auto distinct = [&](auto get) {
    std::set<long long> v;
    for (const auto& s : samples) v.insert(std::llround(get(s) * 1e9));
    return static_cast<int>(v.size());
  };
  const int max_i = distinct([](const FitSample& s) { return s.alpha_deg; }) - 1;
  const int max_j = distinct([](const FitSample& s) { return s.beta_deg; }) - 1;
  std::vector<std::pair<int, int>> powers;
  for (int total = 0; total <= o.order; ++total)
    for (int j = 0; j <= total; ++j) {
      const int i = total - j;
      if (i > max_i || j > max_j) continue;
      if (o.symmetry == BetaSymmetry::even && j % 2 != 0) continue;
      if (o.symmetry == BetaSymmetry::odd && j % 2 == 0) continue;
      powers.emplace_back(i, j);
    }
  return powers;
}

double PolynomialFit::evaluate(double alpha_deg, double beta_deg) const {
  double v = 0;
  for (const auto& t : terms)
    v += t.coefficient * std::pow(alpha_deg - options.alpha_center_deg, t.alpha_power) *
         std::pow(beta_deg, t.beta_power);
  return v;
}

PolynomialFit fit_polynomial(const std::string& name, const std::vector<FitSample>& samples, const FitOptions& o) {
  if (o.order < 0) throw InputError(ErrorContext{.key = "order", .value = std::to_string(o.order), .expected = ">= 0"});
  PolynomialFit fit;
  fit.name = name;
  fit.options = o;
  fit.samples = samples.size();
  const auto powers = fit_powers(samples, o);
  const auto n = static_cast<Eigen::Index>(samples.size());
  const auto p = static_cast<Eigen::Index>(powers.size());
  if (p == 0) {
    // Nothing the data can determine (e.g. an odd-in-β coefficient from a test at β = 0 only): C ≡ 0.
    for (const auto& s : samples) {
      fit.residuals.push_back(s.value);
      fit.loo_residuals.push_back(s.value);
    }
    double ss = 0;
    for (double e : fit.residuals) ss += e * e;
    fit.rmse = n > 0 ? std::sqrt(ss / static_cast<double>(n)) : 0.0;
    fit.loo_rmse = fit.rmse;
    return fit;
  }
  if (n < p)
    throw InputError(ErrorContext{.key = name,
                                  .value = fmt::format("{} runs", n),
                                  .expected = fmt::format("at least {} runs for {} terms of order {}", p, p, o.order),
                                  .detail = "lower the fit order or add runs to the test"});

  Eigen::MatrixXd X(n, p);
  Eigen::VectorXd y(n), w(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& s = samples[static_cast<std::size_t>(k)];
    const double da = s.alpha_deg - o.alpha_center_deg;
    for (Eigen::Index c = 0; c < p; ++c)
      X(k, c) = std::pow(da, powers[static_cast<std::size_t>(c)].first) *
                std::pow(s.beta_deg, powers[static_cast<std::size_t>(c)].second);
    y(k) = s.value;
    if (o.weighted) {
      if (!(s.standard_error > 0) || !std::isfinite(s.standard_error))
        throw InputError(ErrorContext{.key = name,
                                      .value = fmt::format("standard error {} at alpha {} deg, beta {} deg",
                                                           s.standard_error, s.alpha_deg, s.beta_deg),
                                      .expected = "a positive standard error for a weighted fit"});
      w(k) = 1.0 / (s.standard_error * s.standard_error);
    } else {
      w(k) = 1.0;
    }
  }
  const Eigen::VectorXd sw = w.cwiseSqrt();
  const Eigen::MatrixXd A = sw.asDiagonal() * X;
  const Eigen::VectorXd b = sw.asDiagonal() * y;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < p)
    throw InputError(ErrorContext{
        .key = name,
        .detail = fmt::format("the {} runs cannot determine the {} fit terms (rank {})", n, p, qr.rank())});
  const Eigen::VectorXd coef = qr.solve(b);
  // (AᵀA)⁻¹ = (XᵀWX)⁻¹ from the QR factors: P R⁻¹ R⁻ᵀ Pᵀ.
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd Rinv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd P = qr.colsPermutation();
  const Eigen::MatrixXd cov_unscaled = P * Rinv * Rinv.transpose() * P.transpose();

  const Eigen::VectorXd e = y - X * coef;
  const double wrss = (w.array() * e.array().square()).sum();
  const double s2 = n > p ? wrss / static_cast<double>(n - p) : std::numeric_limits<double>::quiet_NaN();
  const double ybar = (w.array() * y.array()).sum() / w.sum();
  const double wtss = (w.array() * (y.array() - ybar).square()).sum();
  fit.r_squared = wtss > 0 ? 1.0 - wrss / wtss : std::numeric_limits<double>::quiet_NaN();
  fit.rmse = std::sqrt(e.squaredNorm() / static_cast<double>(n));

  for (Eigen::Index c = 0; c < p; ++c) {
    FitTerm t;
    t.alpha_power = powers[static_cast<std::size_t>(c)].first;
    t.beta_power = powers[static_cast<std::size_t>(c)].second;
    t.coefficient = coef(c);
    t.standard_error = std::sqrt(s2 * cov_unscaled(c, c));
    fit.terms.push_back(t);
  }
  // Leverages h_kk = w_k x_kᵀ (XᵀWX)⁻¹ x_k.
  double press = 0;
  bool loo_defined = true;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double h = w(k) * X.row(k).dot(cov_unscaled * X.row(k).transpose());
    fit.residuals.push_back(e(k));
    if (1.0 - h < 1e-10) {
      loo_defined = false;
      fit.loo_residuals.push_back(std::numeric_limits<double>::quiet_NaN());
    } else {
      const double el = e(k) / (1.0 - h);
      fit.loo_residuals.push_back(el);
      press += el * el;
    }
  }
  if (loo_defined) fit.loo_rmse = std::sqrt(press / static_cast<double>(n));
  return fit;
}

RateSlope fit_rate_slope(const std::vector<RateSample>& samples) {
  const std::size_t n = samples.size();
  std::vector<double> xs;
  for (const auto& s : samples)
    if (std::none_of(xs.begin(), xs.end(), [&](double x) { return x == s.rate_hat; })) xs.push_back(s.rate_hat);
  if (xs.size() < 2)
    throw InputError(ErrorContext{.key = "rate runs",
                                  .value = fmt::format("{} distinct rate(s)", xs.size()),
                                  .expected = "at least two distinct rates (a rate run and the static run)"});
  const bool weighted = std::all_of(samples.begin(), samples.end(), [](const RateSample& s) {
    return std::isfinite(s.standard_error) && s.standard_error > 0;
  });
  double sw = 0, sx = 0, sy = 0;
  for (const auto& s : samples) {
    const double w = weighted ? 1 / (s.standard_error * s.standard_error) : 1.0;
    sw += w;
    sx += w * s.rate_hat;
    sy += w * s.value;
  }
  const double xm = sx / sw, ym = sy / sw;
  double sxx = 0, sxy = 0;
  for (const auto& s : samples) {
    const double w = weighted ? 1 / (s.standard_error * s.standard_error) : 1.0;
    sxx += w * (s.rate_hat - xm) * (s.rate_hat - xm);
    sxy += w * (s.rate_hat - xm) * (s.value - ym);
  }
  RateSlope r;
  r.samples = n;
  r.slope = sxy / sxx;
  r.intercept = ym - r.slope * xm;
  double chi2 = 0;
  for (const auto& s : samples) {
    const double w = weighted ? 1 / (s.standard_error * s.standard_error) : 1.0;
    const double e = s.value - r.intercept - r.slope * s.rate_hat;
    chi2 += w * e * e;
  }
  if (weighted) {
    r.standard_error = 1 / std::sqrt(sxx);
    if (n > 2) {
      r.chi2_per_dof = chi2 / static_cast<double>(n - 2);
      r.standard_error *= std::max(1.0, std::sqrt(r.chi2_per_dof));
    }
  } else if (n > 2) {
    r.standard_error = std::sqrt(chi2 / static_cast<double>(n - 2) / sxx);
  }
  return r;
}

}  // namespace fast::aero
