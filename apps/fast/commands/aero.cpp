// `fast aero`: wind-tunnel tests of a manikin with the flow solver — create, run, show, list,
// delete, import — and the fit that writes the dynamics module's aero model. Thin: parse, call the
// aero library, print.

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "aero/aero_test.hpp"
#include "aero/batch.hpp"
#include "aero/coefficients.hpp"
#include "aero/fit_plots.hpp"
#include "command.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/signals.hpp"

namespace {

using namespace fast::aero;

// The solver: --solver, else the fast-flow beside this fast executable, else fast-flow from PATH.
std::filesystem::path default_solver() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto beside = self.parent_path() / "fast-flow";
    if (std::filesystem::exists(beside)) return beside;
  }
  return "fast-flow";
}

std::string fmt_value(double v, int prec = 4) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, prec) : "-";
}

// --backend and the Slurm options of `fast aero test run`.
void add_slurm_options(CLI::App* c, const std::shared_ptr<std::string>& backend,
                       const std::shared_ptr<BatchOptions>& o) {
  c->add_option("--backend", *backend,
                "Where the runs go: local (child processes), slurm (sbatch here), ssh (processes on --host), "
                "ssh+slurm (sbatch on --host)")
      ->check(CLI::IsMember({"local", "slurm", "ssh", "ssh+slurm"}))
      ->capture_default_str();
  c->add_option("--host", o->host, "ssh destination for the ssh back ends ([user@]host or an ssh_config alias)");
  c->add_option("--remote-dir", o->remote_dir, "Folder on the host for the run folders")->capture_default_str();
  c->add_option("--remote-fast", o->remote_program, "The solver on the host (default: fast-flow in its PATH)");
  c->add_option("--partition", o->partition, "Slurm partition");
  c->add_option("--account", o->account, "Slurm account");
  c->add_option("--time", o->time_limit, "Slurm time limit per job, [D-]HH:MM:SS (requeued from its checkpoint)");
  c->add_option("--ranks", o->ranks, "MPI ranks per run (local and ssh: through --mpiexec; Slurm: srun)")
      ->capture_default_str();
  c->add_option("--mpiexec", o->mpiexec, "The MPI launcher with its options, e.g. \"mpirun --oversubscribe\"")
      ->capture_default_str();
  c->add_option("--max-jobs", o->max_jobs, "Slurm jobs queued or running at once")->capture_default_str();
  c->add_option("--sbatch-arg", o->sbatch_args, "A further sbatch option (repeatable), e.g. --qos=long");
}

std::unique_ptr<Executor> make_executor(const std::string& backend, const RunOptions& run, BatchOptions batch) {
  if (backend == "local") {
    if (batch.detach) throw fast::InputError("--detach needs a batch back end (--backend slurm, ssh or ssh+slurm)");
    if (!batch.host.empty()) throw fast::InputError("--host needs --backend ssh or ssh+slurm");
    SolverCommand solver = run.solver;
    solver.ranks = batch.ranks;
    solver.mpiexec = split_mpiexec(batch.mpiexec, "--mpiexec");
    return std::make_unique<LocalExecutor>(solver, run.jobs);
  }
  const bool remote = backend != "slurm";
  if (remote && batch.host.empty())
    throw fast::InputError(fast::ErrorContext{.key = "--host", .expected = "the machine for --backend " + backend});
  if (!remote && !batch.host.empty()) throw fast::InputError("--host needs --backend ssh or ssh+slurm");
  batch.scheduler = backend != "ssh";
  batch.threads = run.threads;
  return std::make_unique<BatchExecutor>(run.solver, batch);
}

// The options not given on the command line from the workspace's fast.toml [run] (beside the database).
void apply_workspace_defaults(const CLI::App* c, const std::filesystem::path& db, std::string& backend, RunOptions& run,
                              BatchOptions& batch) {
  const RunDefaults d = read_run_defaults(std::filesystem::absolute(db).parent_path() / "fast.toml");
  const auto unset = [&](const char* option) { return c->count(option) == 0; };
  if (unset("--backend")) backend = d.backend;
  if (unset("--jobs")) run.jobs = d.jobs;
  if (unset("--threads")) run.threads = d.threads;
  if (unset("--partition")) batch.partition = d.batch.partition;
  if (unset("--account")) batch.account = d.batch.account;
  if (unset("--time")) batch.time_limit = d.batch.time_limit;
  if (unset("--ranks")) batch.ranks = d.batch.ranks;
  if (unset("--max-jobs")) batch.max_jobs = d.batch.max_jobs;
  if (unset("--sbatch-arg")) batch.sbatch_args = d.batch.sbatch_args;
  if (unset("--host")) batch.host = d.batch.host;
  if (unset("--remote-dir")) batch.remote_dir = d.batch.remote_dir;
  if (unset("--remote-fast")) batch.remote_program = d.batch.remote_program;
  if (unset("--mpiexec")) batch.mpiexec = d.batch.mpiexec;
  batch.grace_s = d.batch.grace_s;
}

// The batch back end holding a test's running runs (from their stored handles), for status, wait
// and cancel; nullopt when no run is a batch job.
std::optional<BatchOptions> backend_of(const std::filesystem::path& db, const std::string& name) {
  for (const auto& r : load_test(db, name).runs)
    if (r.status == RunStatus::running)
      if (const auto h = parse_batch_handle(r.job)) return options_for_handle(*h);
  return std::nullopt;
}

// The end of `run` and `wait`: one summary line; failures and leftovers as a non-zero exit.
void finish_run(const std::string& name, const TestRunReport& r, bool detach) {
  std::printf(
      "test %s: %d run(s) done, %d failed, %d interrupted, %d not started; %d already complete, %d failed before\n",
      name.c_str(), r.summary.succeeded, r.summary.failed, r.summary.interrupted, r.summary.not_started, r.skipped_done,
      r.skipped_failed);
  if (r.summary.detached > 0)
    std::printf("test %s: %d batch job(s) %s; `fast aero test status %s` or `wait %s`\n", name.c_str(),
                r.summary.detached, detach ? "submitted" : "go on in the cluster", name.c_str(), name.c_str());
  const int remaining = r.summary.interrupted + r.summary.not_started;
  if (r.summary.failed > 0)
    throw fast::RuntimeError(
        fmt::format("{} run(s) of test {} failed (fast aero test show {})", r.summary.failed, name, name));
  if (detach) return;
  // stopped (Ctrl-C) with runs left: not a success; 130 after SIGINT
  if (remaining > 0 || r.summary.detached > 0)
    throw fast::cli::Exit{
        fast::stop_requested() ? fast::interrupted_exit_code() : 1,
        fmt::format("interrupted: {} run(s) of test {} remain ({} interrupted, {} not started{}); run `fast aero test "
                    "run {}` again to continue",
                    remaining + r.summary.detached, name, r.summary.interrupted, r.summary.not_started,
                    r.summary.detached ? fmt::format(", {} still in the cluster", r.summary.detached) : "", name)};
}

// One line per run: status, batch job and its Slurm state, attempts, reason.
void print_status(const std::filesystem::path& db, const std::string& name) {
  const AeroTest t = load_test(db, name);
  int done = 0, failed = 0, running = 0, pending = 0;
  std::printf("%-24s %-8s %-14s %-28s %s\n", "run", "status", "job", "job state", "attempts, reason");
  for (const auto& r : t.runs) {
    done += r.status == RunStatus::done;
    failed += r.status == RunStatus::failed;
    running += r.status == RunStatus::running;
    pending += r.status == RunStatus::pending;
    std::string state;
    if (r.status == RunStatus::running)
      if (const auto h = parse_batch_handle(r.job)) state = batch_job_state(*h);
    std::printf("%-24s %-8s %-14s %-28s %d%s%s\n", r.label.c_str(), to_string(r.status),
                r.job.empty() ? "-" : r.job.c_str(), state.empty() ? "-" : state.c_str(), r.attempts,
                r.reason.empty() ? "" : ", ", r.reason.c_str());
  }
  std::printf("test %s: %zu runs: %d done, %d running, %d pending, %d failed\n", name.c_str(), t.runs.size(), done,
              running, pending, failed);
}

void print_show(const nlohmann::json& j) {
  std::printf("test %s: manikin %s, %zu runs, V = %s m/s, Re = %s, rho = %s kg/m3, nu = %s m2/s\n",
              j["name"].get<std::string>().c_str(), j["manikin"].get<std::string>().c_str(), j["runs"].size(),
              fmt_value(j["airspeed_m_s"]).c_str(), fmt_value(j["reynolds"]).c_str(),
              fmt_value(j["density_kg_m3"]).c_str(), fmt_value(j["viscosity_m2_s"]).c_str());
  const auto& g = j["geometry"];
  std::printf("  reference alpha %s deg, beta %s deg; body length %s m; grid ~%lld cells; folder %s\n",
              fmt_value(j["alpha_ref_deg"]).c_str(), fmt_value(j["beta_ref_deg"]).c_str(),
              fmt_value(g["body_length_m"]).c_str(), g["estimated_cells"].get<long long>(),
              j["folder"].get<std::string>().c_str());
  std::printf("  %-24s %7s %7s %-8s %9s %9s %9s %9s %9s %9s\n", "run", "alpha", "beta", "status", "CX", "CZ", "Cm",
              "CL", "CD", "+-CD");
  for (const auto& r : j["runs"]) {
    std::string cx = "-", cz = "-", cm = "-", cl = "-", cd = "-", se = "-";
    if (r.contains("coefficients")) {
      const auto& c = r["coefficients"];
      auto v = [&](const char* k) {
        return c[k]["mean"].is_null() ? std::string("-") : fmt_value(c[k]["mean"].get<double>());
      };
      cx = v("CX");
      cz = v("CZ");
      cm = v("Cm");
      cl = v("CL");
      cd = v("CD");
      se = c["CD"]["standard_error"].is_null() ? "-" : fmt_value(c["CD"]["standard_error"].get<double>(), 2);
    }
    std::printf("  %-24s %7.2f %7.2f %-8s %9s %9s %9s %9s %9s %9s\n", r["label"].get<std::string>().c_str(),
                r["alpha_deg"].get<double>(), r["beta_deg"].get<double>(), r["status"].get<std::string>().c_str(),
                cx.c_str(), cz.c_str(), cm.c_str(), cl.c_str(), cd.c_str(), se.c_str());
    if (!r["reason"].get<std::string>().empty()) std::printf("      %s\n", r["reason"].get<std::string>().c_str());
  }
  for (const auto& f : j["fits"])
    std::printf(
        "  fit %-4s order %d (%s in beta): R2 %s, RMSE %s, LOO RMSE %s, %lld runs\n",
        f["coefficient"].get<std::string>().c_str(), f["order"].get<int>(), f["symmetry"].get<std::string>().c_str(),
        f["r_squared"].is_null() ? "-" : fmt_value(f["r_squared"].get<double>(), 6).c_str(),
        f["rmse"].is_null() ? "-" : fmt_value(f["rmse"].get<double>()).c_str(),
        f["loo_rmse"].is_null() ? "-" : fmt_value(f["loo_rmse"].get<double>()).c_str(), f["samples"].get<long long>());
}

void setup(CLI::App& root) {
  auto* aero = root.add_subcommand(
      "aero", "Wind-tunnel tests with the flow solver: runs over alpha and beta, coefficients, fits");
  aero->require_subcommand(1);
  auto* test = aero->add_subcommand("test", "Create, run, show, list, delete or re-import a test");
  test->require_subcommand(1);

  // create
  {
    auto spec = std::make_shared<TestSpec>();
    auto re = std::make_shared<double>(0), nu = std::make_shared<double>(0), aref = std::make_shared<double>(NAN),
         bref = std::make_shared<double>(NAN);
    auto* c = test->add_subcommand("create",
                                   "Create a test: the run matrix, placement in the grid and one case folder per run");
    c->add_option("NAME", spec->name, "Test name")->required();
    c->add_option("--manikin", spec->manikin, "Saved manikin name, or a configuration file (.toml, docs/aero.md)")
        ->required();
    c->add_option("--alpha", spec->alpha, "Angles of attack, deg: list \"-5,0,5\" or range \"60:120:10\"")
        ->capture_default_str();
    c->add_option("--beta", spec->beta, "Sideslip angles, deg: list or range")->capture_default_str();
    c->add_option("--rates", spec->rates,
                  "Rate runs, non-dimensional body rates p^=pb/2V, q^=qc/2V, r^=rb/2V: \"q=-0.05,0.05;p=-0.05,0.05\" "
                  "(one run per value, at every --rate-alpha and the beta nearest 0)");
    c->add_option("--rates-rad-s", spec->rates_rad_s,
                  "Rate runs with the body rates in rad/s, same syntax: \"q=-0.5,0.5\" (converted with c, b and V)");
    c->add_option("--rate-alpha", spec->rate_alpha,
                  "Angles of attack of the rate runs, deg, each one of --alpha (default: every --alpha)");
    c->add_option("--speed", spec->airspeed_m_s, "Airspeed, m/s")->capture_default_str();
    c->add_option("--re", *re, "Reynolds number V c / nu (c = reference length); sets the viscosity");
    c->add_option("--nu", *nu, "Kinematic viscosity, m2/s (default 1.5e-5 unless --re)");
    c->add_option("--density", spec->density_kg_m3, "Air density, kg/m3")->capture_default_str();
    c->add_option("--grid", spec->grid, "coarse (16), medium (32), fine (64), or cells per body length")
        ->capture_default_str();
    c->add_option("--alpha-ref", *aref, "Reference angle of attack of the grid, deg (default: middle of the range)");
    c->add_option("--beta-ref", *bref, "Reference sideslip of the grid, deg (default: middle of the range)");
    c->add_option("--flow-lengths", spec->flow.flow_lengths,
                  "Run length in body lengths travelled by the flow (end time D/V times this)")
        ->capture_default_str();
    c->add_option("--sgs", spec->flow.sgs_model, "Subgrid model: vreman, dynamic-vreman, none")->capture_default_str();
    c->add_option("--immersed", spec->flow.immersed_method,
                  "Immersed-boundary method: stair_step (whole cells) or sharp (sharp interface)")
        ->check(CLI::IsMember({"stair_step", "sharp"}))
        ->capture_default_str();
    c->add_option("--inflow-fraction", spec->placement.inflow_fraction,
                  "Body centre at this fraction of the domain length from the inflow")
        ->capture_default_str();
    c->add_option("--max-inflow-angle", spec->placement.max_inflow_angle_deg,
                  "Largest angle between a run's inflow and the grid axis, deg")
        ->capture_default_str();
    c->add_option("--average-from", spec->averaging.start_time_s,
                  "Start of the averaging window, s of solver time (default: MSER-5)");
    c->add_option("--folder", spec->folder, "Test folder (default: aero/NAME beside the database)");
    c->callback([=] {
      TestSpec s = *spec;
      if (*re > 0) s.reynolds = *re;
      if (*nu > 0) s.viscosity_m2_s = *nu;
      if (std::isfinite(*aref)) s.alpha_ref_deg = *aref;
      if (std::isfinite(*bref)) s.beta_ref_deg = *bref;
      const AeroTest t = create_test(fast::cli::global_options().db, s);
      std::printf("created test %s: %zu runs in %s\n", t.record.name.c_str(), t.runs.size(), t.record.folder.c_str());
      std::printf("  grid ~%lld cells (%lld x %d x %d), body length %.3g m; run it with: fast aero test run %s\n",
                  t.geometry.estimated_cells(), static_cast<long long>(t.geometry.grid[0].estimated_cells),
                  t.geometry.grid[1].estimated_cells, t.geometry.grid[2].estimated_cells, t.geometry.body_length,
                  t.record.name.c_str());
    });
  }
  // run, wait, status, cancel
  {
    auto name = std::make_shared<std::string>();
    auto o = std::make_shared<RunOptions>();
    auto solver = std::make_shared<std::string>();
    auto backend = std::make_shared<std::string>("local");
    auto slurm = std::make_shared<BatchOptions>();
    auto* c = test->add_subcommand("run", "Run the pending runs of a test (resumable; Ctrl-C stops cleanly)");
    c->add_option("NAME", *name, "Test name")->required();
    c->add_option("--jobs", o->jobs, "Concurrent runs (local back end)")->capture_default_str();
    c->add_option("--threads", o->threads, "Solver threads per run (per rank with Slurm)")->capture_default_str();
    c->add_flag("--rerun-failed", o->rerun_failed, "Run failed runs again");
    c->add_option("--solver", *solver, "Flow solver executable (default: fast-flow beside fast, else from PATH)");
    add_slurm_options(c, backend, slurm);
    c->add_flag("--detach", slurm->detach, "Slurm: submit every run and return; `status`/`wait` pick them up");
    c->callback([=] {
      RunOptions opt = *o;
      BatchOptions batch = *slurm;
      std::string chosen = *backend;
      apply_workspace_defaults(c, fast::cli::global_options().db, chosen, opt, batch);
      opt.solver.program = solver->empty() ? default_solver() : std::filesystem::path(*solver);
      std::unique_ptr<Executor> ex = make_executor(chosen, opt, batch);
      opt.executor = ex.get();
      finish_run(*name, run_test(fast::cli::global_options().db, *name, opt), slurm->detach);
    });
  }
  {
    auto name = std::make_shared<std::string>();
    auto* c = test->add_subcommand(
        "wait", "Wait for the batch jobs of a test (submitted by an earlier `run`) and import their results");
    c->add_option("NAME", *name, "Test name")->required();
    c->callback([=] {
      const auto db = fast::cli::global_options().db;
      const auto so = backend_of(db, *name);
      if (!so) {
        std::printf("test %s: no batch job to wait for\n", name->c_str());
        return;
      }
      RunOptions opt;
      opt.adopt_only = true;
      BatchExecutor ex({.program = default_solver()}, *so);
      opt.executor = &ex;
      finish_run(*name, run_test(db, *name, opt), false);
    });
  }
  {
    auto name = std::make_shared<std::string>();
    auto* c = test->add_subcommand(
        "status", "State of every run of a test; imports the batch jobs that have ended since the last look");
    c->add_option("NAME", *name, "Test name")->required();
    c->callback([=] {
      const auto db = fast::cli::global_options().db;
      if (auto found = backend_of(db, *name)) {
        BatchOptions so = *found;
        so.poll_s = 0;
        RunOptions opt;
        opt.adopt_only = true;
        opt.runner.poll_s = 0.05;
        BatchExecutor ex({.program = default_solver()}, so);
        opt.executor = &ex;
        opt.runner.look_once = true;
        try {
          run_test(db, *name, opt);
        } catch (const fast::RuntimeError& e) {
          fast::log::warn("{}", e.what());  // a runner holds the test: report without importing
        }
      }
      print_status(db, *name);
    });
  }
  {
    auto name = std::make_shared<std::string>();
    auto* c = test->add_subcommand("cancel", "Stop the batch jobs of a test (they checkpoint; `run` resumes them)");
    c->add_option("NAME", *name, "Test name")->required();
    c->callback([=] {
      const auto db = fast::cli::global_options().db;
      std::vector<BatchHandle> jobs;
      for (const auto& r : load_test(db, *name).runs)
        if (r.status == RunStatus::running)
          if (const auto h = parse_batch_handle(r.job)) jobs.push_back(*h);
      if (jobs.empty()) {
        std::printf("test %s: no batch job to cancel\n", name->c_str());
        return;
      }
      cancel_batch_jobs(jobs);
      std::printf("test %s: asked %zu %s job(s) to stop; `fast aero test wait %s` records them\n", name->c_str(),
                  jobs.size(), jobs.front().backend.c_str(), name->c_str());
    });
  }
  // show
  {
    auto name = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    auto* c = test->add_subcommand("show", "Show a test: configuration, grid, runs with status and coefficients, fits");
    c->add_option("NAME", *name, "Test name")->required();
    c->add_flag("--json", *json, "Print JSON");
    c->callback([=] {
      const auto j = test_json(fast::cli::global_options().db, *name);
      if (*json)
        std::printf("%s\n", j.dump(2).c_str());
      else
        print_show(j);
    });
  }
  // list
  {
    auto* c = test->add_subcommand("list", "List the tests of the workspace");
    c->callback([] {
      const auto db = fast::cli::global_options().db;
      const auto tests = list_tests(db);
      if (tests.empty()) std::printf("no aero tests in %s\n", db.c_str());
      for (const auto& t : tests) {
        const auto runs = load_test(db, t.name).runs;
        int done = 0, failed = 0;
        for (const auto& r : runs) {
          done += r.status == RunStatus::done;
          failed += r.status == RunStatus::failed;
        }
        std::printf("%-24s manikin %-16s %3zu runs: %3d done, %2d failed  alpha %s..%s deg  V %g m/s  %s\n",
                    t.name.c_str(), t.manikin.c_str(), runs.size(), done, failed,
                    fmt_value(*std::min_element(t.alpha_deg.begin(), t.alpha_deg.end())).c_str(),
                    fmt_value(*std::max_element(t.alpha_deg.begin(), t.alpha_deg.end())).c_str(), t.airspeed_m_s,
                    t.created_at.c_str());
      }
    });
  }
  // delete
  {
    auto name = std::make_shared<std::string>();
    auto keep = std::make_shared<bool>(false);
    auto* c = test->add_subcommand("delete", "Delete a test, its runs, results and fits (and its folder)");
    c->add_option("NAME", *name, "Test name")->required();
    c->add_flag("--keep-files", *keep, "Keep the test folder on disk");
    c->callback([=] {
      delete_test(fast::cli::global_options().db, *name, !*keep);
      std::printf("deleted test %s\n", name->c_str());
    });
  }
  // import
  {
    auto name = std::make_shared<std::string>();
    auto from = std::make_shared<double>(NAN);
    auto* c = test->add_subcommand(
        "import", "Re-import the results of the complete runs (idempotent), optionally with another averaging start");
    c->add_option("NAME", *name, "Test name")->required();
    c->add_option("--average-from", *from,
                  "Start of the averaging window, s of solver time (default: the test's setting)");
    c->callback([=] {
      std::optional<AveragingOptions> o;
      if (std::isfinite(*from)) {
        o = AveragingOptions{};
        o->start_time_s = *from;
      }
      const int n = import_results(fast::cli::global_options().db, *name, o);
      std::printf("test %s: %d result(s) changed\n", name->c_str(), n);
    });
  }
  // fit
  {
    auto name = std::make_shared<std::string>();
    auto s = std::make_shared<FitSettings>();
    auto no_sym = std::make_shared<bool>(false);
    auto center = std::make_shared<double>(NAN), altitude = std::make_shared<double>(NAN),
         density = std::make_shared<double>(NAN);
    auto out = std::make_shared<std::string>();
    auto plot_file = std::make_shared<std::string>();
    auto* c =
        aero->add_subcommand("fit", "Fit polynomials in alpha and beta to a test's coefficients; write the aero model");
    c->add_option("NAME", *name, "Test name")->required();
    c->add_option("--order", s->order, "Total polynomial order in (alpha - alpha_center) and beta")
        ->capture_default_str();
    c->add_flag("--no-symmetry", *no_sym, "Do not impose even (CX, CZ, Cm) / odd (CY, Cl, Cn) symmetry in beta");
    c->add_flag("--weighted", s->weighted, "Weight runs by 1/standard error^2");
    c->add_option("--alpha-center", *center,
                  "alpha_center of the polynomials, deg (default: the test's reference alpha)");
    c->add_option("--altitude", *altitude, "[condition] altitude_m of the model, m (default 0)");
    c->add_option("--model-density", *density, "[condition] density_kg_m3 of the model instead of an altitude, kg/m3");
    c->add_option("-o,--output", *out, "Aero model file to write (TOML, the dynamics module's format)");
    c->add_option("--plot", *plot_file, "SVG picture of the coefficients with ±2 SE error bars and the fits");
    c->callback([=] {
      FitSettings fs = *s;
      fs.symmetry = !*no_sym;
      if (std::isfinite(*center)) fs.alpha_center_deg = *center;
      const FitSet f = fit_test(fast::cli::global_options().db, *name, fs);
      std::printf("fits of test %s (alpha_center %g deg):\n", name->c_str(), f.alpha_center_deg);
      for (const auto& p : f.fits) {
        std::printf("  %-4s %zu terms, R2 %s, RMSE %s, LOO RMSE %s:", p.name.c_str(), p.terms.size(),
                    fmt_value(p.r_squared, 6).c_str(), fmt_value(p.rmse).c_str(), fmt_value(p.loo_rmse).c_str());
        for (const auto& t : p.terms)
          std::printf(" [%d,%d] %s+-%s", t.alpha_power, t.beta_power, fmt_value(t.coefficient).c_str(),
                      fmt_value(t.standard_error, 2).c_str());
        std::printf("\n");
      }
      if (!f.rates.empty()) {
        const auto trim = f.trim_alpha_deg();
        std::printf("rate derivatives (body axes, about the cg; per p^=pb/2V, q^=qc/2V, r^=rb/2V; beta %g deg):\n",
                    f.rate_beta_deg);
        for (const auto& r : f.rates) {
          std::printf("  %-4s", r.key.c_str());
          for (std::size_t k = 0; k < r.alpha_deg.size(); ++k)
            std::printf(" alpha %s: %s+-%s", fmt_value(r.alpha_deg[k]).c_str(), fmt_value(r.at_alpha[k].slope).c_str(),
                        fmt_value(r.at_alpha[k].standard_error, 2).c_str());
          if (trim) std::printf("; at trim %s: %s", fmt_value(*trim).c_str(), fmt_value(r.at(*trim).slope).c_str());
          std::printf("\n");
        }
      }
      if (!out->empty()) {
        ModelExportOptions mo;
        if (std::isfinite(*altitude)) mo.altitude_m = *altitude;
        if (std::isfinite(*density)) mo.density_kg_m3 = *density;
        write_aero_model(*out, f, mo);
        std::printf("wrote %s (read it with: fast dynamics %s)\n", out->c_str(), out->c_str());
      }
      if (!plot_file->empty()) {
        write_fit_plots(*plot_file, load_results(fast::cli::global_options().db, *name), f);
        std::printf("wrote %s\n", plot_file->c_str());
      }
    });
  }
}

const bool registered = fast::cli::register_command({"aero", 40, &setup});

}  // namespace
