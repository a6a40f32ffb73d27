// fast-flow CASE.toml [--set key=value]... [-o OUTDIR] [--restart] [--ranks-layout PYxPZ]
// Runs an incompressible flow case (schema: docs/flow.md). Exit codes: 0 done, 1 run-time failure
// (blow-up), 2 bad input, 130 interrupted (checkpoint written; continue with --restart).
// Under mpirun on N ranks the grid is split into x-pencils over the ranks; rank 0 writes the
// outputs and prints the errors, every rank exits with the same code.
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "flow/run.hpp"

namespace {

// MPI for the life of the program: initialised with MPI_THREAD_FUNNELED (OpenMP threads inside a
// rank, MPI calls from the main thread only), finalised on every return from main.
struct MpiSession {
  int rank = 0, size = 1;
  MpiSession(int& argc, char**& argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

// --ranks-layout "PYxPZ" as the case override parallel.pencils = [PY, PZ]; InputError otherwise.
std::string pencils_override(const std::string& layout) {
  const auto x = layout.find_first_of("xX");
  auto whole = [](const std::string& s) {
    return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (x == std::string::npos || !whole(layout.substr(0, x)) || !whole(layout.substr(x + 1)) || layout.size() > 16)
    throw fast::InputError(fast::ErrorContext{
        .key = "--ranks-layout", .value = layout, .expected = "PYxPZ, ranks along y and z, e.g. 2x2"});
  return "parallel.pencils=[" + layout.substr(0, x) + ", " + layout.substr(x + 1) + "]";
}

int run(int argc, char** argv, const MpiSession& mpi) {
  CLI::App app{
      "fast-flow: incompressible Navier-Stokes solver on stretched Cartesian grids (staggered, RK3 projection).\n"
      "Units: SI throughout (m, s, m/s, m^2/s, kg/m^3, Pa). Outputs in OUTDIR: history.csv, probes/*.csv,\n"
      "fields/*.vtr + fields.pvd, checkpoint.bin, summary.json, case.resolved.toml. Case schema: docs/flow.md."};
  fast::flow::RunOptions opt;
  std::string case_file, out_dir;
  int verbose = 0;
  bool quiet = false, no_progress = false;
  app.add_option("case", case_file, "case file (TOML; lengths in m, times in s, velocities in m/s)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--set", opt.overrides,
                 "override a case key, e.g. --set time.end_s=2.0 (value in the key's unit, TOML syntax)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  app.add_option("-o,--output", out_dir, "output folder (default: <case.name>-out)");
  app.add_flag("--restart", opt.restart, "continue bit-for-bit from OUTDIR/checkpoint.bin");
  app.add_flag("--no-progress", no_progress, "no progress line");
  app.add_flag("-v,--verbose", verbose, "more log output (repeat for debug)");
  app.add_flag("-q,--quiet", quiet, "warnings and errors only");
  std::string layout;
  app.add_option("--ranks-layout", layout,
                 "MPI ranks along y and z of the x-pencils, PYxPZ with PY*PZ = ranks (default: the most square)");
  const bool root = mpi.rank == 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // every rank parses the same command line; rank 0 alone prints
    const int code = root ? app.exit(e) : e.get_exit_code();
    return code == 0 ? 0 : 2;
  }
  // the other ranks log errors only: rank 0 reports for all of them
  fast::log::set_level(!root         ? fast::log::Level::error
                       : quiet       ? fast::log::Level::warn
                       : verbose > 0 ? fast::log::Level::debug
                                     : fast::log::Level::info);
  opt.case_file = case_file;
  opt.output_dir = out_dir;
  opt.progress = !no_progress && !quiet;
  try {
    if (!layout.empty()) opt.overrides.push_back(pencils_override(layout));
    const auto r = fast::flow::run_flow_case(opt);
    return r.status == "interrupted" ? 130 : 0;
  } catch (const fast::Error& e) {
    // the run's errors are agreed among the ranks (flow/rank_io.hpp): all leave with the same one
    if (root) std::fprintf(stderr, "error: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    // an error of one rank only (e.g. out of memory): the others may wait in a collective call
    if (mpi.size > 1) MPI_Abort(MPI_COMM_WORLD, 1);
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const MpiSession mpi(argc, argv);
  return run(argc, argv, mpi);
}
