#include "flow/run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"
#include "core/signals.hpp"
#include "flow/case.hpp"
#include "flow/checkpoint.hpp"
#include "flow/field_statistics.hpp"
#include "flow/force_statistics.hpp"
#include "flow/immersed_case.hpp"
#include "flow/probes.hpp"
#include "flow/rank_io.hpp"
#include "flow/sgs_models.hpp"
#include "flow/sgs_output_fields.hpp"
#include "flow/sharp_forcing.hpp"
#include "flow/vtk_writer.hpp"

namespace fast::flow {

std::int64_t peak_rss_bytes() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return static_cast<std::int64_t>(r.ru_maxrss) * 1024;
}

namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

const std::vector<std::string> history_columns = {"step",
                                                  "t",
                                                  "dt",
                                                  "cfl",
                                                  "kinetic_energy",
                                                  "max_divergence",
                                                  "max_speed",
                                                  "dt_convective",
                                                  "dt_viscous",
                                                  "wall_s",
                                                  "sgs_coefficient"};
const std::vector<std::string> probe_columns = {"step", "t", "x", "y", "z", "u", "v", "w", "p"};

// Rows of a CSV table kept in memory and rewritten atomically (a restart keeps the rows up to the
// checkpoint's step, column 0).
struct Table {
  fs::path path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void resume(std::int64_t up_to_step) {
    if (!fs::exists(path)) return;
    CsvTable t = read_csv(path);
    for (auto& r : t.rows)
      if (!r.empty() && r[0] <= static_cast<double>(up_to_step)) {
        // a file written by an older version with fewer columns: the new ones are NaN there
        if (r.size() < columns.size()) r.resize(columns.size(), std::numeric_limits<double>::quiet_NaN());
        rows.push_back(r);
      }
  }
  // Keep the rows whose column 0 (a time, s) is not after t (forces.csv).
  void resume_time(double t) {
    if (!fs::exists(path)) return;
    CsvTable tab = read_csv(path);
    for (auto& r : tab.rows)
      if (!r.empty() && r[0] <= t * (1 + 1e-12)) rows.push_back(r);
  }
  void write() const { write_file_atomic(path, format_csv(columns, rows)); }
};

struct Outputs {
  fs::path dir;
  Table history;
  std::vector<Table> probes;
  std::optional<Table> forces;          // with bodies only
  std::optional<Table> forces_surface;  // [forces] surface_check: the forcing integral's surface split
  std::unique_ptr<PvdSeries> pvd;
  const FieldStatistics* statistics = nullptr;  // [statistics]: mean fields and profiles
  double density = 1.0;
};

// Collective on several ranks: each value comes from the rank that owns its stencil, summed with
// the other ranks' -0.0 (sample_point_share()), so every rank gets the rows.
void sample_probes(const FlowCase& c, const FlowSolver& s, Outputs& out) {
  const auto& st = s.state();
  if (s.block().reducer.ranks() > 1) {
    std::vector<double> v;
    for (const auto& probe : c.probes)
      for (const auto& x : probe.points)
        for (double q : sample_point_share(s, x)) v.push_back(q);
    s.block().reducer.sum(v);
    std::size_t at = 0;
    for (std::size_t p = 0; p < c.probes.size(); ++p)
      for (const auto& x : c.probes[p].points) {
        out.probes[p].rows.push_back({static_cast<double>(st.step), st.time, x[0], x[1], x[2], v[at], v[at + 1],
                                      v[at + 2], c.density * v[at + 3]});
        at += 4;
      }
    return;
  }
  for (std::size_t p = 0; p < c.probes.size(); ++p)
    for (const auto& x : c.probes[p].points) {
      Sample v = sample_point(s, x);
      out.probes[p].rows.push_back({static_cast<double>(st.step), st.time, x[0], x[1], x[2], v.velocity[0],
                                    v.velocity[1], v.velocity[2], c.density * v.pressure});
    }
}

// The output fields of this rank's block (the whole grid on one rank), read at write time.
// Collective (the gradients of the LES fields exchange halos).
std::vector<VtkCellField> output_fields(const FlowCase& c, const FlowSolver& s, const ImmersedSetup& imm,
                                        const FieldStatistics& statistics) {
  const auto& st = s.state();
  std::vector<VtkCellField> f;
  f.push_back({"velocity", 3, [&](std::size_t i, std::size_t j, std::size_t k, int comp) {
                 return s.cell_velocity(int(i), int(j), int(k))[comp];
               }});
  f.push_back({"pressure", 1, [&](std::size_t i, std::size_t j, std::size_t k, int) {
                 return c.density * st.p(int(i), int(j), int(k));
               }});
  f.push_back({"vorticity", 3, [&](std::size_t i, std::size_t j, std::size_t k, int comp) {
                 return cell_vorticity(s, int(i), int(j), int(k))[comp];
               }});
  if (const Field* nu = s.effective_viscosity())
    f.push_back({"nu_effective", 1,
                 [nu](std::size_t i, std::size_t j, std::size_t k, int) { return (*nu)(int(i), int(j), int(k)); }});
  // swirl strength, Q criterion, nu_t and the solid mask (sgs_output_fields.hpp)
  for (auto& extra :
       les_output_fields(s.block(), st.u, imm.bodies.empty() ? nullptr : &imm.mask.cell_body, s.eddy_viscosity()))
    f.push_back(std::move(extra));
  if (statistics.enabled())
    for (auto& mean : statistics.vtk_fields(c.density)) f.push_back(std::move(mean));
  return f;
}

// The fields of a step, named after it: one rank, fields/<case>_<step>.vtr; several, each rank's
// block as fields/<case>_<step>/piece_<rank>.vtr and rank 0's fields/<case>_<step>.pvtr over them.
struct FieldWrite {
  std::string stem;
  std::vector<VtkCellField> fields;
  std::vector<VtkPiece> pieces;  // every rank's block (several ranks)
  VtkOptions options;
};

// Collective: the fields and the piece table of every rank.
FieldWrite prepare_fields(const FlowCase& c, const FlowSolver& s, const ImmersedSetup& imm,
                          const FieldStatistics& statistics) {
  const Block& b = s.block();
  FieldWrite w;
  w.stem = fmt::format("{}_{:08d}", c.name, s.state().step);
  w.fields = output_fields(c, s, imm, statistics);
  w.options.time = s.state().time;
  const int ranks = b.reducer.ranks();
  if (ranks == 1) return w;
  w.options.piece_offset = b.offset;
  w.options.whole_cells = b.global;
  std::vector<double> table(6 * static_cast<std::size_t>(ranks), 0.0);
  for (int d = 0; d < 3; ++d) {
    table[6 * static_cast<std::size_t>(b.reducer.rank()) + static_cast<std::size_t>(d)] = b.offset[d];
    table[6 * static_cast<std::size_t>(b.reducer.rank()) + 3 + static_cast<std::size_t>(d)] = b.local[d];
  }
  b.reducer.sum(table);
  for (int r = 0; r < ranks; ++r) {
    VtkPiece p;
    for (int d = 0; d < 3; ++d) {
      p.offset[d] = static_cast<int>(table[6 * static_cast<std::size_t>(r) + static_cast<std::size_t>(d)]);
      p.cells[d] = static_cast<int>(table[6 * static_cast<std::size_t>(r) + 3 + static_cast<std::size_t>(d)]);
    }
    p.file = fmt::format("{}/piece_{:04d}.vtr", w.stem, r);
    w.pieces.push_back(std::move(p));
  }
  return w;
}

// This rank's file: the whole .vtr on one rank (added to the series), its piece on several.
void write_field_file(const FlowSolver& s, const FieldWrite& w, Outputs& out) {
  const Block& b = s.block();
  const auto& g = s.grid();
  if (w.pieces.empty()) {
    const fs::path file = out.dir / "fields" / (w.stem + ".vtr");
    write_vtr(file, g.axes[0].faces, g.axes[1].faces, g.axes[2].faces, w.fields, w.options);
    out.pvd->add(s.state().time, file);
    return;
  }
  std::array<std::span<const double>, 3> faces;
  for (int d = 0; d < 3; ++d)
    faces[d] = std::span<const double>(g.axes[d].faces)
                   .subspan(static_cast<std::size_t>(b.offset[d]), static_cast<std::size_t>(b.local[d]) + 1);
  const fs::path file = out.dir / "fields" / w.pieces[static_cast<std::size_t>(b.reducer.rank())].file;
  std::error_code ec;  // every rank makes the folder: another may have made it first
  fs::create_directories(file.parent_path(), ec);
  if (ec && !fs::is_directory(file.parent_path()))
    throw RuntimeError(fmt::format("cannot create {}: {}", file.parent_path().string(), ec.message()));
  write_vtr(file, faces[0], faces[1], faces[2], w.fields, w.options);
}

// Rank 0, after every piece is written: the .pvtr over them, added to the series.
void write_field_index(const FlowSolver& s, const FieldWrite& w, Outputs& out) {
  const fs::path file = out.dir / "fields" / (w.stem + ".pvtr");
  write_pvtr(file, s.block().global, w.pieces, w.fields, w.options);
  out.pvd->add(s.state().time, file);
}

void write_tables(Outputs& out) {
  out.history.write();
  if (out.forces) out.forces->write();
  if (out.forces_surface) out.forces_surface->write();
  for (auto& p : out.probes) p.write();
  if (out.statistics) out.statistics->write_profile(out.dir / "statistics", out.density);
}

nlohmann::json grid_json(const Grid& g) {
  GridReport r = grid_report(g);
  nlohmann::json j;
  const char* names[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d)
    j[names[d]] = {{"cells", g.n(d)},
                   {"min_m", g.axes[d].min()},
                   {"max_m", g.axes[d].max()},
                   {"min_spacing_m", r.min_spacing[d]},
                   {"max_spacing_m", r.max_spacing[d]},
                   {"max_growth_ratio", r.max_growth[d]}};
  j["max_aspect_ratio"] = r.max_aspect_ratio;
  return j;
}

// The bodies as surfaces in the same frame as the fields, for ParaView.
void write_bodies_vtp(const ImmersedSetup& imm, const fs::path& path) {
  mesh::TriangleMesh<frame::Cfd> all;
  for (const auto& b : imm.bodies) {
    mesh::TriangleMesh<frame::Cfd> m = b.surface;
    m.tag_names = {b.name};
    m.tags.assign(m.triangles.size(), 0);
    all.append(m);
  }
  write_vtp(path, all);
}

// The output tables of the case; on a restart they keep the rows up to the checkpoint. files =
// false (the ranks other than 0 of a run on several ranks): the history and probe tables in memory
// only, no folder, no resumed rows, no series.
Outputs open_outputs(const FlowCase& c, const ImmersedSetup& imm, const FieldStatistics& statistics,
                     const std::optional<ForceReference>& reference, const fs::path& dir, const FlowState* resumed,
                     bool files = true) {
  if (files) {
    fs::create_directories(dir / "probes");
    if (c.output.vtk) fs::create_directories(dir / "fields");
  }
  Outputs out;
  out.dir = dir;
  out.statistics = statistics.enabled() ? &statistics : nullptr;
  out.density = c.density;
  out.history = Table{dir / "history.csv", history_columns, {}};
  for (const auto& p : c.probes) out.probes.push_back(Table{dir / "probes" / (p.name + ".csv"), probe_columns, {}});
  if (!files) return out;
  if (!imm.bodies.empty()) {
    out.forces = Table{dir / "forces.csv", forces_columns(imm.bodies, reference.has_value()), {}};
    if (imm.surface_check || imm.surface_integral) {
      // t, then per body <name>_F{x,y,z}_{pressure,convective,viscous} and <name>_F{x,y,z}_residual, N
      std::vector<std::string> cols{"t"};
      for (const auto& b : imm.bodies)
        for (const char* part : {"pressure", "convective", "viscous", "residual"})
          for (const char* axis : {"x", "y", "z"}) cols.push_back(fmt::format("{}_F{}_{}", b.name, axis, part));
      out.forces_surface = Table{dir / "forces_surface.csv", cols, {}};
    }
    if (c.output.vtk) write_bodies_vtp(imm, dir / "fields" / "bodies.vtp");
  }
  if (!resumed) {
    out.pvd = std::make_unique<PvdSeries>(dir / "fields.pvd");
    return out;
  }
  out.history.resume(resumed->step);
  for (auto& p : out.probes) p.resume(resumed->step);
  if (out.forces_surface) out.forces_surface->resume_time(resumed->time);
  if (out.forces) {
    out.forces->resume_time(resumed->time);
    // the coefficient columns of the resumed rows follow the current reference
    for (auto& row : out.forces->rows)
      if (reference)
        append_coefficients(row, imm.bodies.size() + 1, *reference);
      else
        row.resize(std::min(row.size(), 1 + 6 * (imm.bodies.size() + 1)));
  }
  out.pvd = std::make_unique<PvdSeries>(PvdSeries::resume(dir / "fields.pvd", resumed->time));
  return out;
}

// Δt of the next step: fixed, or adaptive from the limits of the current velocity.
double choose_dt(const FlowCase& c, const FlowState& st, const StepLimits& lim, bool impulsive_start) {
  const double t_end = c.time.end, eps = 1e-12 * t_end;
  double dt = c.solver.dt ? *c.solver.dt : std::min(lim.dt(), c.solver.dt_max);
  // an impulsive start past bodies: the first projection turns the initial field into a flow around
  // them, about twice as fast next to them as the Δt of the initial field assumed; the first step
  // is taken at half that Δt
  if (!c.solver.dt && impulsive_start) dt *= 0.5;
  if (st.time + dt > t_end - eps) return t_end - st.time;
  // adaptive steps: the last two share the remainder rather than leave a sliver for the last one
  // (a step far shorter than the one before puts a spike into the forcing force, forces.csv)
  if (!c.solver.dt && st.time + 2 * dt > t_end - eps) return 0.5 * (t_end - st.time);
  return dt;
}

// Why the flow is taken to have blown up (a non-finite field or a Courant number beyond the
// limit), or nothing.
std::optional<std::string> blow_up(const FlowCase& c, double cfl, double kinetic_energy) {
  if (!std::isfinite(kinetic_energy) || !std::isfinite(cfl)) return std::string("non-finite velocity");
  if (cfl > c.time.cfl_limit)
    return fmt::format("Courant number {:.3g} beyond time.cfl_limit = {}", cfl, c.time.cfl_limit);
  return std::nullopt;
}

// The rows a finished step adds to the tables (history on the case's step grid, loads, surface
// split, probes), and its contribution to the running statistics.
void record_step(const FlowCase& c, const FlowSolver& solver, const ImmersedSetup& imm,
                 const std::optional<ForceReference>& reference, FieldStatistics& statistics, double dt,
                 const StepLimits& lim_step, double cfl, double ke, double wall_s, Outputs& out) {
  const auto& st = solver.state();
  const double eps = 1e-12 * c.time.end;
  // rows on multiples of history_every (the same steps whether or not the run was restarted)
  if (st.step % c.output.history_every == 0 || st.time >= c.time.end - eps)
    out.history.rows.push_back({static_cast<double>(st.step), st.time, dt, cfl, ke, solver.max_divergence(),
                                solver.max_speed(), lim_step.convective, lim_step.viscous, wall_s,
                                solver.eddy_viscosity_coefficient()});
  if (imm.surface_integral) {  // collective: every rank integrates its share of the triangles
    const auto parts =
        triangle_surface_loads(solver.block(), solver.grid(), imm.bodies, st.u, st.p, solver.settings().nu);
    std::vector<double> row{st.time};
    for (std::size_t b = 0; b < imm.bodies.size(); ++b) {
      const auto& m = solver.last_loads()[b].momentum;
      const Eigen::Vector3d residual = Eigen::Vector3d(m[0], m[1], m[2]) - parts[b].force();
      for (const Eigen::Vector3d& v : {parts[b].pressure, parts[b].convective, parts[b].viscous, residual})
        for (int a = 0; a < 3; ++a) row.push_back(c.density * v[a]);
    }
    if (out.forces_surface) out.forces_surface->rows.push_back(std::move(row));
  } else if (out.forces_surface && imm.surface_check->ready()) {
    std::vector<double> row{st.time};
    for (std::size_t b = 0; b < imm.bodies.size(); ++b) {
      const SurfaceLoad& l = imm.surface_check->breakdown()[b];
      for (const Eigen::Vector3d& v : {l.pressure, l.convective, l.viscous, imm.surface_check->residual()[b]})
        for (int a = 0; a < 3; ++a) row.push_back(c.density * v[a]);
    }
    out.forces_surface->rows.push_back(std::move(row));
  }
  if (out.forces)
    out.forces->rows.push_back(
        forces_row(st.time, imm.bodies, solver.last_loads(), c.density, reference ? &*reference : nullptr));
  statistics.after_step(solver);
  if (c.output.probe_every > 0 && st.step % c.output.probe_every == 0) sample_probes(c, solver, out);
}

// summary.json of the run (layout in docs/flow.md); kinetic_energy and max_divergence of the final
// state (m^2/s^2, 1/s), computed by all ranks beforehand.
nlohmann::json summary_json(const FlowCase& c, const FlowSolver& solver, const RunResult& result, const Outputs& out,
                            const std::optional<ForceReference>& reference, const std::string& failure,
                            double kinetic_energy, double max_divergence) {
  const auto& tm = solver.timings();
  nlohmann::json j;
  j["case"] = c.name;
  j["status"] = result.status;
  j["cells"] = c.grid.cells();
  j["steps"] = result.steps;
  j["final_step"] = result.final_step;
  j["t_s"] = result.time;
  j["wall_s"] = result.wall_s;
  j["ns_per_cell_step"] = result.ns_per_cell_step;
  j["peak_rss_bytes"] = peak_rss_bytes();
  j["solver_bytes_per_cell"] = static_cast<double>(solver.bytes_allocated()) / static_cast<double>(c.grid.cells());
  j["threads"] = omp_get_max_threads();
  j["ranks"] = solver.block().reducer.ranks();
  j["pressure_method"] = solver.pressure_method();
  j["time_split_s"] = {
      {"momentum", tm.momentum_s}, {"subgrid", tm.subgrid_s}, {"pressure", tm.pressure_s}, {"other", tm.other_s}};
  j["kinetic_energy"] = kinetic_energy;
  j["max_divergence"] = max_divergence;
  j["grid"] = grid_json(c.grid);
  // statistics of the whole force history (a restart's resumed rows included), docs/flow.md
  if (out.forces) {
    try {
      j["forces"] = force_statistics(out.forces->columns, out.forces->rows, reference ? &*reference : nullptr,
                                     c.immersed.forces.average_from_s);
    } catch (const Error& e) {  // e.g. a given start that leaves too few samples: the run itself stands
      log::warn("force statistics: {}", e.what());
      j["forces"] = {{"samples", out.forces->rows.size()}, {"error", e.what()}};
    }
  }
  if (!failure.empty()) j["error"] = failure;
  return j;
}

}  // namespace

RunResult run_flow_case(const RunOptions& opt) {
  // several ranks (started by mpirun): rank 0 writes every output, from the state gathered into
  // a whole-grid solver; the decisions around the writes are rank 0's, broadcast (rank_io.hpp)
  const RankGroup ranks;
  // 1. read and validate everything before any work (every rank reads the case)
  Config cfg = Config::from_file(opt.case_file, opt.overrides);
  FlowCase c = read_case(cfg);
  check_forces_case(c.immersed.forces, c.time.end);
  const std::optional<ForceReference> force_reference =
      resolve_force_reference(c.immersed.forces.reference, c.boundaries, c.density);
  const fs::path dir = opt.output_dir.empty() ? fs::path(c.name + "-out") : opt.output_dir;
  const fs::path checkpoint = dir / "checkpoint.bin";
  if (opt.restart && !ranks.agree(fs::exists(checkpoint)))
    throw InputError(ErrorContext{.file = checkpoint.string(),
                                  .key = "--restart",
                                  .detail = "no checkpoint to restart from in the output folder"});
  log::info("{}", grid_report(c.grid).text());

  // 2. the solver (allocates every work array once), bodies and subgrid model, the initial state
  FlowSolver solver(c.grid, c.boundaries, c.solver);
  // several ranks: rank 0's whole-grid copy of the state, the one the outputs are written from
  std::unique_ptr<FlowSolver> whole;
  if (ranks.several() && ranks.root()) {
    SolverSettings one = c.solver;
    one.single_rank = true;
    whole = std::make_unique<FlowSolver>(c.grid, c.boundaries, one);
    // it never steps; a model gives it the ν_t field that the outputs and checkpoints carry
    if (c.immersed.les.model != LesCase::Model::none)
      whole->set_eddy_viscosity(std::make_unique<VremanModel>(c.immersed.les.vreman));
  }
  const FlowSolver& io = whole ? *whole : solver;  // what rank 0 writes
  ImmersedSetup imm = setup_immersed(c.immersed, solver);
  // time averages ([statistics]) of this rank's block; several ranks: rank 0's whole-grid copy writes
  FieldStatistics statistics(c.statistics, c.grid, solver.block().local);
  std::unique_ptr<FieldStatistics> whole_statistics;
  if (whole) whole_statistics = std::make_unique<FieldStatistics>(c.statistics, c.grid);
  FieldStatistics& io_statistics = whole_statistics ? *whole_statistics : statistics;
  auto gather_statistics_now = [&] {
    if (ranks.several()) gather_statistics(statistics, solver.block(), whole_statistics.get());
  };
  auto gather = [&] {
    if (ranks.several()) gather_state(solver, whole.get());
    gather_statistics_now();
  };
  if (opt.restart) {
    if (ranks.several()) {
      ranks.on_root([&] { read_checkpoint(checkpoint, *whole, &io_statistics); });
      scatter_state(whole.get(), solver);
      scatter_statistics(whole_statistics.get(), solver.block(), statistics);
    } else {
      read_checkpoint(checkpoint, solver, &statistics);
    }
    log::info("restarted from {} at step {}, t = {} s", checkpoint.string(), solver.state().step, solver.state().time);
  } else {
    apply_initial_condition(c.initial, solver);
    if (!imm.bodies.empty()) {  // no start-up impulse in the loads
      impose_bodies(solver.block(), solver.grid(), imm.bodies, imm.mask, solver.state().u);
      solver.apply_boundaries();
    }
  }
  check_time_step(c, solver);
  log::info("pressure solver: {}", solver.pressure_method());

  // 3. outputs
  Outputs out;
  ranks.on_root([&] {
    cfg.write_resolved(dir / "case.resolved.toml");
    out = open_outputs(c, imm, io_statistics, force_reference, dir, opt.restart ? &solver.state() : nullptr);
  });
  if (!ranks.root()) out = open_outputs(c, imm, statistics, force_reference, dir, nullptr, false);
  auto& st = solver.state();
  const std::int64_t start_step = st.step;
  bool initial_fields = false;  // written once the writers below exist
  if (!opt.restart) {
    if (!c.probes.empty()) sample_probes(c, solver, out);
    initial_fields = c.output.vtk && c.output.vtk_interval > 0;
  }

  // 4. the time loop: Δt, step, blow-up check, outputs
  install_stop_handlers();
  const auto t0 = clock_type::now();
  auto wall = [&] { return std::chrono::duration<double>(clock_type::now() - t0).count(); };
  // rank 0's wall clock, for the decisions every rank must take alike (checkpoint and table writes)
  auto agreed_wall = [&] { return ranks.broadcast(wall()); };
  double last_checkpoint_wall = 0.0, last_table_wall = 0.0;
  double next_vtk = c.output.vtk_interval > 0
                        ? (std::floor(st.time / c.output.vtk_interval + 1e-9) + 1) * c.output.vtk_interval
                        : 1e300;
  std::int64_t last_checkpoint_step = start_step;
  const double t_end = c.time.end, eps = 1e-12 * t_end;
  std::unique_ptr<Progress> progress;
  if (opt.progress && ranks.root()) progress = std::make_unique<Progress>(c.name, 1000, "permille of t_end");
  RunResult result;
  result.output_dir = dir;
  result.status = "completed";
  std::string failure;
  // A write of the run's outputs (by rank 0; every rank learns how it went); one that fails (a full
  // disk: RuntimeError naming the file and the cause) fails the run with its message, status
  // "failed". After a failure (or a blow-up) writes are best effort: a second error is logged, never
  // thrown over the first. Returns whether it worked.
  // every_rank: each rank writes (its piece of the fields); the lowest failing rank's error counts.
  auto guarded_write = [&](auto&& write, bool every_rank = false) {
    bool ok = true;
    std::string error;
    if (every_rank || ranks.root()) {
      try {
        write();
      } catch (const RuntimeError& e) {
        ok = false;
        error = e.what();
      } catch (const std::exception& e) {
        if (!ranks.several()) throw;  // one rank: as before, not a write failure
        ok = false;                   // several: the other ranks must learn of it
        error = e.what();
      }
    }
    if (!ok && error.empty()) error = "a write failed";
    if (every_rank) {
      error = ranks.first_error(error);
      if (error.empty()) return true;
    } else {
      if (ranks.agree(ok)) return true;
      error = ranks.broadcast(error);
    }
    if (failure.empty()) {
      // this run's checkpoint, or the one it restarted from (a fresh run's old file is not its own)
      failure = last_checkpoint_step > start_step || opt.restart
                    ? fmt::format("{}; stopped at step {}, the last checkpoint ({}, step {}) is kept", error, st.step,
                                  checkpoint.string(), last_checkpoint_step)
                    : fmt::format("{}; stopped at step {}, no checkpoint written", error, st.step);
      result.status = "failed";
    } else {
      log::warn("after the failure, not written either: {}", error);
    }
    return false;
  };
  auto write_fields_now = [&] {  // collective; no gather: every rank writes its own block
    const FieldWrite w = prepare_fields(c, solver, imm, statistics);
    if (!guarded_write([&] { write_field_file(solver, w, out); }, true)) return false;
    return w.pieces.empty() || guarded_write([&] { write_field_index(solver, w, out); });
  };
  auto write_tables_now = [&] {  // the profile of [statistics] from the sums of this step
    gather_statistics_now();
    return guarded_write([&] { write_tables(out); });
  };
  if (initial_fields) write_fields_now();  // a failure fails the run before its first step
  StepLimits lim = solver.limits();        // of the current velocity; recomputed once after each step
  while (failure.empty() && st.time < t_end - eps) {
    if (c.time.max_steps > 0 && st.step >= c.time.max_steps) break;
    if (ranks.any(stop_requested())) {
      result.status = "interrupted";
      break;
    }
    const StepLimits lim_step = lim;
    const double dt = choose_dt(c, st, lim_step, !opt.restart && st.step == start_step && !imm.bodies.empty());
    solver.step(dt);
    lim = solver.limits();
    const double cfl = lim.convective >= 1e30 ? 0.0 : dt * c.solver.cfl / lim.convective;
    const double ke = solver.kinetic_energy();
    if (const auto why = blow_up(c, cfl, ke)) {
      failure =
          fmt::format("flow blew up at step {} (t = {:.6g} s): {}; the last good checkpoint ({}, step {}) is kept",
                      st.step, st.time, *why, checkpoint.string(), last_checkpoint_step);
      result.status = "blow-up";
      break;
    }
    record_step(c, solver, imm, force_reference, statistics, dt, lim_step, cfl, ke, wall(), out);
    if (c.output.vtk && st.time >= next_vtk - eps) {
      if (!write_fields_now()) break;
      while (next_vtk <= st.time + eps) next_vtk += c.output.vtk_interval;
    }
    const bool ck_steps = c.output.checkpoint_every > 0 && st.step % c.output.checkpoint_every == 0;
    if (ck_steps || agreed_wall() - last_checkpoint_wall > c.output.checkpoint_wall_interval) {
      // tables before the checkpoint: a kill between the two leaves rows past the older checkpoint,
      // which a restart drops and writes again; the other order would lose rows
      if (!write_tables_now()) break;
      last_table_wall = agreed_wall();
      gather();
      if (!guarded_write([&] { write_checkpoint(checkpoint, io, &io_statistics); })) break;
      last_checkpoint_wall = agreed_wall();
      last_checkpoint_step = st.step;
    } else if (agreed_wall() - last_table_wall > 10.0) {
      if (!write_tables_now()) break;
      last_table_wall = agreed_wall();
    }
    if (progress)
      progress->update(static_cast<std::int64_t>(1000.0 * st.time / t_end),
                       fmt::format("step {} t {:.4g} s cfl {:.2f}", st.step, st.time, cfl));
  }
  if (progress) progress->finish();

  // 5. final outputs: a blow-up keeps the last good checkpoint and writes no fields; a run stopped
  //    before t_end (interrupt, time.max_steps) writes its checkpoint but no extra samples, so that
  //    the resumed run's outputs are an uninterrupted run's, row for row; a failed write keeps the
  //    previous checkpoint, and the tables and summary.json ("failed", the error) are best effort
  //    (tables before the checkpoint, as in the loop)
  result.wall_s = wall();
  if (failure.empty() && st.time >= t_end - eps) {
    // rank 0 holds the resumed rows and the series: its view decides
    if (ranks.agree(ranks.root() && !c.probes.empty() &&
                    (out.probes.empty() || out.probes[0].rows.empty() ||
                     out.probes[0].rows.back()[0] != static_cast<double>(st.step))))
      sample_probes(c, solver, out);
    if (ranks.agree(ranks.root() && c.output.vtk &&
                    (out.pvd->entries().empty() || out.pvd->entries().back().time < st.time))) {
      write_fields_now();
    }
  }
  write_tables_now();
  if (failure.empty()) {
    gather();
    guarded_write([&] { write_checkpoint(checkpoint, io, &io_statistics); });
  }
  const double final_energy = solver.kinetic_energy(), final_divergence = solver.max_divergence();
  result.steps = st.step - start_step;
  result.final_step = st.step;
  result.time = st.time;
  result.ns_per_cell_step =
      result.steps > 0 ? 1e9 * result.wall_s / (static_cast<double>(c.grid.cells()) * result.steps) : 0.0;
  guarded_write([&] {
    write_file_atomic(
        dir / "summary.json",
        summary_json(c, solver, result, out, force_reference, failure, final_energy, final_divergence).dump(2) + "\n");
  });
  if (!failure.empty()) throw RuntimeError(failure);
  log::info("{}: {} steps to t = {:.6g} s in {:.2f} s ({:.1f} ns/cell/step); outputs in {}", result.status,
            result.steps, st.time, result.wall_s, result.ns_per_cell_step, dir.string());
  return result;
}

}  // namespace fast::flow
