// `fast dynamics`: trim, derivatives, linear models and modes of an aero model; the modes of a given
// state matrix; root loci. Thin: parse, call the dynamics library, print.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "command.hpp"
#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/units.hpp"
#include "dynamics/analysis.hpp"
#include "dynamics/modal.hpp"
#include "dynamics/report.hpp"
#include "dynamics/root_locus.hpp"

namespace {

using namespace fast;
using namespace fast::dynamics;

struct DynamicsArgs {
  std::string model;
  std::string matrix;
  std::string states;
  bool json = false;
  double alpha0_deg = std::nan("");
  std::vector<std::string> sets;
};

struct LocusArgs {
  std::string model;
  std::string param = "Mq_per_s";
  double from = 0, to = -1;
  int steps = 101;
  std::string out = "locus";
  bool json = false;
  double alpha0_deg = std::nan("");
  std::vector<std::string> sets;
};

std::optional<double> alpha0(double deg) {
  return std::isnan(deg) ? std::nullopt : std::optional<double>(units::deg_to_rad(deg));
}

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != ' ')
      cur += c;
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

// The modes of a matrix given as CSV rows.
void run_matrix(const DynamicsArgs& a) {
  const CsvTable t = read_csv(a.matrix);
  const auto n = t.rows.size();
  if (n == 0 || t.rows[0].size() != n)
    throw InputError(ErrorContext{.file = a.matrix,
                                  .expected = "a square matrix (n rows of n comma-separated numbers)",
                                  .detail = fmt::format("{} rows of {} numbers", n, n ? t.rows[0].size() : 0)});
  Eigen::MatrixXd A(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = t.rows[i][j];
  std::vector<std::string> states = split_names(a.states);
  ModeFamily family = ModeFamily::generic;
  if (states.empty()) {
    if (n == 4) {
      states = {"u", "w", "q", "theta"};  // the paper's longitudinal layout
    } else {
      for (std::size_t i = 0; i < n; ++i) states.push_back("x" + std::to_string(i + 1));
    }
  }
  if (states.size() != n)
    throw InputError(ErrorContext{.key = "--states", .value = a.states, .expected = fmt::format("{} names", n)});
  if (states == std::vector<std::string>{"u", "w", "q", "theta"}) family = ModeFamily::longitudinal;
  if (states == std::vector<std::string>{"v", "p", "r", "phi"}) family = ModeFamily::lateral;
  const double V0 = family == ModeFamily::longitudinal ? implied_reference_speed(A) : 1.0;
  const ModalAnalysis m = analyze(A, states, family, V0);
  if (a.json) {
    std::printf("%s\n", modes_json(m).dump(2).c_str());
    return;
  }
  std::printf("%s", format_modes(
                        m, UnitSystem::si,
                        fmt::format("Modes of {} ({} x {}; units as given){}", a.matrix, n, n,
                                    family == ModeFamily::longitudinal ? fmt::format("; implied V0 = {:.4g}", V0) : ""),
                        false)
                        .c_str());
}

void run_model(const DynamicsArgs& a) {
  const UnitSystem units = unit_system(cli::global_options().units);
  const AeroModel model = load_aero_model(Config::from_file(a.model, a.sets));
  const DynamicsAnalysis r = analyze_model(model, alpha0(a.alpha0_deg));
  // a model with rate derivatives (e.g. from CFD rate runs): its modes next to the paper-style estimate's
  std::optional<DynamicsAnalysis> paper;
  if (has_rate_derivatives(model)) paper = analyze_model(with_paper_rate_estimate(model), r.trim.alpha_rad);
  if (a.json) {
    nlohmann::json j = analysis_json(r);
    if (paper)
      j["paper_rate_estimate"] = {{"longitudinal", modes_json(paper->longitudinal)},
                                  {"lateral", modes_json(paper->lateral)}};
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s", format_report(r, units).c_str());
    if (paper) std::printf("%s", format_rate_comparison(r, *paper).c_str());
  }
}

void run_locus(const LocusArgs& a) {
  const Config cfg = Config::from_file(a.model, a.sets);
  const AeroModel model = load_aero_model(cfg);
  const RootLocus L = model_root_locus(model, a.param, a.from, a.to, a.steps, alpha0(a.alpha0_deg));
  const std::filesystem::path dir = a.out;
  write_file_atomic(dir / "locus.csv", root_locus_csv(L));
  plot_root_locus(L, dir / "locus.svg", a.param);
  cfg.write_resolved(dir / "model.resolved.toml");
  if (a.json) {
    std::printf("%s\n", root_locus_json(L).dump(2).c_str());
  } else {
    std::printf("%s", format_root_locus(L).c_str());
    std::printf("  wrote %s, %s\n", (dir / "locus.csv").c_str(), (dir / "locus.svg").c_str());
  }
}

void setup(CLI::App& root) {
  auto* c = root.add_subcommand("dynamics",
                                "Trim, stability derivatives, linear models (body axes) and modes of an aero model\n"
                                "(docs/dynamics.md, docs/aero-model.md); or the modes of a given state matrix");
  auto args = std::make_shared<DynamicsArgs>();
  c->add_option("model", args->model, "Aero model file (TOML, docs/aero-model.md)");
  c->add_option("--matrix", args->matrix,
                "Modal analysis of this state matrix instead (CSV, n rows of n numbers; "
                "units as given, e.g. the paper's matrix in ft and s)");
  c->add_option("--states", args->states, "With --matrix: comma-separated state names (default u,w,q,theta for 4 x 4)");
  c->add_flag("--json", args->json, "Print everything as JSON (SI units; key names carry them)");
  c->add_option("--alpha0", args->alpha0_deg,
                "Linearize the trim nearest this angle of attack, deg "
                "(default: the statically stable trim)");
  c->add_option("--set", args->sets, "Override a model key: section.key=value (TOML value)");

  auto* l = c->add_subcommand("locus",
                              "Root locus: eigenvalues as one model parameter varies, with the values where a\n"
                              "mode crosses the imaginary axis; writes DIR/locus.csv and DIR/locus.svg");
  auto largs = std::make_shared<LocusArgs>();
  l->add_option("model", largs->model, "Aero model file (TOML)")->required();
  l->add_option("--param", largs->param,
                "Parameter: a [rates] key (Mq_per_s 1/s, Cmq, Lp_per_s 1/s, ...), altitude_m (m), "
                "density_kg_m3, mass_kg (kg), gravity_m_s2, Ixx_kg_m2 .. Ixz_kg_m2 (kg m^2), "
                "delta_<C>_alpha_per_rad / delta_<C>_beta_per_rad (1/rad)")
      ->capture_default_str();
  l->add_option("--from", largs->from, "First value of the parameter (its unit)")->capture_default_str();
  l->add_option("--to", largs->to, "Last value of the parameter (its unit)")->capture_default_str();
  l->add_option("--steps", largs->steps, "Number of values, >= 2")->capture_default_str();
  l->add_option("-o,--output", largs->out, "Output folder")->capture_default_str();
  l->add_flag("--json", largs->json, "Print the crossings as JSON");
  l->add_option("--alpha0", largs->alpha0_deg, "Follow the trim nearest this angle of attack, deg");
  l->add_option("--set", largs->sets, "Override a model key: section.key=value");
  l->callback([largs] { run_locus(*largs); });

  c->callback([c, l, args] {
    if (l->parsed()) return;
    if (!args->matrix.empty()) {
      if (!args->model.empty())
        throw InputError(ErrorContext{.key = "--matrix", .detail = "give either a model file or --matrix, not both"});
      run_matrix(*args);
      return;
    }
    if (args->model.empty())
      throw InputError(
          ErrorContext{.key = "dynamics", .expected = "a model file (fast dynamics MODEL.toml) or --matrix A.csv"});
    run_model(*args);
  });
}

const bool registered = fast::cli::register_command({"dynamics", 30, &setup});

}  // namespace
