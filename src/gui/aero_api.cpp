// The Tests panel's API: aero tests of the workspace through the aero, report and dynamics libraries.

#include "gui/aero_api.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <regex>
#include <thread>

#include "aero/aero_test.hpp"
#include "aero/batch.hpp"
#include "aero/coefficients.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "gui/api.hpp"
#include "manikin/manikin.hpp"
#include "manikin/store.hpp"
#include "report/test_report.hpp"

namespace fast::gui::aero_api {

using nlohmann::json;
namespace fs = std::filesystem;
using units::rad_to_deg;

namespace {

[[noreturn]] void bad(const std::string& message) {
  bad_request(message);
}

// An angle list as the command line takes it: a string ("60:120:10", "80,100") or a number.
std::string angle_text(const json& body, const std::string& key, const std::string& fallback) {
  if (!body.contains(key)) return fallback;
  const json& v = body.at(key);
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  if (!v.is_string()) bad(fmt::format("{}: expected a list or range of angles, deg (\"60:120:10\", \"80,100\")", key));
  return v.get<std::string>();
}

double positive(const json& body, const std::string& key, const char* unit, double fallback, double max) {
  if (!body.contains(key)) return fallback;
  const json& v = body.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() <= 0 || v.get<double>() > max)
    bad(fmt::format("{}: expected a number in (0, {}], {}", key, max, unit));
  return v.get<double>();
}

aero::RunDatabase open_db(const fs::path& db) {
  return aero::RunDatabase::open(db);
}

aero::TestRecord find_test(const fs::path& db, const std::string& name) {
  auto rdb = open_db(db);
  auto t = rdb.find_test(name);
  if (!t) throw ApiError(404, fmt::format("no aero test named {}", name));
  return *t;
}

fs::path report_dir(const aero::TestRecord& t) {
  return fs::path(t.folder) / "report";
}

json opt(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

json finite(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

}  // namespace

json backends(const fs::path& db) {
  const aero::RunDefaults d = aero::read_run_defaults(fs::absolute(db).parent_path() / "fast.toml");
  json list = json::array({"local"});
  if (d.backend != "local") list.push_back(d.backend);
  return {{"backends", list},
          {"default", d.backend},
          {"jobs", d.jobs},
          {"threads", d.threads},
          {"cores", std::max(1u, std::thread::hardware_concurrency())}};
}

json list_tests(const fs::path& db) {
  auto rdb = open_db(db);
  json out = json::array();
  for (const auto& t : rdb.tests()) {
    int done = 0, failed = 0, pending = 0, running = 0;
    const auto runs = rdb.runs(t.id);
    for (const auto& r : runs) {
      done += r.status == aero::RunStatus::done;
      failed += r.status == aero::RunStatus::failed;
      pending += r.status == aero::RunStatus::pending;
      running += r.status == aero::RunStatus::running;
    }
    out.push_back({{"name", t.name},
                   {"manikin", t.manikin},
                   {"runs", runs.size()},
                   {"done", done},
                   {"failed", failed},
                   {"pending", pending},
                   {"running", running},
                   {"alpha_deg", t.alpha_deg},
                   {"beta_deg", t.beta_deg},
                   {"airspeed_m_s", t.airspeed_m_s},
                   {"created_at", t.created_at}});
  }
  return out;
}

json create_test(const fs::path& db, const json& body, const manikin::ManikinModel& model, const std::string& label) {
  object_body(body);
  if (!body.contains("name") || !body.at("name").is_string()) bad("name: missing (a string)");
  aero::TestSpec spec;
  spec.name = body.at("name").get<std::string>();
  try {
    manikin::check_manikin_name(spec.name);  // the same rule: it names a folder
  } catch (const InputError&) {
    bad(fmt::format("name: '{}' is not 1-64 letters, digits, '-', '_' or '.'", spec.name));
  }
  if (open_db(db).find_test(spec.name)) throw ApiError(409, fmt::format("name: a test named {} exists", spec.name));
  spec.manikin = label;
  spec.alpha = angle_text(body, "alpha", spec.alpha);
  spec.beta = angle_text(body, "beta", spec.beta);
  aero::parse_test_matrix(spec.alpha, spec.beta);  // InputError naming the option (400)
  spec.airspeed_m_s = positive(body, "speed_m_s", "m/s", spec.airspeed_m_s, 400);
  if (body.contains("grid")) {
    const json& g = body.at("grid");
    if (g.is_number_integer()) {
      const auto n = g.get<long long>();
      if (n < 2 || n > 128) bad(fmt::format("grid: {} cells per body length: expected 2 to 128", n));
      spec.grid = std::to_string(n);
    } else if (g.is_string() && (g == "coarse" || g == "medium" || g == "fine")) {
      spec.grid = g.get<std::string>();
    } else {
      bad("grid: expected coarse, medium, fine or a whole number of cells per body length (2-128)");
    }
  }
  spec.flow.flow_lengths = positive(body, "flow_lengths", "body lengths", spec.flow.flow_lengths, 1000);
  if (body.contains("average_from_s")) spec.averaging.start_time_s = positive(body, "average_from_s", "s", 1, 1e6);
  const aero::AeroConfiguration c = aero::aero_configuration(model, label, "fast gui: " + label);
  aero::create_test(db, spec, c);
  return test(db, spec.name);
}

json test(const fs::path& db, const std::string& name) {
  find_test(db, name);
  json j = aero::test_json(db, name);
  const aero::TestRecord t = find_test(db, name);
  j["report_ready"] = fs::is_regular_file(report_dir(t) / "report.html");
  return j;
}

json delete_test(const fs::path& db, const std::string& name) {
  find_test(db, name);
  aero::delete_test(db, name, true);
  return list_tests(db);
}

RunRequest parse_run(const fs::path& db, const std::string& name, const json& body, const fs::path& solver) {
  object_body(body);
  find_test(db, name);
  const json b = backends(db);
  RunRequest r;
  r.name = name;
  r.solver = solver;
  r.backend = b.at("default").get<std::string>();
  r.jobs = b.at("jobs").get<int>();
  r.threads = b.at("threads").get<int>();
  if (body.contains("backend")) {
    if (!body.at("backend").is_string()) bad("backend: expected a string");
    r.backend = body.at("backend").get<std::string>();
    const auto& offered = b.at("backends");
    if (std::find(offered.begin(), offered.end(), r.backend) == offered.end())
      bad(fmt::format("backend: {} is not one of {} (cluster back ends come from fast.toml [run] beside the database)",
                      r.backend, fmt::join(offered.get<std::vector<std::string>>(), ", ")));
  }
  const int cores = b.at("cores").get<int>();
  auto count = [&](const char* key, int& v) {
    if (!body.contains(key)) return;
    const json& x = body.at(key);
    if (!x.is_number_integer() || x.get<long long>() < 1 || x.get<long long>() > 4 * cores)
      bad(fmt::format("{}: expected a whole number from 1 to {}", key, 4 * cores));
    v = x.get<int>();
  };
  count("jobs", r.jobs);
  count("threads", r.threads);
  if (body.contains("rerun_failed")) {
    if (!body.at("rerun_failed").is_boolean()) bad("rerun_failed: expected true or false");
    r.rerun_failed = body.at("rerun_failed").get<bool>();
  }
  return r;
}

JobResult run(const fs::path& db, const RunRequest& request, JobContext& job) {
  aero::RunOptions o;
  o.jobs = request.jobs;
  o.threads = request.threads;
  o.rerun_failed = request.rerun_failed;
  o.solver.program = request.solver;
  std::unique_ptr<aero::Executor> batch;
  if (request.backend != "local") {
    const aero::RunDefaults d = aero::read_run_defaults(fs::absolute(db).parent_path() / "fast.toml");
    aero::BatchOptions bo = d.batch;
    bo.scheduler = request.backend != "ssh";
    bo.threads = request.threads;
    batch = std::make_unique<aero::BatchExecutor>(o.solver, bo);
    o.executor = batch.get();
  }
  o.runner.poll_s = 0.1;
  o.runner.progress_interval_s = 0.5;
  o.runner.stop = [&job] { return job.cancelled(); };
  o.runner.on_progress = [&job](const aero::RunnerProgress& p) {
    job.progress(p.fraction(),
                 aero::progress_text(p.total, p.succeeded, p.failed,
                                     p.running ? *p.running : std::vector<aero::RunningJobState>{}, p.elapsed_s, 0));
  };
  job.progress(0, "starting the runs of " + request.name);
  const aero::TestRunReport r = aero::run_test(db, request.name, o);
  JobResult out;
  out.json = {{"test", request.name},
              {"succeeded", r.summary.succeeded},
              {"failed", r.summary.failed},
              {"interrupted", r.summary.interrupted},
              {"not_started", r.summary.not_started},
              {"detached", r.summary.detached},
              {"skipped_done", r.skipped_done},
              {"skipped_failed", r.skipped_failed},
              {"wall_s", r.summary.wall_s}};
  return out;
}

json analysis(const fs::path& db, const std::string& name, const json& body) {
  object_body(body);
  const aero::TestRecord t = find_test(db, name);
  int order = 2;
  if (body.contains("order")) {
    const json& o = body.at("order");
    if (!o.is_number_integer() || o.get<long long>() < 1 || o.get<long long>() > 4)
      bad("order: expected a whole number from 1 to 4");
    order = o.get<int>();
  }
  const aero::TestResults res = aero::load_results(db, name);
  if (res.results.empty()) bad(fmt::format("test {}: no run is complete yet (run it first)", name));
  aero::FitSettings fs_;
  fs_.order = order;
  const aero::FitSet fits = aero::fit_test(db, name, fs_);

  json coefficients = json::array();
  std::vector<double> betas = t.beta_deg;
  std::sort(betas.begin(), betas.end());
  for (const char* c : {"CX", "CZ", "Cm", "CL", "CD"}) {
    json points = json::array();
    for (const auto& s : res.samples(c))
      points.push_back({{"alpha_deg", s.alpha_deg},
                        {"beta_deg", s.beta_deg},
                        {"mean", s.value},
                        {"standard_error", finite(s.standard_error)}});
    json curves = json::array();
    json fit = nullptr;
    if (const aero::PolynomialFit* f = fits.find(c)) {
      constexpr int n = 41;
      for (const double b : betas) {
        json a = json::array(), v = json::array();
        for (int k = 0; k < n; ++k) {
          const double al = fits.alpha_min_deg + (fits.alpha_max_deg - fits.alpha_min_deg) * k / (n - 1);
          a.push_back(al);
          v.push_back(f->evaluate(al, b));
        }
        curves.push_back({{"beta_deg", b}, {"alpha_deg", a}, {"value", v}});
      }
      json terms = json::array();
      for (const auto& term : f->terms)
        terms.push_back({term.alpha_power, term.beta_power, term.coefficient, finite(term.standard_error)});
      fit = {{"order", f->options.order},
             {"alpha_center_deg", f->options.alpha_center_deg},
             {"terms", terms},
             {"r_squared", finite(f->r_squared)},
             {"rmse", finite(f->rmse)},
             {"loo_rmse", finite(f->loo_rmse)},
             {"samples", f->samples}};
    }
    coefficients.push_back({{"name", c}, {"points", points}, {"fit", fit}, {"curves", curves}});
  }

  report::ReportOptions ro;
  ro.out_dir = report_dir(t);
  ro.fit_order = order;
  const report::TestReport rep = report::write_test_report(db, name, ro);
  json terminal = json::array();
  for (const auto& v : rep.terminal)
    terminal.push_back({{"altitude_m", v.altitude_m},
                        {"density_kg_m3", v.density_kg_m3},
                        {"airspeed_m_s", v.airspeed_m_s},
                        {"alpha_deg", v.alpha_deg},
                        {"trimmed", v.trimmed}});
  json trim = nullptr, modes = json::array();
  if (rep.analysis) {
    const auto& tr = rep.analysis->trim;
    trim = {{"alpha_deg", rad_to_deg(tr.alpha_rad)},    {"beta_deg", rad_to_deg(tr.beta_rad)},
            {"airspeed_m_s", tr.airspeed_m_s},          {"gamma_deg", rad_to_deg(tr.gamma_rad)},
            {"theta_deg", rad_to_deg(tr.theta_rad)},    {"dCm_dalpha_per_rad", tr.dCm_dalpha_per_rad},
            {"statically_stable", tr.statically_stable}};
    for (const auto& [family, m] :
         {std::pair<const char*, const dynamics::ModalAnalysis*>{"longitudinal", &rep.analysis->longitudinal},
          {"lateral", &rep.analysis->lateral}})
      for (const auto& mode : m->modes)
        modes.push_back({{"family", family},
                         {"name", mode.name},
                         {"re_per_s", mode.eigenvalue.real()},
                         {"im_rad_s", mode.eigenvalue.imag()},
                         {"stable", mode.stable},
                         {"wn_rad_s", mode.wn_rad_s},
                         {"zeta", opt(mode.zeta)},
                         {"period_s", opt(mode.period_s)},
                         {"t_half_s", opt(mode.t_half_s)},
                         {"t_double_s", opt(mode.t_double_s)}});
  }
  json files = json::array();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(ro.out_dir, ec))
    if (e.is_regular_file()) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  return {{"test", name},
          {"alpha_center_deg", fits.alpha_center_deg},
          {"coefficients", coefficients},
          {"trim", trim},
          {"terminal", terminal},
          {"modes", modes},
          {"notes", rep.notes},
          {"report_files", files}};
}

std::pair<std::string, std::string> report_file(const fs::path& db, const std::string& name, const std::string& file) {
  static const std::regex safe(R"([A-Za-z0-9_-]+\.(html|svg|toml|csv))");
  if (!std::regex_match(file, safe)) throw ApiError(404, "no such report file");
  const aero::TestRecord t = find_test(db, name);
  const fs::path p = report_dir(t) / file;
  std::error_code ec;
  if (fs::is_symlink(p, ec) || !fs::is_regular_file(p, ec))
    throw ApiError(404, fmt::format("test {}: no report file {} (make the report first)", name, file));
  std::ifstream in(p, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string ext = p.extension().string();
  const std::string mime = ext == ".html"  ? "text/html; charset=utf-8"
                           : ext == ".svg" ? "image/svg+xml"
                           : ext == ".csv" ? "text/csv; charset=utf-8"
                                           : "text/plain; charset=utf-8";
  return {bytes, mime};
}

namespace {

// The raw appended VTK rectilinear grid of fast-flow (flow/vtk_writer.hpp, UInt64 block headers).
struct Vtr {
  int nx = 0, ny = 0, nz = 0;  // cells (of the piece, for a piece of a .pvtr)
  std::array<int, 3> from{};   // global index of the first cell (a piece; 0 for a whole grid)
  double time_s = 0;
  std::map<std::string, std::vector<float>> cells;  // name → values (components interleaved)
  std::map<std::string, int> components;
  std::vector<double> x, y, z;  // faces
};

std::string attribute(const std::string& tag, const std::string& key) {
  const auto at = tag.find(" " + key + "=\"");
  if (at == std::string::npos) return {};
  const auto from = at + key.size() + 3;
  return tag.substr(from, tag.find('"', from) - from);
}

// The six integers of attribute `key` ("WholeExtent", "<Piece Extent") of a VTK file's text.
std::optional<std::array<int, 6>> extent_of(const std::string& s, const std::string& key) {
  const auto w = s.find(key + "=\"");
  std::array<int, 6> e{};
  if (w == std::string::npos ||
      std::sscanf(s.c_str() + w + key.size() + 2, "%d %d %d %d %d %d", &e[0], &e[1], &e[2], &e[3], &e[4], &e[5]) != 6)
    return std::nullopt;
  return e;
}

Vtr read_vtr(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& why) -> Vtr { throw RuntimeError(fmt::format("{}: {}", file.string(), why)); };
  if (s.find("header_type=\"UInt64\"") == std::string::npos || s.find("encoding=\"raw\"") == std::string::npos)
    return fail("not a raw appended VTK file with UInt64 headers");
  const auto data_tag = s.find("<AppendedData");
  const auto underscore = s.find('_', s.find('>', data_tag));
  if (data_tag == std::string::npos || underscore == std::string::npos) return fail("no appended data");
  const std::size_t base = underscore + 1;
  Vtr v;
  {
    const auto x = extent_of(s, "<Piece Extent");
    if (!x) return fail("no piece extent");
    const auto& e = *x;
    v.nx = e[1] - e[0];
    v.ny = e[3] - e[2];
    v.nz = e[5] - e[4];
    v.from = {e[0], e[2], e[4]};
  }
  if (const auto tv = s.find("Name=\"TimeValue\""); tv != std::string::npos && tv < data_tag)
    v.time_s = std::atof(s.c_str() + s.find('>', tv) + 1);
  auto block = [&](std::size_t offset, std::size_t item, std::size_t count) {
    const std::size_t at = base + offset;
    std::uint64_t bytes = 0;
    if (at + 8 > s.size()) fail("truncated");
    std::memcpy(&bytes, s.data() + at, 8);
    if (bytes != item * count || at + 8 + bytes > s.size()) fail("a block of unexpected size");
    return s.data() + at + 8;
  };
  const std::size_t ncell =
      static_cast<std::size_t>(v.nx) * static_cast<std::size_t>(v.ny) * static_cast<std::size_t>(v.nz);
  for (std::size_t p = s.find("<DataArray"); p != std::string::npos && p < data_tag; p = s.find("<DataArray", p + 1)) {
    const std::string tag = s.substr(p, s.find('>', p) - p);
    if (attribute(tag, "format") != "appended") continue;
    const std::string name = attribute(tag, "Name");
    const std::size_t offset = std::stoull(attribute(tag, "offset"));
    if (attribute(tag, "type") == "Float64") {
      const std::size_t n = name == "x_faces" ? v.nx + 1 : name == "y_faces" ? v.ny + 1 : v.nz + 1;
      std::vector<double> f(n);
      std::memcpy(f.data(), block(offset, 8, n), 8 * n);
      (name == "x_faces" ? v.x : name == "y_faces" ? v.y : v.z) = std::move(f);
    } else if (attribute(tag, "type") == "Float32") {
      const std::string nc = attribute(tag, "NumberOfComponents");
      const int k = nc.empty() ? 1 : std::stoi(nc);
      std::vector<float> f(ncell * static_cast<std::size_t>(k));
      std::memcpy(f.data(), block(offset, 4, f.size()), 4 * f.size());
      v.cells[name] = std::move(f);
      v.components[name] = k;
    }
  }
  if (v.x.size() != static_cast<std::size_t>(v.nx + 1) || v.y.size() != static_cast<std::size_t>(v.ny + 1) ||
      v.z.size() != static_cast<std::size_t>(v.nz + 1) || !v.cells.count("pressure"))
    fail("no pressure or face coordinates");
  return v;
}

// A field file of fast-flow: a .vtr, or a .pvtr of a run on several ranks, its pieces put together.
Vtr read_field(const fs::path& file) {
  if (file.extension() != ".pvtr") return read_vtr(file);
  std::ifstream in(file, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& why) -> Vtr { throw RuntimeError(fmt::format("{}: {}", file.string(), why)); };
  Vtr all;
  {
    const auto x = extent_of(s, "WholeExtent");
    if (!x) return fail("no WholeExtent");
    const auto& e = *x;
    all.nx = e[1] - e[0];
    all.ny = e[3] - e[2];
    all.nz = e[5] - e[4];
  }
  all.x.resize(static_cast<std::size_t>(all.nx + 1));
  all.y.resize(static_cast<std::size_t>(all.ny + 1));
  all.z.resize(static_cast<std::size_t>(all.nz + 1));
  const std::size_t ncell =
      static_cast<std::size_t>(all.nx) * static_cast<std::size_t>(all.ny) * static_cast<std::size_t>(all.nz);
  std::size_t covered = 0;
  for (std::size_t p = s.find("<Piece "); p != std::string::npos; p = s.find("<Piece ", p + 1)) {
    const std::string source = attribute(s.substr(p, s.find('>', p) - p), "Source");
    if (source.empty()) return fail("a piece without a Source");
    const Vtr piece = read_vtr(file.parent_path() / source);
    const std::array<int, 3> n{piece.nx, piece.ny, piece.nz}, whole{all.nx, all.ny, all.nz};
    for (int d = 0; d < 3; ++d)
      if (piece.from[d] < 0 || piece.from[d] + n[d] > whole[d]) return fail(source + " lies outside the whole extent");
    all.time_s = piece.time_s;
    std::copy(piece.x.begin(), piece.x.end(), all.x.begin() + piece.from[0]);
    std::copy(piece.y.begin(), piece.y.end(), all.y.begin() + piece.from[1]);
    std::copy(piece.z.begin(), piece.z.end(), all.z.begin() + piece.from[2]);
    for (const auto& [name, values] : piece.cells) {
      const auto nc = static_cast<std::size_t>(piece.components.at(name));
      auto& target = all.cells[name];
      target.resize(ncell * nc);
      all.components[name] = static_cast<int>(nc);
      for (int k = 0; k < piece.nz; ++k)
        for (int j = 0; j < piece.ny; ++j)
          for (int i = 0; i < piece.nx; ++i) {
            const std::size_t g = static_cast<std::size_t>(i + piece.from[0]) +
                                  static_cast<std::size_t>(all.nx) *
                                      (static_cast<std::size_t>(j + piece.from[1]) +
                                       static_cast<std::size_t>(all.ny) * static_cast<std::size_t>(k + piece.from[2]));
            const std::size_t l =
                static_cast<std::size_t>(i) +
                static_cast<std::size_t>(piece.nx) *
                    (static_cast<std::size_t>(j) + static_cast<std::size_t>(piece.ny) * static_cast<std::size_t>(k));
            std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(l * nc), nc,
                        target.begin() + static_cast<std::ptrdiff_t>(g * nc));
          }
    }
    covered +=
        static_cast<std::size_t>(piece.nx) * static_cast<std::size_t>(piece.ny) * static_cast<std::size_t>(piece.nz);
  }
  if (covered != ncell) return fail(fmt::format("its pieces hold {} of the {} cells", covered, ncell));
  return all;
}

}  // namespace

namespace {

// A run's folder and its last flow field (404 when there is none).
std::pair<fs::path, fs::path> run_field(const fs::path& db, const std::string& name, const std::string& label) {
  const aero::TestRecord t = find_test(db, name);
  std::optional<aero::RunRecord> run;
  for (const auto& r : open_db(db).runs(t.id))
    if (r.label == label) run = r;
  if (!run) throw ApiError(404, fmt::format("test {} has no run {}", name, label));
  const fs::path dir =
      fs::path(run->case_dir).is_absolute() ? fs::path(run->case_dir) : fs::path(t.folder) / run->case_dir;
  fs::path last;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "output" / "fields", ec))
    if ((e.path().extension() == ".vtr" || e.path().extension() == ".pvtr") &&
        (last.empty() || e.path().stem() > last.stem()))
      last = e.path();
  if (last.empty()) throw ApiError(404, fmt::format("run {}: no flow field written (is it complete?)", label));
  return {dir, last};
}

// The bodies of fast-flow's bodies.vtp (raw appended, UInt64 headers): points, triangles.
struct Surface {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::int32_t, 3>> triangles;
};

Surface read_bodies_vtp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& why) { throw RuntimeError(fmt::format("{}: {}", file.string(), why)); };
  if (s.find("header_type=\"UInt64\"") == std::string::npos || s.find("encoding=\"raw\"") == std::string::npos)
    fail("not a raw appended VTK file with UInt64 headers");
  const auto data_tag = s.find("<AppendedData");
  const auto underscore = data_tag == std::string::npos ? data_tag : s.find('_', s.find('>', data_tag));
  if (underscore == std::string::npos) fail("no appended data");
  const std::size_t base = underscore + 1;
  auto block = [&](const std::string& name) {
    const auto at = s.find("Name=\"" + name + "\"");
    if (at == std::string::npos || at > data_tag) fail("no " + name);
    const std::string tag = s.substr(s.rfind('<', at), s.find('>', at) - s.rfind('<', at));
    const std::size_t offset = base + std::stoull(attribute(tag, "offset"));
    std::uint64_t bytes = 0;
    if (offset + 8 > s.size()) fail("truncated");
    std::memcpy(&bytes, s.data() + offset, 8);
    if (offset + 8 + bytes > s.size()) fail("truncated");
    return std::string_view(s.data() + offset + 8, bytes);
  };
  Surface out;
  const auto pts = block("Points");
  out.points.resize(pts.size() / 24);
  for (std::size_t k = 0; k < out.points.size(); ++k) std::memcpy(out.points[k].data(), pts.data() + 24 * k, 24);
  const auto conn = block("connectivity"), offs = block("offsets");
  std::vector<std::int32_t> c(conn.size() / 4), o(offs.size() / 4);
  std::memcpy(c.data(), conn.data(), 4 * c.size());
  std::memcpy(o.data(), offs.data(), 4 * o.size());
  std::int32_t from = 0;
  for (const std::int32_t to : o) {
    if (to - from != 3 || to > static_cast<std::int32_t>(c.size())) fail("a polygon that is not a triangle");
    std::array<std::int32_t, 3> t{c[static_cast<std::size_t>(from)], c[static_cast<std::size_t>(from) + 1],
                                  c[static_cast<std::size_t>(from) + 2]};
    for (const auto i : t)
      if (i < 0 || i >= static_cast<std::int32_t>(out.points.size())) fail("a vertex index out of range");
    out.triangles.push_back(t);
    from = to;
  }
  return out;
}

// The index of the cell of [faces] holding x (clamped to the grid).
int cell_of(const std::vector<double>& faces, double x) {
  const auto it = std::upper_bound(faces.begin(), faces.end(), x);
  const auto i = static_cast<int>(it - faces.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(faces.size()) - 2);
}

}  // namespace

json surface_pressure(const fs::path& db, const std::string& name, const std::string& label) {
  const auto [dir, field] = run_field(db, name, label);
  const fs::path vtp = field.parent_path() / "bodies.vtp";
  if (!fs::is_regular_file(vtp)) throw ApiError(404, fmt::format("run {}: no bodies.vtp beside its field", label));
  const Surface surf = read_bodies_vtp(vtp);
  const Vtr v = read_field(field);
  const auto& p = v.cells.at("pressure");
  const auto solid = v.cells.find("solid");
  auto index = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(v.nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(v.ny) * k);
  };
  json positions = json::array(), indices = json::array(), pressure = json::array();
  for (const auto& x : surf.points)
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(x(k)));
  double lo = INFINITY, hi = -INFINITY;
  std::size_t unsampled = 0;
  for (const auto& t : surf.triangles) {
    for (const auto i : t) indices.push_back(i);
    const Eigen::Vector3d a = surf.points[static_cast<std::size_t>(t[0])],
                          b = surf.points[static_cast<std::size_t>(t[1])],
                          c = surf.points[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d centre = (a + b + c) / 3;
    Eigen::Vector3d n = (b - a).cross(c - a);
    n = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
    // the first fluid cell outward along the normal, within three cells of the surface
    double value = NAN;
    int i = cell_of(v.x, centre.x()), j = cell_of(v.y, centre.y()), k = cell_of(v.z, centre.z());
    const double h = v.x[static_cast<std::size_t>(i) + 1] - v.x[static_cast<std::size_t>(i)];
    for (int step = 1; step <= 6 && !std::isfinite(value); ++step) {
      const Eigen::Vector3d q = centre + 0.5 * step * h * n;
      i = cell_of(v.x, q.x());
      j = cell_of(v.y, q.y());
      k = cell_of(v.z, q.z());
      const std::size_t cell = index(i, j, k);
      if (solid == v.cells.end() || solid->second[cell] < 0.5) value = p[cell];
    }
    if (!std::isfinite(value)) ++unsampled;
    pressure.push_back(finite(value));
    if (std::isfinite(value)) {
      lo = std::min(lo, value);
      hi = std::max(hi, value);
    }
  }
  const aero::RunDescriptor d = aero::read_run_descriptor(dir);
  const double q = 0.5 * d.inputs.density_kg_m3 * d.inputs.airspeed_m_s * d.inputs.airspeed_m_s;
  return {{"test", name},
          {"label", label},
          {"file", field.filename().string()},
          {"time_s", v.time_s},
          {"triangles", surf.triangles.size()},
          {"positions_m", positions},
          {"indices", indices},
          {"pressure_pa", pressure},
          {"unsampled", unsampled},
          {"min", finite(lo)},
          {"max", finite(hi)},
          {"dynamic_pressure_pa", q}};
}

json flow_slice(const fs::path& db, const std::string& name, const std::string& label) {
  const auto [dir, last] = run_field(db, name, label);
  const Vtr v = read_field(last);
  const aero::RunDescriptor d = aero::read_run_descriptor(dir);
  // the cell row whose centre is nearest the cg's y
  int j = 0;
  for (int k = 1; k < v.ny; ++k)
    if (std::abs(0.5 * (v.y[k] + v.y[k + 1]) - d.cg_m.y()) <
        std::abs(0.5 * (v.y[static_cast<std::size_t>(j)] + v.y[static_cast<std::size_t>(j) + 1]) - d.cg_m.y()))
      j = k;
  const auto& p = v.cells.at("pressure");
  const auto solid_it = v.cells.find("solid");
  json rows = json::array(), solid = json::array(), xs = json::array(), zs = json::array();
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < v.nx; ++i)
    xs.push_back(0.5 * (v.x[static_cast<std::size_t>(i)] + v.x[static_cast<std::size_t>(i) + 1]));
  for (int k = 0; k < v.nz; ++k)
    zs.push_back(0.5 * (v.z[static_cast<std::size_t>(k)] + v.z[static_cast<std::size_t>(k) + 1]));
  for (int k = 0; k < v.nz; ++k) {
    json row = json::array(), srow = json::array();
    for (int i = 0; i < v.nx; ++i) {
      const std::size_t c =
          static_cast<std::size_t>(i) +
          static_cast<std::size_t>(v.nx) *
              (static_cast<std::size_t>(j) + static_cast<std::size_t>(v.ny) * static_cast<std::size_t>(k));
      const double x = p[c];
      const bool in_body = solid_it != v.cells.end() && solid_it->second[c] > 0.5;
      row.push_back(x);
      srow.push_back(in_body ? 1 : 0);
      if (!in_body && std::isfinite(x)) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    rows.push_back(row);
    solid.push_back(srow);
  }
  return {{"test", name},
          {"label", label},
          {"file", last.filename().string()},
          {"time_s", v.time_s},
          {"nx", v.nx},
          {"nz", v.nz},
          {"y_m", 0.5 * (v.y[static_cast<std::size_t>(j)] + v.y[static_cast<std::size_t>(j) + 1])},
          {"x_m", xs},
          {"z_m", zs},
          {"pressure_pa", rows},
          {"solid", solid},
          {"min", finite(lo)},
          {"max", finite(hi)},
          {"cg_m", {d.cg_m.x(), d.cg_m.y(), d.cg_m.z()}}};
}

}  // namespace fast::gui::aero_api
