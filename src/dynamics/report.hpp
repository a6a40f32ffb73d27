#pragma once
// Human-readable tables (in the spirit of AVL's stability output) and JSON of a dynamics analysis.
//
// Tables: SI by default; UnitSystem::us prints lengths in ft, masses in slug, speeds in ft/s and
// converts the velocity rows/columns of the state matrices (A_us = D A D^-1, D = 1/0.3048 on u, v,
// w), so they compare with publications in US units; eigenvalues do not change.
// JSON is always SI (the key names carry the units):
//   trim: [{alpha_deg, beta_deg, V0_m_s, gamma_deg, theta_deg, phi_deg, statically_stable, ...}],
//   longitudinal / lateral / coupled: {states, A, eigenvalues: [{re, im}], modes: [{name,
//   eigenvalue: {re, im}, wn_rad_s, zeta, period_s, t_half_s, t_double_s, eigenvector}]}
//   (null where a quantity is not defined).

#include <nlohmann/json.hpp>
#include <string>

#include "dynamics/analysis.hpp"
#include "dynamics/modal.hpp"
#include "dynamics/root_locus.hpp"

namespace fast::dynamics {

enum class UnitSystem { si, us };
UnitSystem unit_system(const std::string& name);  // "si" or "us"; InputError otherwise

std::string format_report(const DynamicsAnalysis& a, UnitSystem units);
// Modes of one state matrix: the matrix, the modes table, the eigenvectors.
// units_known false: the states' units are whatever the matrix was given in (not printed).
std::string format_modes(const ModalAnalysis& m, UnitSystem units, const std::string& title, bool units_known = true);
std::string format_root_locus(const RootLocus& locus);
// The modes of `with_rates` (the model's [rates]) next to those of `paper` (the same trim with the
// paper-style estimate, with_paper_rate_estimate): eigenvalue and ζ of each, one line per mode.
std::string format_rate_comparison(const DynamicsAnalysis& with_rates, const DynamicsAnalysis& paper);

nlohmann::json modes_json(const ModalAnalysis& m);
nlohmann::json analysis_json(const DynamicsAnalysis& a);
nlohmann::json root_locus_json(const RootLocus& locus);

}  // namespace fast::dynamics
