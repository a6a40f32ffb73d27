#pragma once
// The whole small-perturbation analysis of an aero model in one call (what `fast dynamics` prints):
// trim search, the selected trim, linear models (analytic blocks and coupled Jacobian) and the
// modes of each.
//
//   AeroModel m = load_aero_model_file("model.toml");
//   DynamicsAnalysis a = analyze_model(m);            // or analyze_model(m, deg_to_rad(113))
//   a.longitudinal.modes[0].name, a.linear.longitudinal.A, a.trim.airspeed_m_s ...

#include <optional>

#include "dynamics/aero_model.hpp"
#include "dynamics/linear_model.hpp"
#include "dynamics/modal.hpp"
#include "dynamics/trim.hpp"

namespace fast::dynamics {

struct DynamicsAnalysis {
  AeroModel model;
  TrimSearch search;
  std::size_t selected = 0;  // index of the linearized trim in search.trims
  TrimPoint trim;
  LinearModel linear;
  ModalAnalysis longitudinal, lateral, coupled;
};

// InputError (with the C_m values seen) when the model has no trim in its range.
DynamicsAnalysis analyze_model(const AeroModel& model, std::optional<double> alpha0_rad = std::nullopt);

// The model with the paper-style rate estimate instead of its [rates] (paper sec. VI.D: X_q ≈ Z_q ≈ 0,
// M_q = 0 nominal, to be adjusted; no lateral rate derivatives): every rate derivative zero, what an
// aero model of static CFD runs carries.
AeroModel with_paper_rate_estimate(const AeroModel& model);
// True when the model gives any rate derivative.
bool has_rate_derivatives(const AeroModel& model);

}  // namespace fast::dynamics
