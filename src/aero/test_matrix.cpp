#include "aero/test_matrix.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace fast::aero {

namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

double parse_number(const std::string& item, const std::string& whole, const std::string& option,
                    const std::string& what) {
  const std::string s = trim(item);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v))
    throw InputError(ErrorContext{.key = option,
                                  .value = whole,
                                  .expected = what + " as a list \"-5,0,5\" or a range \"start:stop:step\"",
                                  .detail = fmt::format("'{}' is not a number", s)});
  return v;
}

// A list of numbers or ranges (the angle list syntax); `what` says what they are in errors.
std::vector<double> parse_number_list(const std::string& text, const std::string& option, const std::string& what) {
  std::vector<double> out;
  auto add = [&](double v) {
    if (std::none_of(out.begin(), out.end(), [&](double o) { return std::abs(o - v) < 1e-9; })) out.push_back(v);
  };
  if (trim(text).empty())
    throw InputError(ErrorContext{.key = option, .value = text, .expected = "at least one value in " + what});
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? text.size() + 1 : comma + 1;
    std::vector<std::string> parts;
    std::size_t p = 0;
    while (true) {
      const auto c = item.find(':', p);
      parts.push_back(item.substr(p, c == std::string::npos ? std::string::npos : c - p));
      if (c == std::string::npos) break;
      p = c + 1;
    }
    if (parts.size() == 1) {
      add(parse_number(parts[0], text, option, what));
    } else if (parts.size() == 3) {
      const double a = parse_number(parts[0], text, option, what), b = parse_number(parts[1], text, option, what),
                   step = parse_number(parts[2], text, option, what);
      if (step == 0 || (b - a) * step < 0)
        throw InputError(
            ErrorContext{.key = option,
                         .value = text,
                         .expected = "a range start:stop:step whose step is non-zero and goes from start toward stop"});
      const double count = std::floor((b - a) / step + 1e-9);
      if (count > 10000)
        throw InputError(ErrorContext{.key = option, .value = text, .expected = "at most 10,000 values"});
      for (int k = 0; k <= static_cast<int>(count); ++k) add(a + k * step);
    } else {
      throw InputError(ErrorContext{.key = option,
                                    .value = text,
                                    .expected = "items that are a number or start:stop:step",
                                    .detail = fmt::format("'{}' has {} parts", trim(item), parts.size())});
    }
    if (out.size() > 10000)
      throw InputError(ErrorContext{.key = option, .value = text, .expected = "at most 10,000 values"});
  }
  return out;
}

}  // namespace

std::vector<double> parse_angle_list(const std::string& text, const std::string& option) {
  return parse_number_list(text, option, "degrees");
}

std::vector<RateValue> parse_rate_list(const std::string& text, const std::string& option, bool in_rad_s) {
  const std::string expected = in_rad_s
                                   ? "groups AXIS=LIST separated by ';', AXIS p, q or r, LIST rad/s (\"q=-0.5,0.5\")"
                                   : "groups AXIS=LIST separated by ';', AXIS p, q or r, LIST non-dimensional "
                                     "rates (\"q=-0.05,0.05;p=-0.05,0.05\")";
  if (trim(text).empty()) throw InputError(ErrorContext{.key = option, .value = text, .expected = expected});
  std::vector<RateValue> out;
  std::array<bool, 3> seen{};
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto semi = text.find(';', pos);
    const std::string group = trim(text.substr(pos, semi == std::string::npos ? std::string::npos : semi - pos));
    pos = semi == std::string::npos ? text.size() + 1 : semi + 1;
    if (group.empty()) continue;  // a trailing ';'
    const auto eq = group.find('=');
    if (eq == std::string::npos)
      throw InputError(ErrorContext{
          .key = option, .value = text, .expected = expected, .detail = fmt::format("'{}' has no '='", group)});
    const std::string axis = trim(group.substr(0, eq));
    const int k = axis == "p" ? 0 : axis == "q" ? 1 : axis == "r" ? 2 : -1;
    if (k < 0)
      throw InputError(ErrorContext{.key = option,
                                    .value = text,
                                    .expected = expected,
                                    .detail = fmt::format("'{}' is not an axis (p, q or r)", axis)});
    if (seen[static_cast<std::size_t>(k)])
      throw InputError(ErrorContext{
          .key = option, .value = text, .expected = expected, .detail = fmt::format("axis {} is given twice", axis)});
    seen[static_cast<std::size_t>(k)] = true;
    const auto values = parse_number_list(group.substr(eq + 1), option, in_rad_s ? "rad/s" : "non-dimensional rates");
    int nonzero = 0;
    for (double v : values) {
      if (v == 0) continue;
      if (!in_rad_s && std::abs(v) > 1)
        throw InputError(ErrorContext{.key = option,
                                      .value = text,
                                      .expected = "non-dimensional rates with |value| <= 1 (p b/2V, q c/2V, r b/2V)",
                                      .detail = fmt::format("{}={} is too large", axis, v)});
      out.push_back({k, v});
      ++nonzero;
    }
    if (nonzero == 0)
      throw InputError(ErrorContext{.key = option,
                                    .value = text,
                                    .expected = expected,
                                    .detail = fmt::format("axis {} has no non-zero rate (0 is the static run)", axis)});
  }
  if (out.empty()) throw InputError(ErrorContext{.key = option, .value = text, .expected = expected});
  return out;
}

std::vector<RateValue> rate_values_to_hat(const std::vector<RateValue>& rad_s, double V, double length_m, double span_m,
                                          const std::string& option) {
  std::vector<RateValue> out;
  for (const auto& r : rad_s) {
    const double len = r.axis == 1 ? length_m : span_m;
    const double hat = r.value * len / (2 * V);
    if (std::abs(hat) > 1)
      throw InputError(ErrorContext{
          .key = option,
          .value = fmt::format("{}={} rad/s", "pqr"[r.axis], r.value),
          .expected = "a rate whose non-dimensional value (p b/2V, q c/2V, r b/2V) has |value| <= 1",
          .detail = fmt::format("it is {:.4g} at V = {} m/s, {} = {} m", hat, V, r.axis == 1 ? "c" : "b", len)});
    out.push_back({r.axis, hat});
  }
  return out;
}

void add_rate_runs(TestMatrix& m, const std::vector<RateValue>& rates, const std::vector<double>& rate_alpha_deg) {
  if (rates.empty()) return;
  std::vector<double> alphas = rate_alpha_deg.empty() ? m.alpha_deg : rate_alpha_deg;
  for (double& a : alphas) {
    // the matrix's own value, so that a rate run's α equals its static run's exactly
    const auto it =
        std::find_if(m.alpha_deg.begin(), m.alpha_deg.end(), [&](double x) { return std::abs(x - a) < 1e-9; });
    if (it != m.alpha_deg.end()) {
      a = *it;
      continue;
    }
    std::string list;
    for (double x : m.alpha_deg) list += (list.empty() ? "" : ", ") + fmt::format("{}", x);
    throw InputError(ErrorContext{.key = "--rate-alpha",
                                  .value = fmt::format("{}", a),
                                  .expected = "one of the test's angles of attack (--alpha): " + list,
                                  .detail = "a rate derivative is the slope against the static run at the same alpha"});
  }
  double beta = m.beta_deg.front();
  for (double b : m.beta_deg)
    if (std::abs(b) < std::abs(beta)) beta = b;
  for (double a : alphas)
    for (const auto& r : rates) {
      RunPoint p{a, beta, {}};
      p.rate_hat[static_cast<std::size_t>(r.axis)] = r.value;
      if (std::none_of(m.points.begin(), m.points.end(), [&](const RunPoint& o) {
            return o.alpha_deg == p.alpha_deg && o.beta_deg == p.beta_deg && o.rate_hat == p.rate_hat;
          }))
        m.points.push_back(p);
    }
}

TestMatrix make_test_matrix(const std::vector<double>& alpha_deg, const std::vector<double>& beta_deg) {
  if (alpha_deg.empty() || beta_deg.empty())
    throw InputError(ErrorContext{.detail = "a test needs at least one alpha and one beta"});
  for (double b : beta_deg)
    if (std::abs(b) >= 90)
      throw InputError(
          ErrorContext{.key = "--beta", .value = fmt::format("{}", b), .expected = "-90 < beta < 90 degrees"});
  TestMatrix m{alpha_deg, beta_deg, {}};
  for (double b : beta_deg)
    for (double a : alpha_deg) m.points.push_back({a, b, {}});
  return m;
}

TestMatrix parse_test_matrix(const std::string& alpha, const std::string& beta) {
  return make_test_matrix(parse_angle_list(alpha, "--alpha"), parse_angle_list(beta, "--beta"));
}

double TestMatrix::alpha_min() const {
  return *std::min_element(alpha_deg.begin(), alpha_deg.end());
}
double TestMatrix::alpha_max() const {
  return *std::max_element(alpha_deg.begin(), alpha_deg.end());
}
double TestMatrix::beta_min() const {
  return *std::min_element(beta_deg.begin(), beta_deg.end());
}
double TestMatrix::beta_max() const {
  return *std::max_element(beta_deg.begin(), beta_deg.end());
}

std::string run_label(const RunPoint& p) {
  auto fmt_angle = [](double v) {
    const double r1 = std::round(v * 10) / 10;
    if (std::abs(r1 - v) < 1e-9) return fmt::format("{:+06.1f}", v);
    return fmt::format("{:+08.3f}", v);
  };
  std::string label = fmt::format("a{}_b{}", fmt_angle(p.alpha_deg), fmt_angle(p.beta_deg));
  for (std::size_t k = 0; k < 3; ++k) {
    const double v = p.rate_hat[k];
    if (v == 0) continue;
    const double r3 = std::round(v * 1000) / 1000;
    label += std::abs(r3 - v) < 1e-12 ? fmt::format("_{}{:+.3f}", "pqr"[k], v) : fmt::format("_{}{:+.6f}", "pqr"[k], v);
  }
  return label;
}

}  // namespace fast::aero
