// `fast report TEST [TEST...] [-o DIR]` and `fast demo [-o DIR]`: the report of an aerodynamic test
// (or a side-by-side comparison of several) and the end-to-end job. Thin: parse, call src/report, print.

#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/signals.hpp"
#include "report/demo.hpp"
#include "report/test_report.hpp"

namespace {

// The solver: the fast-flow beside this fast executable, else fast-flow from PATH.
std::filesystem::path solver_beside_fast() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && std::filesystem::exists(self.parent_path() / "fast-flow")) return self.parent_path() / "fast-flow";
  return "fast-flow";
}

void setup_report(CLI::App& root) {
  auto* c =
      root.add_subcommand("report",
                          "HTML report of an aerodynamic test: configuration picture, coefficients with fits, trim, "
                          "terminal velocity, modes, root locus, histories; several tests: a side-by-side comparison");
  auto tests = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto opts = std::make_shared<fast::report::ReportOptions>();
  c->add_option("tests", *tests, "Test name(s) of the workspace database (two or more: comparison)")->required();
  c->add_option("-o,--output", *out, "Output folder (default <TEST>-report, or comparison-report)");
  c->add_option("--order", opts->fit_order, "Polynomial order of the coefficient fits")
      ->capture_default_str()
      ->check(CLI::Range(1, 4));
  c->add_option("--locus-param", opts->locus_parameter, "Root-locus parameter (a key of [rates], e.g. Mq_per_s in 1/s)")
      ->capture_default_str();
  c->add_option("--locus-from", opts->locus_from, "Root-locus start value, in the parameter's unit")
      ->capture_default_str();
  c->add_option("--locus-to", opts->locus_to, "Root-locus end value, in the parameter's unit")->capture_default_str();
  c->callback([tests, out, opts] {
    const auto& db = fast::cli::global_options().db;
    fast::report::ReportOptions o = *opts;
    if (tests->size() == 1) {
      o.out_dir = out->empty() ? std::filesystem::path((*tests)[0] + "-report") : std::filesystem::path(*out);
      auto r = fast::report::write_test_report(db, (*tests)[0], o);
      for (const auto& n : r.notes) fast::log::warn("{}", n);
      std::printf("%s\n", r.html.string().c_str());
    } else {
      o.out_dir = out->empty() ? std::filesystem::path("comparison-report") : std::filesystem::path(*out);
      std::printf("%s\n", fast::report::write_comparison_report(db, *tests, o).string().c_str());
    }
  });
}

void setup_demo(CLI::App& root) {
  auto* c =
      root.add_subcommand("demo",
                          "The end-to-end job: a 50th-percentile male manikin (box pose, parachute container) -> CFD "
                          "test over alpha -> fitted coefficients -> trim, terminal velocity, modes -> report "
                          "(about 6 minutes on 2 cores; rerun to resume)");
  auto o = std::make_shared<fast::report::DemoOptions>();
  auto out = std::make_shared<std::string>("demo-out");
  c->add_option("-o,--output", *out, "Output folder (its own database fast.db, the test, the report, summary.json)")
      ->capture_default_str();
  c->add_option("--alpha", o->alpha, "Angles of attack, deg (list a,b,c or range start:stop:step)")
      ->capture_default_str();
  c->add_option("--grid", o->grid, "Grid level (coarse, medium, fine) or cells per body length")->capture_default_str();
  c->add_option("--speed", o->airspeed_m_s, "Airspeed, m/s")->capture_default_str();
  c->add_option("--re", o->reynolds, "Reynolds number V c / nu (c: reference length)")->capture_default_str();
  c->add_option("--flow-lengths", o->flow_lengths, "Simulated time per run, in body lengths of flow")
      ->capture_default_str();
  c->add_flag("--full", o->full,
              "Add pitch-rate runs (q^ = +-0.05 at alpha 100 and 110 deg): the pitch damping from CFD; 11 runs, "
              "about twice the time");
  c->add_option("--rate-alpha", o->rate_alpha, "With --full: the alpha of the pitch-rate runs, deg (of --alpha)")
      ->capture_default_str();
  c->add_option("--jobs", o->jobs, "Concurrent runs")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--threads", o->threads, "Solver threads per run")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--stature", o->stature_m, "Stature of the manikin, m")->capture_default_str();
  c->add_option("--mass", o->mass_kg, "Body mass of the manikin, kg")->capture_default_str();
  c->callback([o, out] {
    fast::report::DemoOptions d = *o;
    d.out_dir = *out;
    d.solver = solver_beside_fast();
    nlohmann::json s;
    try {
      s = fast::report::run_demo(d);
    } catch (const fast::RuntimeError& e) {
      // stopped by Ctrl-C: every run is complete or resumable, but the demo is not done (130)
      if (fast::stop_requested())
        throw fast::cli::Exit{fast::interrupted_exit_code(), std::string("error: ") + e.what()};
      throw;
    }
    std::printf("%s", fast::report::format_demo_summary(s).c_str());
  });
}

const bool registered_report = fast::cli::register_command({"report", 70, &setup_report});
const bool registered_demo = fast::cli::register_command({"demo", 10, &setup_demo});

}  // namespace
