#include "dynamics/analysis.hpp"

namespace fast::dynamics {

DynamicsAnalysis analyze_model(const AeroModel& model, std::optional<double> alpha0_rad) {
  DynamicsAnalysis a;
  a.model = model;
  a.search = find_trims(model);
  a.selected = select_trim_index(a.search, alpha0_rad);
  const TrimPoint& t = a.search.trims[a.selected];
  a.trim = t;
  a.linear = linearize(model, t);
  const double V0 = t.airspeed_m_s;
  a.longitudinal = analyze(a.linear.longitudinal.A, a.linear.longitudinal.states, ModeFamily::longitudinal, V0);
  a.lateral = analyze(a.linear.lateral.A, a.linear.lateral.states, ModeFamily::lateral, V0);
  a.coupled = analyze(a.linear.coupled.A, a.linear.coupled.states, ModeFamily::coupled, V0);
  return a;
}

AeroModel with_paper_rate_estimate(const AeroModel& model) {
  AeroModel m = model;
  for (auto& d : m.rates) d = {};
  m.rates_alpha_deg.reset();
  m.rates_source = "paper-style estimate: Xq = Zq = 0, Mq = 0 (nominal), no lateral rate derivatives";
  return m;
}

bool has_rate_derivatives(const AeroModel& model) {
  for (const auto& d : model.rates)
    if (d.given && d.value != 0) return true;
  return false;
}

}  // namespace fast::dynamics
