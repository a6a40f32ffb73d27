#pragma once
// The outputs of a run on several MPI ranks (issue 13): rank 0 writes every file, the other ranks
// take part in the collective steps around the writes.
//
//   RankGroup      the ranks of MPI_COMM_WORLD (one rank when MPI is not initialised): rank 0's
//                  decisions and wall clock broadcast to all, the stop flag agreed among all, and
//                  work done on rank 0 alone whose fast::Error is rethrown on every rank (same
//                  kind, same message), so that all ranks leave a run together.
//   gather_state   the state of a distributed solver (velocity, pressure, ν_t of a subgrid model,
//                  step, time, Δt) copied into a whole-grid solver on rank 0 (which has a model
//                  too, or neither has), in the global layout of one rank's arrays:
//                  interior cells from their owner, the ghost layers of the six domain faces from
//                  the ranks next to them (the regions tile the ghosted global array exactly).
//   scatter_state  the inverse: every rank's block, ghosts included, from rank 0's whole-grid
//                  state (a ghost that stands for a neighbour's cell gets that cell's value, as a
//                  halo exchange would give it).
//   gather_statistics / scatter_statistics   the same for the time-averaging sums of [statistics]
//                  (interior cells only).
// All are collective over the solver's decomposition; with one rank they are never needed (the
// solver is the whole grid), and calling them is an error.

#include <functional>
#include <string>

#include "flow/field_statistics.hpp"
#include "flow/solver.hpp"

namespace fast::flow {

class RankGroup {
 public:
  RankGroup();  // MPI_COMM_WORLD when MPI is initialised, else one rank
  int size() const { return size_; }
  int rank() const { return rank_; }
  bool root() const { return rank_ == 0; }
  bool several() const { return size_ > 1; }
  // Rank 0's value on every rank.
  bool agree(bool root_value) const;
  double broadcast(double root_value) const;
  std::string broadcast(const std::string& root_value) const;
  // True on every rank when it is true on any rank (the stop flag of SIGINT/SIGTERM).
  bool any(bool local) const;
  // The lowest rank's non-empty `local` on every rank; empty when it is empty on all (the error of
  // a write that every rank does, e.g. its piece of the fields).
  std::string first_error(const std::string& local) const;
  // Run `work` on rank 0 only; a fast::Error it throws is thrown on every rank (InputError or
  // RuntimeError, the same one-line message), another std::exception as a RuntimeError with its
  // message. One rank: `work` itself, its exceptions unchanged.
  void on_root(const std::function<void()>& work) const;

 private:
  int size_ = 1, rank_ = 0;
};

// Collective: copy the state of `distributed` (this rank's block) into `whole` on rank 0 (a
// FlowSolver of the same case with SolverSettings::single_rank; null on the other ranks).
void gather_state(const FlowSolver& distributed, FlowSolver* whole);
// Collective: set every rank's block of `distributed` (ghosts included), step, time and Δt from
// `whole` on rank 0 (null on the other ranks).
void scatter_state(const FlowSolver* whole, FlowSolver& distributed);
// Collective: the time-averaging sums of every rank's block (`mine`, the cells of `block`) into
// `whole` on rank 0 (the whole grid's statistics; null elsewhere), with rank 0's weight, sample
// count and sample time (the same on every rank). Nothing when the statistics are disabled.
void gather_statistics(const FieldStatistics& mine, const Block& block, FieldStatistics* whole);
// Collective: the inverse, every rank's block of the sums and the scalars from rank 0's `whole`.
void scatter_statistics(const FieldStatistics* whole, const Block& block, FieldStatistics& mine);

}  // namespace fast::flow
