#include "aero/aero_test.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "aero/coefficients.hpp"
#include "aero/results_import.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/file_lock.hpp"
#include "core/log.hpp"
#include "core/signals.hpp"
#include "core/version.hpp"
#include "dynamics/aero_model.hpp"

namespace fast::aero {

namespace {

constexpr double deg = std::numbers::pi / 180.0;

std::filesystem::path workspace_dir(const std::filesystem::path& database) {
  auto p = std::filesystem::absolute(database).parent_path();
  return p.empty() ? std::filesystem::current_path() : p;
}

nlohmann::json settings_to_json(const TestSpec& s) {
  nlohmann::json j;
  const auto& p = s.placement;
  j["placement"] = {{"inflow_fraction", p.inflow_fraction},
                    {"domain_length", p.domain_length},
                    {"domain_width", p.domain_width},
                    {"domain_height", p.domain_height},
                    {"cells_per_length", p.cells_per_length},
                    {"refine_margin", p.refine_margin},
                    {"growth", p.growth},
                    {"max_spacing_factor", p.max_spacing_factor},
                    {"max_inflow_angle_deg", p.max_inflow_angle_deg}};
  j["flow"] = {{"flow_lengths", s.flow.flow_lengths},
               {"cfl", s.flow.cfl},
               {"sgs_model", s.flow.sgs_model},
               {"immersed_method", s.flow.immersed_method},
               {"output_interval_lengths", s.flow.output_interval_lengths}};
  j["averaging"] = {{"mser_batch", s.averaging.mser_batch}, {"batches", s.averaging.batches}};
  if (s.averaging.start_time_s) j["averaging"]["start_time_s"] = *s.averaging.start_time_s;
  j["grid_level"] = s.grid;
  if (!s.rates.empty() || !s.rates_rad_s.empty())
    j["rates"] = {{"rates", s.rates}, {"rates_rad_s", s.rates_rad_s}, {"rate_alpha", s.rate_alpha}};
  return j;
}

struct StoredSettings {
  PlacementOptions placement;
  FlowRunSettings flow;
  AveragingOptions averaging;
};

StoredSettings settings_from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  StoredSettings s;
  const auto& p = j.at("placement");
  s.placement.inflow_fraction = p.at("inflow_fraction");
  s.placement.domain_length = p.at("domain_length");
  s.placement.domain_width = p.at("domain_width");
  s.placement.domain_height = p.at("domain_height");
  s.placement.cells_per_length = p.at("cells_per_length");
  s.placement.refine_margin = p.at("refine_margin");
  s.placement.growth = p.at("growth");
  s.placement.max_spacing_factor = p.at("max_spacing_factor");
  s.placement.max_inflow_angle_deg = p.at("max_inflow_angle_deg");
  const auto& f = j.at("flow");
  s.flow.flow_lengths = f.at("flow_lengths");
  s.flow.cfl = f.at("cfl");
  s.flow.sgs_model = f.at("sgs_model");
  s.flow.immersed_method = f.value("immersed_method", "stair_step");  // tests created before it existed
  s.flow.output_interval_lengths = f.at("output_interval_lengths");
  s.flow.far_field_sides = j.contains("rates");  // a test with rate runs: every run the same faces
  const auto& a = j.at("averaging");
  s.averaging.mser_batch = a.at("mser_batch");
  s.averaging.batches = a.at("batches");
  if (a.contains("start_time_s")) s.averaging.start_time_s = a.at("start_time_s").get<double>();
  return s;
}

struct StoredConfiguration {
  std::vector<std::string> part_names;
  ReferenceGeometry reference;
  double mass_kg = 0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

StoredConfiguration configuration_from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  StoredConfiguration c;
  for (const auto& p : j.at("parts")) c.part_names.push_back(p.at("name"));
  c.reference = {j.at("reference").at("area_m2"), j.at("reference").at("length_m"), j.at("reference").at("span_m")};
  c.mass_kg = j.at("mass_kg");
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      c.inertia(r, k) = j.at("inertia_kg_m2").at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(k));
  return c;
}

RunInputs run_inputs(const TestRecord& t, double alpha_deg, double beta_deg, const std::array<double, 3>& rate_hat) {
  return {alpha_deg * deg, beta_deg * deg, t.airspeed_m_s, t.density_kg_m3, t.viscosity_m2_s, rate_hat};
}

std::filesystem::path run_dir_of(const TestRecord& t, const RunRecord& r) {
  const std::filesystem::path p(r.case_dir);
  return p.is_absolute() ? p : std::filesystem::path(t.folder) / p;
}

// Progress of a running flow case: last time in output/history.csv over the case's end time.
std::optional<double> history_fraction(const std::filesystem::path& run_dir, double end_time_s) {
  std::ifstream in(run_dir / "output" / "history.csv");
  if (!in || !(end_time_s > 0)) return std::nullopt;
  std::string header;
  if (!std::getline(in, header)) return std::nullopt;
  std::size_t t_col = 0, col = 0, pos = 0;
  bool found = false;
  while (pos <= header.size()) {
    const auto c = header.find(',', pos);
    std::string name = header.substr(pos, c == std::string::npos ? std::string::npos : c - pos);
    name.erase(0, name.find_first_not_of(' '));
    if (name == "t") {
      t_col = col;
      found = true;
      break;
    }
    ++col;
    pos = c == std::string::npos ? header.size() + 1 : c + 1;
  }
  if (!found) return std::nullopt;
  in.seekg(0, std::ios::end);
  const auto size = static_cast<long long>(in.tellg());
  in.seekg(std::max(0LL, size - 4096));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  pos = 0;
  for (std::size_t k = 0; k < t_col && pos != std::string::npos; ++k) {
    pos = last.find(',', pos);
    if (pos != std::string::npos) ++pos;
  }
  if (pos == std::string::npos) return std::nullopt;
  try {
    return std::clamp(std::stod(last.substr(pos)) / end_time_s, 0.0, 1.0);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string solver_version_of(const std::filesystem::path& run_dir) {
  const auto f = run_dir / "output" / "summary.json";
  if (!std::filesystem::exists(f)) return {};
  try {
    const auto j = nlohmann::json::parse(read_file(f));
    for (const char* k : {"version", "fast_version", "solver_version"})
      if (j.contains(k) && j[k].is_string()) return j[k].get<std::string>();
  } catch (const std::exception&) {
  }
  return {};
}

nlohmann::json nullable(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

// --- create / load / list / delete ----------------------------------------------------------------

AeroTest create_test(const std::filesystem::path& database, const TestSpec& spec0, const AeroConfiguration& c) {
  TestSpec spec = spec0;
  if (spec.name.empty() || spec.name.find_first_of("/\\ \t") != std::string::npos || spec.name.front() == '.')
    throw InputError(
        ErrorContext{.key = "NAME", .value = spec.name, .expected = "a test name without spaces or slashes"});
  if (!(spec.airspeed_m_s > 0))
    throw InputError(
        ErrorContext{.key = "--speed", .value = fmt::format("{}", spec.airspeed_m_s), .expected = "> 0 m/s"});
  if (!(spec.density_kg_m3 > 0))
    throw InputError(
        ErrorContext{.key = "--density", .value = fmt::format("{}", spec.density_kg_m3), .expected = "> 0 kg/m3"});
  TestMatrix matrix = parse_test_matrix(spec.alpha, spec.beta);
  // Rate runs: both lists made non-dimensional (p̂ = p b/2V, q̂ = q c/2V, r̂ = r b/2V).
  {
    std::vector<RateValue> rates;
    if (!spec.rates.empty()) rates = parse_rate_list(spec.rates, "--rates");
    if (!spec.rates_rad_s.empty()) {
      const auto hat = rate_values_to_hat(parse_rate_list(spec.rates_rad_s, "--rates-rad-s", true), spec.airspeed_m_s,
                                          c.reference.length_m, c.reference.span_m, "--rates-rad-s");
      for (const auto& h : hat)
        if (std::any_of(rates.begin(), rates.end(), [&](const RateValue& r) { return r.axis == h.axis; }))
          throw InputError(ErrorContext{.key = "--rates-rad-s",
                                        .value = spec.rates_rad_s,
                                        .expected = "axes that --rates does not give as well",
                                        .detail = fmt::format("axis {} is in both", "pqr"[h.axis])});
      rates.insert(rates.end(), hat.begin(), hat.end());
    }
    if (!spec.rate_alpha.empty() && rates.empty())
      throw InputError(ErrorContext{.key = "--rate-alpha",
                                    .value = spec.rate_alpha,
                                    .expected = "--rates or --rates-rad-s as well (the rates to run at these alpha)"});
    add_rate_runs(matrix, rates,
                  spec.rate_alpha.empty() ? std::vector<double>{} : parse_angle_list(spec.rate_alpha, "--rate-alpha"));
  }
  // Grid level or number.
  if (spec.grid == "coarse" || spec.grid == "medium" || spec.grid == "fine") {
    spec.placement.cells_per_length = cells_per_length_for_level(spec.grid);
  } else {
    try {
      std::size_t used = 0;
      const int n = std::stoi(spec.grid, &used);
      if (used != spec.grid.size()) throw std::invalid_argument("trailing");
      spec.placement.cells_per_length = n;
    } catch (const std::exception&) {
      cells_per_length_for_level(spec.grid);  // throws the InputError listing the levels
    }
  }
  const double c_ref = c.reference.length_m;
  double nu = spec.viscosity_m2_s.value_or(1.5e-5);
  if (spec.reynolds) {
    if (!(*spec.reynolds > 0))
      throw InputError(ErrorContext{.key = "--re", .value = fmt::format("{}", *spec.reynolds), .expected = "> 0"});
    nu = spec.airspeed_m_s * c_ref / *spec.reynolds;
  }
  if (!(nu > 0)) throw InputError(ErrorContext{.key = "--nu", .value = fmt::format("{}", nu), .expected = "> 0 m2/s"});
  const double alpha_ref = spec.alpha_ref_deg.value_or(0.5 * (matrix.alpha_min() + matrix.alpha_max()));
  const double beta_ref = spec.beta_ref_deg.value_or(0.5 * (matrix.beta_min() + matrix.beta_max()));
  const TestGeometry g = place_configuration(c, alpha_ref * deg, beta_ref * deg, spec.placement);

  TestRecord t;
  t.name = spec.name;
  t.manikin = spec.manikin.empty() ? c.name : spec.manikin;
  t.configuration_json = configuration_snapshot(c);
  t.grid_json = test_geometry_json(g);
  t.settings_json = settings_to_json(spec).dump();
  t.alpha_deg = matrix.alpha_deg;
  t.beta_deg = matrix.beta_deg;
  t.airspeed_m_s = spec.airspeed_m_s;
  t.density_kg_m3 = spec.density_kg_m3;
  t.viscosity_m2_s = nu;
  t.reynolds = spec.airspeed_m_s * c_ref / nu;
  t.alpha_ref_deg = alpha_ref;
  t.beta_ref_deg = beta_ref;
  const std::filesystem::path folder =
      std::filesystem::absolute(spec.folder.empty() ? workspace_dir(database) / "aero" / spec.name : spec.folder);
  t.folder = folder.string();

  // All checks before anything is written.
  std::vector<RunRecord> runs;
  for (const auto& p : matrix.points) {
    const RunInputs in = run_inputs(t, p.alpha_deg, p.beta_deg, p.rate_hat);
    check_run_angles(g, in, spec.placement);
    RunRecord r;
    r.label = run_label(p);
    r.alpha_deg = p.alpha_deg;
    r.beta_deg = p.beta_deg;
    r.rate_hat = p.rate_hat;
    const auto u = cfd_inflow(g.rotation, {in.airspeed_m_s, in.alpha, in.beta});
    r.inflow_m_s = {u.x(), u.y(), u.z()};
    r.case_dir = (std::filesystem::path("runs") / r.label).string();
    runs.push_back(r);
  }
  RunDatabase db = RunDatabase::open(database);
  if (db.find_test(t.name))
    throw InputError(
        ErrorContext{.file = db.path(),
                     .key = "test",
                     .value = t.name,
                     .expected = "a new test name (delete the old test first: fast aero test delete NAME)"});
  if (std::filesystem::exists(folder))
    throw InputError(ErrorContext{.file = folder.string(),
                                  .detail = "the test folder already exists; remove it or choose another name"});

  std::vector<std::string> names;
  for (const auto& p : c.parts) names.push_back(p.name);
  const StoredSettings stored = settings_from_json(t.settings_json);
  try {
    write_test_template(folder / "template", g, c);
    for (const auto& r : runs)
      build_run_case(folder / r.case_dir, folder / "template", g, names, c.reference,
                     run_inputs(t, r.alpha_deg, r.beta_deg, r.rate_hat), stored.flow);
    t = db.create_test(t, runs);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(folder, ec);
    throw;
  }
  const auto n_rate = std::count_if(runs.begin(), runs.end(), [](const RunRecord& r) { return r.is_rate_run(); });
  if (n_rate > 0) log::info("test {}: {} of the runs are rate runs (rotating frame about the cg)", t.name, n_rate);
  log::info("test {}: {} runs, grid ~{} cells ({} per body length {:.3g} m), folder {}", t.name, runs.size(),
            g.estimated_cells(), spec.placement.cells_per_length, g.body_length, t.folder);
  return {t, g, db.runs(t.id)};
}

AeroTest create_test(const std::filesystem::path& database, const TestSpec& spec) {
  return create_test(database, spec, load_configuration(spec.manikin, database));
}

AeroTest load_test(const std::filesystem::path& database, const std::string& name) {
  RunDatabase db = RunDatabase::open(database);
  AeroTest t;
  t.record = db.test(name);
  t.geometry = test_geometry_from_json(t.record.grid_json);
  t.runs = db.runs(t.record.id);
  return t;
}

std::vector<TestRecord> list_tests(const std::filesystem::path& database) {
  return RunDatabase::open(database).tests();
}

void delete_test(const std::filesystem::path& database, const std::string& name, bool remove_files) {
  RunDatabase db = RunDatabase::open(database);
  const TestRecord t = db.test(name);
  db.delete_test(name);
  if (remove_files && !t.folder.empty() && std::filesystem::exists(std::filesystem::path(t.folder) / "template")) {
    std::error_code ec;
    std::filesystem::remove_all(t.folder, ec);
    if (ec) log::warn("could not remove {}: {}", t.folder, ec.message());
  }
}

// --- running --------------------------------------------------------------------------------------

std::filesystem::path runner_lock_file(const std::filesystem::path& test_folder) {
  return test_folder / "runner.lock";
}

std::string unsettled_warning(const std::string& label) {
  return fmt::format(
      "run {}: the coefficients had not settled by the middle of the run; its averages are unreliable "
      "(run longer: flow_lengths)",
      label);
}

TestRunReport run_test(const std::filesystem::path& database, const std::string& name, const RunOptions& o) {
  RunDatabase db = RunDatabase::open(database);
  const TestRecord t = db.test(name);
  const TestGeometry g = test_geometry_from_json(t.grid_json);
  const StoredSettings settings = settings_from_json(t.settings_json);
  const StoredConfiguration conf = configuration_from_json(t.configuration_json);
  const std::filesystem::path folder(t.folder);
  TestRunReport report;
  if (o.threads < 1)
    throw InputError(ErrorContext{.key = "--threads", .value = std::to_string(o.threads), .expected = ">= 1"});
  // One runner per test: the lock is held until this function returns and dropped by the kernel if
  // the runner dies, so a second runner is refused while the first lives, and never by a dead one.
  const std::filesystem::path lock_file = runner_lock_file(folder);
  const std::optional<FileLock> lock = FileLock::try_acquire(lock_file);
  if (!lock) {
    const long pid = FileLock::holder_pid(lock_file);
    throw RuntimeError(ErrorContext{
        .file = lock_file.string(),
        .detail = fmt::format("test {} is being run by another runner{}; wait for it to finish or stop it (Ctrl-C)",
                              t.name, pid > 0 ? fmt::format(" (pid {})", pid) : std::string())});
  }

  std::unique_ptr<Executor> local;
  Executor* ex = o.executor;
  std::string solver_name = "custom executor";
  if (!ex) {
    local = std::make_unique<LocalExecutor>(o.solver, o.jobs);
    ex = local.get();
    solver_name = find_program(o.solver.program).value_or(o.solver.program).string();
  }

  std::vector<Job> jobs;
  for (const RunRecord& r : db.runs(t.id)) {
    const auto dir = run_dir_of(t, r);
    const bool folder_present = std::filesystem::exists(dir / "case.toml");
    if (r.status == RunStatus::done) {
      if (const auto stored = db.result(r.id)) {
        ++report.skipped_done;
        // said again on every run of the test, from the stored result, not only when the run ended
        if (!stored->window_reliable) log::warn("{}", unsettled_warning(r.label));
        if (!std::filesystem::exists(dir)) {
          ++report.missing_done_folders;
          log::warn("run {}: its folder {} was deleted; the imported results are kept in the database", r.label,
                    dir.string());
        }
        continue;
      }
    }
    if (r.status == RunStatus::failed && !o.rerun_failed) {
      ++report.skipped_failed;
      log::info("run {} failed before ({}); use --rerun-failed to run it again", r.label, r.reason);
      continue;
    }
    // a batch job of an earlier runner: picked up where it is (queued, running or ended), never
    // started a second time, and only by the back end that owns it
    if (r.status == RunStatus::running && !r.job.empty()) {
      if (r.job.rfind(ex->name() + ":", 0) != 0)
        throw RuntimeError(
            fmt::format("run {} is {} of an earlier runner; run the test with that back end, or "
                        "`fast aero test cancel {}` first",
                        r.label, r.job, t.name));
      jobs.push_back(Job{.id = r.id,
                         .label = r.label,
                         .run_dir = dir,
                         .case_file = "case.toml",
                         .output_dir = "output",
                         .threads = o.threads,
                         .handle = r.job});
      continue;
    }
    if (o.adopt_only) continue;
    if (r.status == RunStatus::running)
      log::warn("run {} was left 'running' by a runner that stopped; it starts again", r.label);
    if (!folder_present) {
      try {
        build_run_case(dir, folder / "template", g, conf.part_names, conf.reference,
                       run_inputs(t, r.alpha_deg, r.beta_deg, r.rate_hat), settings.flow);
        ++report.rebuilt;
        log::warn("run {}: its case folder was missing; rebuilt it from the test template", r.label);
      } catch (const Error& e) {
        db.mark_failed(r.id, std::string("cannot rebuild the case folder: ") + e.what(), 0);
        ++report.summary.failed;
        log::error("run {}: {}", r.label, e.what());
        continue;
      }
    }
    // An interrupted run continues from its checkpoint (fast-flow --restart, bit for bit); any other
    // starts afresh, without the outputs of an earlier attempt.
    std::vector<std::string> extra;
    if (r.status == RunStatus::pending && r.attempts > 0 && folder_present &&
        std::filesystem::exists(dir / "output" / "checkpoint.bin")) {
      extra.push_back("--restart");
      log::info("run {}: continues from its checkpoint", r.label);
    } else {
      std::error_code ec;
      std::filesystem::remove_all(dir / "output", ec);
    }
    jobs.push_back(Job{.id = r.id,
                       .label = r.label,
                       .run_dir = dir,
                       .case_file = "case.toml",
                       .output_dir = "output",
                       .threads = o.threads,
                       .extra_args = extra});
  }
  if (jobs.empty()) {
    log::info("test {}: nothing to run ({} complete, {} failed)", t.name, report.skipped_done, report.skipped_failed);
    return report;
  }
  ex->preflight();
  install_stop_handlers();
  log::info("test {}: {} run(s) to do with {} at a time, {} thread(s) each ({})", t.name, jobs.size(),
            ex->slots() >= static_cast<int>(jobs.size()) ? "all" : std::to_string(ex->slots()), o.threads, ex->name());

  std::map<std::int64_t, double> end_times;
  int unreadable = 0;  // runs whose solver succeeded but whose results could not be imported
  RunnerCallbacks cb;
  cb.on_start = [&](const Job& j) { db.mark_running(j.id, solver_name); };
  cb.on_submitted = [&](const Job& j, const std::string& handle) { db.set_job(j.id, handle); };
  cb.on_adopted = [&](const Job& j) { log::info("run {}: {} of an earlier runner, picked up", j.label, j.handle); };
  cb.fraction_done = [&](const Job& j) -> std::optional<double> {
    auto it = end_times.find(j.id);
    if (it == end_times.end()) {
      double e = 0;
      try {
        e = read_run_descriptor(j.run_dir).end_time_s;
      } catch (const Error&) {
      }
      it = end_times.emplace(j.id, e).first;
    }
    return history_fraction(j.run_dir, it->second);
  };
  cb.on_finish = [&](const Job& j, const JobResult& r) {
    if (r.succeeded) {
      try {
        RunAnalysis a = analyse_run(j.run_dir, settings.averaging);
        a.record.run_id = j.id;
        if (!a.window.reliable) log::warn("{}", unsettled_warning(j.label));
        db.import_result(a.record);
        db.mark_done(j.id, r.wall_s, solver_version_of(j.run_dir));
      } catch (const Error& e) {
        db.mark_failed(j.id, std::string("results could not be read: ") + e.what(), r.wall_s);
        log::warn("run {}: {}", j.label, e.what());
        ++unreadable;
      }
    } else if (r.interrupted) {
      db.mark_pending(j.id,
                      fmt::format("interrupted after {:.0f} s; runs again on the next `fast aero test run`", r.wall_s));
    } else {
      db.mark_failed(j.id, r.reason, r.wall_s);
    }
  };
  const RunnerSummary s = run_jobs(*ex, jobs, cb, o.runner);
  report.summary.succeeded += s.succeeded - unreadable;
  report.summary.failed += s.failed + unreadable;
  report.summary.interrupted += s.interrupted;
  report.summary.not_started += s.not_started;
  report.summary.detached += s.detached;
  report.summary.wall_s = s.wall_s;
  return report;
}

int import_results(const std::filesystem::path& database, const std::string& name,
                   const std::optional<AveragingOptions>& averaging) {
  RunDatabase db = RunDatabase::open(database);
  const TestRecord t = db.test(name);
  const AveragingOptions opts = averaging.value_or(settings_from_json(t.settings_json).averaging);
  int changed = 0;
  for (const RunRecord& r : db.runs(t.id)) {
    if (r.status != RunStatus::done) continue;
    const auto dir = run_dir_of(t, r);
    if (!std::filesystem::exists(dir / "output" / "forces.csv")) {
      log::warn("run {}: no output folder to import from ({}); the stored results are kept", r.label, dir.string());
      continue;
    }
    RunAnalysis a = analyse_run(dir, opts);
    a.record.run_id = r.id;
    if (!a.window.reliable) log::warn("{}", unsettled_warning(r.label));
    if (db.import_result(a.record)) ++changed;
  }
  return changed;
}

// --- results and fits -----------------------------------------------------------------------------

std::vector<FitSample> TestResults::samples(const std::string& coefficient) const {
  const auto& names = coefficient_names();
  std::size_t k = 0;
  while (k < names.size() && coefficient != names[k]) ++k;
  if (k == names.size())
    throw InputError(
        ErrorContext{.key = "coefficient", .value = coefficient, .expected = "CX, CY, CZ, Cl, Cm, Cn, CL, CD or CYw"});
  std::vector<FitSample> out;
  for (const auto& r : runs) {
    if (r.is_rate_run()) continue;  // the static fit is of static runs only
    auto it = results.find(r.id);
    if (it == results.end() || !std::isfinite(it->second.mean[k])) continue;
    out.push_back({r.alpha_deg, r.beta_deg, it->second.mean[k], it->second.standard_error[k]});
  }
  return out;
}

TestResults load_results(const std::filesystem::path& database, const std::string& name) {
  RunDatabase db = RunDatabase::open(database);
  TestResults res;
  res.test = db.test(name);
  res.geometry = test_geometry_from_json(res.test.grid_json);
  res.runs = db.runs(res.test.id);
  for (const auto& r : db.results(res.test.id)) res.results[r.run_id] = r;
  return res;
}

const PolynomialFit* FitSet::find(const std::string& c) const {
  for (const auto& f : fits)
    if (f.name == c) return &f;
  return nullptr;
}

const RateDerivativeFit* FitSet::find_rate(const std::string& key) const {
  for (const auto& r : rates)
    if (r.key == key) return &r;
  return nullptr;
}

std::optional<double> FitSet::trim_alpha_deg() const {
  const PolynomialFit* cm = find("Cm");
  if (!cm || cm->terms.empty() || !(alpha_min_deg < alpha_max_deg)) return std::nullopt;
  auto f = [&](double a) { return cm->evaluate(a, 0.0); };
  constexpr int n = 720;
  std::optional<double> best_stable, best_any;
  auto closer = [&](const std::optional<double>& old, double a) {
    return !old || std::abs(a - alpha_center_deg) < std::abs(*old - alpha_center_deg);
  };
  double a0 = alpha_min_deg, f0 = f(a0);
  for (int k = 1; k <= n; ++k) {
    const double a1 = alpha_min_deg + (alpha_max_deg - alpha_min_deg) * k / n, f1 = f(a1);
    if (f0 == 0 || f0 * f1 < 0) {
      double lo = a0, hi = a1, flo = f0;
      if (f0 != 0)
        for (int it = 0; it < 100; ++it) {
          const double mid = 0.5 * (lo + hi), fm = f(mid);
          if ((fm < 0) == (flo < 0)) {
            lo = mid;
            flo = fm;
          } else {
            hi = mid;
          }
        }
      const double root = f0 == 0 ? a0 : 0.5 * (lo + hi);
      const bool stable = f1 < f0;
      if (stable && closer(best_stable, root)) best_stable = root;
      if (closer(best_any, root)) best_any = root;
    }
    a0 = a1;
    f0 = f1;
  }
  return best_stable ? best_stable : best_any;
}

RateSlope RateDerivativeFit::at(double a) const {
  if (alpha_deg.empty()) return {};
  if (alpha_deg.size() == 1 || a <= alpha_deg.front()) return at_alpha.front();
  if (a >= alpha_deg.back()) return at_alpha.back();
  std::size_t k = 1;
  while (alpha_deg[k] < a) ++k;
  const double w = (a - alpha_deg[k - 1]) / (alpha_deg[k] - alpha_deg[k - 1]);
  const RateSlope &l = at_alpha[k - 1], &h = at_alpha[k];
  RateSlope r;
  r.slope = (1 - w) * l.slope + w * h.slope;
  r.intercept = (1 - w) * l.intercept + w * h.intercept;
  r.standard_error =
      std::sqrt((1 - w) * (1 - w) * l.standard_error * l.standard_error + w * w * h.standard_error * h.standard_error);
  r.samples = l.samples + h.samples;
  return r;
}

std::vector<RateDerivativeFit> fit_rate_derivatives(const TestResults& res) {
  // the dynamics' [rates] order (RateIndex): Xq, Zq, Mq, Yp, Yr, Lp, Lr, Np, Nr
  struct Def {
    const char* coefficient;
    int axis;
  };
  static constexpr std::array<Def, dynamics::rate_count> defs = {
      {{"CX", 1}, {"CZ", 1}, {"Cm", 1}, {"CY", 0}, {"CY", 2}, {"Cl", 0}, {"Cl", 2}, {"Cn", 0}, {"Cn", 2}}};
  const auto& names = coefficient_names();
  auto index_of = [&](const char* c) {
    std::size_t k = 0;
    while (std::string(names[k]) != c) ++k;
    return k;
  };
  // complete runs by (α, β)
  struct Done {
    const RunRecord* run;
    const ResultRecord* result;
  };
  std::vector<Done> done;
  for (const auto& r : res.runs)
    if (auto it = res.results.find(r.id); it != res.results.end()) done.push_back({&r, &it->second});
  std::vector<RateDerivativeFit> out;
  for (std::size_t d = 0; d < defs.size(); ++d) {
    RateDerivativeFit f;
    f.key = dynamics::rate_nondimensional_keys[d];
    f.coefficient = defs[d].coefficient;
    f.axis = defs[d].axis;
    const std::size_t c = index_of(defs[d].coefficient), ax = static_cast<std::size_t>(f.axis);
    // the (α, β) of the rate runs about this axis
    std::vector<std::pair<double, double>> points;
    for (const auto& x : done) {
      const auto& h = x.run->rate_hat;
      if (h[ax] == 0 || h[(ax + 1) % 3] != 0 || h[(ax + 2) % 3] != 0) continue;
      const std::pair<double, double> ab{x.run->alpha_deg, x.run->beta_deg};
      if (std::find(points.begin(), points.end(), ab) == points.end()) points.push_back(ab);
    }
    std::sort(points.begin(), points.end());
    for (const auto& [a, b] : points) {
      std::vector<RateSample> samples;
      for (const auto& x : done) {
        const auto& h = x.run->rate_hat;
        if (x.run->alpha_deg != a || x.run->beta_deg != b) continue;
        if (h[(ax + 1) % 3] != 0 || h[(ax + 2) % 3] != 0) continue;  // static (all 0) or this axis only
        if (!std::isfinite(x.result->mean[c])) continue;
        samples.push_back({h[ax], x.result->mean[c], x.result->standard_error[c]});
      }
      std::set<double> distinct;
      for (const auto& s : samples) distinct.insert(s.rate_hat);
      if (distinct.size() < 2) continue;  // e.g. a rate run done while its static run is not
      f.alpha_deg.push_back(a);
      f.at_alpha.push_back(fit_rate_slope(samples));
    }
    if (!f.alpha_deg.empty()) out.push_back(std::move(f));
  }
  return out;
}

FitSet fit_test(const std::filesystem::path& database, const std::string& name, const FitSettings& s) {
  const TestResults res = load_results(database, name);
  if (res.results.empty())
    throw InputError(
        ErrorContext{.key = "test", .value = name, .detail = "no complete runs to fit yet (fast aero test run NAME)"});
  const StoredConfiguration conf = configuration_from_json(res.test.configuration_json);
  FitSet set;
  set.test = res.test;
  set.alpha_center_deg = s.alpha_center_deg.value_or(res.test.alpha_ref_deg);
  set.reference = conf.reference;
  set.mass_kg = conf.mass_kg;
  set.inertia_kg_m2 = conf.inertia;
  bool first = true;
  for (const auto& r : res.runs) {
    if (!res.results.count(r.id) || r.is_rate_run()) continue;
    if (first) {
      set.alpha_min_deg = set.alpha_max_deg = r.alpha_deg;
      set.beta_min_deg = set.beta_max_deg = r.beta_deg;
      first = false;
    }
    set.alpha_min_deg = std::min(set.alpha_min_deg, r.alpha_deg);
    set.alpha_max_deg = std::max(set.alpha_max_deg, r.alpha_deg);
    set.beta_min_deg = std::min(set.beta_min_deg, r.beta_deg);
    set.beta_max_deg = std::max(set.beta_max_deg, r.beta_deg);
  }
  std::vector<FitRecord> records;
  for (const char* c : coefficient_names()) {
    FitOptions fo{.order = s.order,
                  .symmetry = s.symmetry ? default_symmetry(c) : BetaSymmetry::none,
                  .alpha_center_deg = set.alpha_center_deg,
                  .weighted = s.weighted};
    PolynomialFit f = fit_polynomial(c, res.samples(c), fo);
    nlohmann::json terms = nlohmann::json::array();
    for (const auto& tm : f.terms)
      terms.push_back({tm.alpha_power, tm.beta_power, tm.coefficient, nullable(tm.standard_error)});
    records.push_back({c, s.order, to_string(fo.symmetry), s.weighted, set.alpha_center_deg, terms.dump(), f.r_squared,
                       f.rmse, f.loo_rmse, static_cast<std::int64_t>(f.samples)});
    set.fits.push_back(std::move(f));
  }
  set.rates = fit_rate_derivatives(res);
  for (const auto& r : res.runs)
    if (r.is_rate_run()) set.rate_beta_deg = r.beta_deg;
  RunDatabase db = RunDatabase::open(database);
  db.save_fits(res.test.id, records);
  return set;
}

// --- the aero-model file --------------------------------------------------------------------------

std::string aero_model_toml(const FitSet& f, const ModelExportOptions& o) {
  auto num = [](double x) { return format_number(x); };
  std::string s;
  s += fmt::format("# Aero model of test '{}' (manikin '{}'), written by {}.\n", f.test.name, f.test.manikin,
                   version_line());
  s += fmt::format("# Fitted on runs over alpha {}..{} deg, beta {}..{} deg at V = {} m/s, Re = {:.4g}.\n",
                   num(f.alpha_min_deg), num(f.alpha_max_deg), num(f.beta_min_deg), num(f.beta_max_deg),
                   num(f.test.airspeed_m_s), f.test.reynolds);
  s += "# Outside that range the polynomials are extrapolations.\n\n";
  auto quoted = [](const std::string& v) {
    std::string q = "\"";
    for (char ch : v) {
      if (ch == '"' || ch == '\\') q += '\\';
      q += ch;
    }
    return q + "\"";
  };
  s += "[info]\n";
  s += fmt::format("name = {}\n", quoted(f.test.name));
  s += fmt::format("description = {}\n",
                   quoted(fmt::format("least-squares polynomials in alpha and beta fitted by fast aero fit to {} runs",
                                      f.fits.empty() ? 0 : f.fits.front().samples)));
  s += fmt::format("source = {}\n\n", quoted(fmt::format("aero test {} of manikin {}", f.test.name, f.test.manikin)));
  s += "[reference]\n";
  s += fmt::format("area_m2 = {}\nlength_m = {}\nspan_m = {}\n\n", num(f.reference.area_m2), num(f.reference.length_m),
                   num(f.reference.span_m));
  s += "[mass]\n";
  s += fmt::format("mass_kg = {}\n", num(f.mass_kg));
  const auto& I = f.inertia_kg_m2;
  s += fmt::format("inertia_kg_m2 = [[{}, {}, {}], [{}, {}, {}], [{}, {}, {}]]   # about the cg, body axes\n\n",
                   num(I(0, 0)), num(I(0, 1)), num(I(0, 2)), num(I(1, 0)), num(I(1, 1)), num(I(1, 2)), num(I(2, 0)),
                   num(I(2, 1)), num(I(2, 2)));
  s += "[condition]\n";
  if (o.density_kg_m3)
    s += fmt::format("density_kg_m3 = {}\n", num(*o.density_kg_m3));
  else
    s += fmt::format("altitude_m = {}\n", num(o.altitude_m.value_or(0.0)));
  s += fmt::format("gravity_m_s2 = {}\n\n", num(o.gravity_m_s2));
  s += "[coefficients]   # body axes, about the cg: c * (alpha - alpha_center)^i * beta^j, degrees\n";
  s += "alpha_unit = \"deg\"\n";
  s += fmt::format("alpha_center = {}\n", num(f.alpha_center_deg));
  if (f.alpha_min_deg < f.alpha_max_deg)
    s += fmt::format("alpha_range = [{}, {}]   # the fitted range, deg\n", num(f.alpha_min_deg), num(f.alpha_max_deg));
  if (f.beta_min_deg <= 0 && f.beta_max_deg >= 0 && f.beta_min_deg < f.beta_max_deg)
    s += fmt::format("beta_range = [{}, {}]\n", num(f.beta_min_deg), num(f.beta_max_deg));
  else
    s += "# beta_range: the test has one sideslip angle; the model is not fitted in beta\n";
  for (const char* c : {"CX", "CY", "CZ", "Cl", "Cm", "Cn"}) {
    const PolynomialFit* p = f.find(c);
    if (!p || p->terms.empty()) {
      s +=
          fmt::format("# {}: not determined by this test (no term its beta range and symmetry allow); absent = 0\n", c);
      continue;
    }
    std::string terms;
    for (const auto& t : p->terms)
      terms +=
          fmt::format("{}[{}, {}, {}]", terms.empty() ? "" : ", ", t.alpha_power, t.beta_power, num(t.coefficient));
    s += fmt::format("{} = [{}]\n", c, terms);
    s += fmt::format("#   {}: n = {}, R2 = {:.6g}, RMSE = {:.4g}, LOO RMSE = {:.4g}; standard errors:", c, p->samples,
                     p->r_squared, p->rmse, p->loo_rmse);
    for (const auto& t : p->terms) s += fmt::format(" [{},{}] {:.3g}", t.alpha_power, t.beta_power, t.standard_error);
    s += "\n";
  }
  s += "\n";
  if (f.rates.empty()) {
    s += "[rates]   # static CFD tests measure no rate derivatives: all zero\n";
    return s;
  }
  // The CFD rate derivatives: one value each (the dynamics reads scalars) at the trim of the fit,
  // every alpha of the rate runs in the comments below.
  const std::optional<double> trim = f.trim_alpha_deg();
  const double at = trim.value_or(f.alpha_center_deg);
  s += "# Rate derivatives from rotating-frame CFD runs (the frame and the body turn about the cg).\n";
  s += "# Body axes (x head, y right hand, z out of the chest), moments about the cg, per radian of the\n";
  s += "# non-dimensional rate: p^ = p b/2V, q^ = q c/2V, r^ = r b/2V with b = [reference] span_m,\n";
  s += "# c = [reference] length_m, V the airspeed; e.g. Cmq = dCm/dq^, Clp = dCl/dp^, Cnr = dCn/dr^.\n";
  s += "# The moment about the cg of a rate q is q S c Cmq (q c/2V); the forces q S CXq (q c/2V), ....\n";
  s += fmt::format("# Each is the slope against the rate at beta = {} deg: weighted least squares over the rate\n",
                   num(f.rate_beta_deg));
  s += "# runs and the static run at the same alpha (fast aero fit; docs/aero.md, \"Rate runs\").\n";
  s += "[rates]\n";
  s += "axes = \"body\"\n";
  s += "reference_point = \"cg\"\n";
  s += fmt::format("alpha_deg = {}   # {}\n", num(at),
                   trim ? "the trim of the fitted Cm (Cm = 0, dCm/dalpha < 0), linear in alpha between the rate runs"
                        : "alpha_center (the fitted Cm has no trim in the fitted range)");
  s += fmt::format("source = {}\n", quoted(fmt::format("rotating-frame CFD runs of aero test {}", f.test.name)));
  // several α: tables over the union of the rate runs' α (each derivative linear between its own)
  std::set<double> grid;
  for (const auto& r : f.rates) grid.insert(r.alpha_deg.begin(), r.alpha_deg.end());
  if (grid.size() >= 2) {
    std::string g;
    for (double a : grid) g += (g.empty() ? "" : ", ") + num(a);
    s += fmt::format(
        "alpha_table_deg = [{}]   # the derivatives are tables over these alpha: linear between, held "
        "beyond\n",
        g);
  }
  for (const auto& r : f.rates) {
    const RateSlope v = r.at(at);
    if (grid.size() >= 2) {
      std::string values;
      for (double a : grid) values += (values.empty() ? "" : ", ") + num(r.at(a).slope);
      s += fmt::format("{} = [{}]   # at alpha_deg: {:.6g} +- {:.3g} (1 SE)\n", r.key, values, v.slope,
                       v.standard_error);
    } else {
      s += fmt::format("{} = {}   # +- {:.3g} (1 SE)\n", r.key, num(v.slope), v.standard_error);
    }
  }
  s += "# By alpha (deg): value +- SE [runs]\n";
  for (const auto& r : f.rates) {
    s += fmt::format("#   {}:", r.key);
    for (std::size_t k = 0; k < r.alpha_deg.size(); ++k)
      s += fmt::format(" {}: {:.5g} +- {:.3g} [{}]{}", num(r.alpha_deg[k]), r.at_alpha[k].slope,
                       r.at_alpha[k].standard_error, r.at_alpha[k].samples, k + 1 < r.alpha_deg.size() ? ";" : "");
    s += "\n";
  }
  return s;
}

void write_aero_model(const std::filesystem::path& file, const FitSet& f, const ModelExportOptions& o) {
  write_file_atomic(file, aero_model_toml(f, o));
}

// --- show -----------------------------------------------------------------------------------------

nlohmann::json test_json(const std::filesystem::path& database, const std::string& name) {
  const TestResults res = load_results(database, name);
  RunDatabase db = RunDatabase::open(database);
  nlohmann::json j;
  const auto& t = res.test;
  j["name"] = t.name;
  j["manikin"] = t.manikin;
  j["folder"] = t.folder;
  j["created_at"] = t.created_at;
  j["alpha_deg"] = t.alpha_deg;
  j["beta_deg"] = t.beta_deg;
  j["airspeed_m_s"] = t.airspeed_m_s;
  j["density_kg_m3"] = t.density_kg_m3;
  j["viscosity_m2_s"] = t.viscosity_m2_s;
  j["reynolds"] = t.reynolds;
  j["alpha_ref_deg"] = t.alpha_ref_deg;
  j["beta_ref_deg"] = t.beta_ref_deg;
  j["configuration"] = nlohmann::json::parse(t.configuration_json);
  j["geometry"] = nlohmann::json::parse(t.grid_json);
  j["settings"] = nlohmann::json::parse(t.settings_json);
  std::map<std::string, int> counts;
  for (const auto& r : res.runs) {
    nlohmann::json rj{{"label", r.label},
                      {"alpha_deg", r.alpha_deg},
                      {"beta_deg", r.beta_deg},
                      {"status", to_string(r.status)},
                      {"reason", r.reason},
                      {"attempts", r.attempts},
                      {"case_dir", run_dir_of(t, r).string()},
                      {"inflow_m_s", r.inflow_m_s},
                      {"solver_version", r.solver_version},
                      {"started_at", r.started_at},
                      {"finished_at", r.finished_at},
                      {"wall_s", r.wall_s}};
    if (r.is_rate_run()) {
      StoredConfiguration sc = configuration_from_json(t.configuration_json);
      const auto w = body_rates_rad_s(r.rate_hat, t.airspeed_m_s, sc.reference);
      rj["rate_hat"] = r.rate_hat;  // p b/2V, q c/2V, r b/2V
      rj["body_rates_rad_s"] = {w.x(), w.y(), w.z()};
    }
    ++counts[to_string(r.status)];
    if (auto it = res.results.find(r.id); it != res.results.end()) {
      const auto& rr = it->second;
      nlohmann::json c;
      for (std::size_t k = 0; k < 9; ++k)
        c[coefficient_names()[k]] = {{"mean", nullable(rr.mean[k])},
                                     {"standard_error", nullable(rr.standard_error[k])}};
      rj["coefficients"] = c;
      rj["averaging"] = {{"start_s", rr.window_start_s},
                         {"end_s", rr.window_end_s},
                         {"automatic", rr.window_automatic},
                         {"reliable", rr.window_reliable},
                         {"samples", rr.samples},
                         {"dominant_frequency_hz", nullable(rr.dominant_frequency_hz)}};
    }
    j["runs"].push_back(rj);
  }
  j["status_counts"] = counts;
  // rate derivatives of the complete rate runs (computed from the stored results, not stored)
  j["rate_derivatives"] = nlohmann::json::array();
  for (const auto& d : fit_rate_derivatives(res)) {
    nlohmann::json by = nlohmann::json::array();
    for (std::size_t k = 0; k < d.alpha_deg.size(); ++k)
      by.push_back({{"alpha_deg", d.alpha_deg[k]},
                    {"value", nullable(d.at_alpha[k].slope)},
                    {"standard_error", nullable(d.at_alpha[k].standard_error)},
                    {"runs", d.at_alpha[k].samples}});
    j["rate_derivatives"].push_back(
        {{"key", d.key}, {"coefficient", d.coefficient}, {"rate", std::string(1, "pqr"[d.axis])}, {"by_alpha", by}});
  }
  j["fits"] = nlohmann::json::array();
  for (const auto& f : db.fits(t.id))
    j["fits"].push_back({{"coefficient", f.coefficient},
                         {"order", f.order},
                         {"symmetry", f.symmetry},
                         {"weighted", f.weighted},
                         {"alpha_center_deg", f.alpha_center_deg},
                         {"terms", nlohmann::json::parse(f.terms_json)},
                         {"r_squared", nullable(f.r_squared)},
                         {"rmse", nullable(f.rmse)},
                         {"loo_rmse", nullable(f.loo_rmse)},
                         {"samples", f.samples}});
  return j;
}

}  // namespace fast::aero
