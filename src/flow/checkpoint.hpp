#pragma once
// Checkpoints of the flow state: binary, written atomically, read back bit for bit.
//
// Layout (little-endian, native doubles): magic "FASTFLW1", u32 format version, [u64 checksum,
// version 3 on], i32 nx, ny, nz,
// i32 ghosts, the face coordinates of the three axes (nx+1, ny+1, nz+1 doubles), i64 step,
// double time, double dt, then the stored values (ghosts included) of u, v, w, p.
// Version 2 appends the time-averaging sums (field_statistics.hpp): u8 present; when 1: i32 number
// of moments, i64 cells, i64 samples, double weight, double last_time, u8 started, then the sums
// (cells doubles per moment, in Moment order). Version 1 files (no sums) are still read: the
// averages then start afresh at the restart time (a warning says so).
// Version 3 (written now) puts a u64 checksum right after the version (64-bit FNV-1a of every byte
// after it); read_checkpoint() verifies it, and that nothing follows the last field, before changing
// anything: "<file>: ... (checksum mismatch: the file is corrupt or truncated)". Versions 1 and 2
// (no checksum) are still read.
// Version 4 (written now) appends the eddy viscosity nu_t of the last Runge–Kutta stage (m^2/s,
// cell centres): u8 present (1 when the solver has an eddy-viscosity model); when 1: i32 nx, ny,
// nz, then the nx*ny*nz interior values, i fastest. read_checkpoint() restores it
// (FlowSolver::restore_eddy_viscosity), so the first step after a restart sees the viscous limit of
// nu + nu_t the uninterrupted run sees; a case without a model ignores it; a case with a model
// reading a file without nu_t (version 1 to 3, or written without a model) warns once that the
// first step's viscous limit uses nu alone.
// A failed write is a one-line RuntimeError naming the file and the cause (strerror, e.g. "No space
// left on device"); the previous checkpoint is left as it was (atomic write).
// write_checkpoint() first removes the stale temporaries of writers that were killed before their
// commit (remove_stale_temporaries(), core/atomic_file.hpp) from the checkpoint's folder.
// A checkpoint of a different grid (sizes or any face coordinate) is rejected with InputError
// before anything is changed.

#include <filesystem>

#include "flow/field_statistics.hpp"
#include "flow/solver.hpp"

namespace fast::flow {

// `statistics` (may be null or disabled): its sums are written too.
void write_checkpoint(const std::filesystem::path& file, const FlowSolver& solver,
                      const FieldStatistics* statistics = nullptr);
// Restore the state of `solver` (and the sums of an enabled `statistics`) from `file`.
void read_checkpoint(const std::filesystem::path& file, FlowSolver& solver, FieldStatistics* statistics = nullptr);
// Check that `file` matches the solver's grid without loading the fields (InputError otherwise).
void check_checkpoint(const std::filesystem::path& file, const FlowSolver& solver);

}  // namespace fast::flow
