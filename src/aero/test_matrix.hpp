#pragma once
// The test matrix: every (α, β) pair of one test, from lists or ranges given by the user.
//
// Angle list syntax (degrees): comma-separated items, each a number ("-5") or an inclusive range
// "start:stop:step" ("60:120:10" is 60, 70, …, 120; "10:0:-5" counts down). The stop value is
// included when it lies on the step grid (to 1e-9 of a step). Values are kept in the order given,
// duplicates dropped. Errors (InputError naming the option): an empty list, a non-number, a zero
// step or one pointing away from stop, more than 10,000 values.
//
// Rate runs (docs/aero.md, "Rate runs"): a static run point plus a body-axis angular rate, given
// non-dimensional, p̂ = p b/2V, q̂ = q c/2V, r̂ = r b/2V (b the reference span, c the reference
// length, V the airspeed). Rate list syntax: groups "AXIS=LIST" separated by ';', AXIS one of p, q,
// r, LIST a number list or range as for angles: "q=-0.05,0.05;p=-0.05,0.05". Each value is one
// run with that one rate non-zero (zero values are the static run and are dropped). Errors
// (InputError naming the option): a group without '=', an unknown or repeated axis, a bad list, a
// list of zeros only, |value| > 1 (non-dimensional) — a rotating frame turns the far field of the
// domain through the flow's own speed long before that.

#include <array>
#include <string>
#include <vector>

namespace fast::aero {

// The angles, deg, of an angle list; `option` names it in errors ("--alpha").
std::vector<double> parse_angle_list(const std::string& text, const std::string& option);

struct RunPoint {
  double alpha_deg = 0;
  double beta_deg = 0;
  std::array<double, 3> rate_hat{};  // p̂, q̂, r̂ (non-dimensional body-axis rates); all 0: a static run
  bool is_rate_run() const { return rate_hat[0] != 0 || rate_hat[1] != 0 || rate_hat[2] != 0; }
};

// One rate value of a rate list: axis 0 = p, 1 = q, 2 = r.
struct RateValue {
  int axis = 0;
  double value = 0;  // non-dimensional, or rad/s for a list in rad/s (rate_values_to_hat converts)
};
// The values of a rate list (syntax above); `option` names it in errors ("--rates"). With `in_rad_s`
// the values are rad/s and the limit check is left to rate_values_to_hat.
std::vector<RateValue> parse_rate_list(const std::string& text, const std::string& option, bool in_rad_s = false);
// Rates in rad/s to non-dimensional ones at airspeed V: p̂ = p b/2V, q̂ = q c/2V, r̂ = r b/2V.
std::vector<RateValue> rate_values_to_hat(const std::vector<RateValue>& rad_s, double airspeed_m_s, double length_m,
                                          double span_m, const std::string& option);

struct TestMatrix {
  std::vector<double> alpha_deg;
  std::vector<double> beta_deg;
  std::vector<RunPoint> points;  // β outer, α inner: all α at the first β, then the next β; then the rate runs
  double alpha_min() const;
  double alpha_max() const;
  double beta_min() const;
  double beta_max() const;
};

TestMatrix make_test_matrix(const std::vector<double>& alpha_deg, const std::vector<double>& beta_deg);
TestMatrix parse_test_matrix(const std::string& alpha, const std::string& beta);

// Append the rate runs to a matrix: every value of `rates` at every α of `rate_alpha_deg` (each one
// of the matrix's α; empty: all of them) and the β of the matrix nearest 0 (0 when the matrix has
// it). InputError naming --rate-alpha for an α that is not in the matrix. Rate points follow the
// static ones, in the order α, then rate value.
void add_rate_runs(TestMatrix& m, const std::vector<RateValue>& rates, const std::vector<double>& rate_alpha_deg);

// A run's label and folder name, e.g. "a+060.0_b-005.0"; three decimals when one is not enough, so
// that labels of angles distinct to 1e-3 degree are distinct. A rate run adds its non-zero rates,
// "a+100.0_b+000.0_q+0.050" (three decimals, six when three are not enough).
std::string run_label(const RunPoint& p);

}  // namespace fast::aero
