#pragma once
// A complete run of a flow case (the engine behind the fast-flow executable): read and validate
// the case, set up or restart the solver, step to the end time, and write every output into the
// output folder (layout in docs/flow.md):
//   case.resolved.toml   the case with every default, as run
//   history.csv          one row per `output.history_every` steps
//   probes/<name>.csv    point and line probes
//   fields/*.vtr, fields.pvd   VTK rectilinear fields (velocity, pressure, vorticity) and series;
//                              on several ranks fields/*.pvtr over per-rank pieces fields/*/piece_R.vtr
//   checkpoint.bin       the last good state (at intervals, at the end, on SIGINT/SIGTERM)
//   summary.json         cells, steps, wall time, ns per cell per step, peak memory, status

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fast::flow {

struct RunOptions {
  std::filesystem::path case_file;
  std::vector<std::string> overrides;  // --set key=value
  std::filesystem::path output_dir;    // default: "<case name>-out" next to the current directory
  bool restart = false;                // continue from output_dir/checkpoint.bin
  bool progress = true;                // progress line with ETA
};

struct RunResult {
  std::string status;           // "completed", "interrupted"
  std::int64_t steps = 0;       // steps taken by this run
  std::int64_t final_step = 0;  // step counter at the end (including restarted ones)
  double time = 0.0;            // simulated time at the end, s
  double wall_s = 0.0;
  double ns_per_cell_step = 0.0;
  std::filesystem::path output_dir;
};

// Bad input: InputError before any time step; blow-up: RuntimeError (the last good checkpoint is
// kept). An interrupted run (SIGINT/SIGTERM) writes its checkpoint and returns "interrupted".
RunResult run_flow_case(const RunOptions& options);

// Peak resident set size of this process, bytes.
std::int64_t peak_rss_bytes();

}  // namespace fast::flow
