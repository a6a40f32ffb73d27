#pragma once
// The Slurm back end of the job runner: every run is one batch job, submitted with `sbatch` from a
// job script written into the run folder (readable, and rerunnable by hand: `sbatch job.sbatch` in
// that folder), watched with `squeue` and `scontrol show job` (no accounting database needed) and
// with the completion marker the script writes, cancelled with `scancel`.
//
// The job script (slurm_job_script): #SBATCH directives from SlurmOptions, OMP_NUM_THREADS, then
//   <program> case.toml -o output [--restart]   (srun -n <ranks> ... when ranks > 1)
// with --restart whenever output/checkpoint.bin exists, stdout and stderr appended to solver.log,
// the exit code written to `slurm.done` when the solver ends (atomically: slurm.done.tmp, renamed).
// Signals: `scancel --signal=TERM --full` (cancel_slurm_jobs) reaches the script, which forwards
// SIGTERM to the solver (it checkpoints and exits 130); with a time limit, Slurm sends SIGUSR1
// `grace_s` before it, the script stops the solver the same way and requeues its own job
// (`scontrol requeue`, the job keeps its id), which then continues from the checkpoint.
//
// Job states (from squeue while queued or running; scontrol once it has left the queue):
//   marker present       → ended: exit 0 succeeded; 130 or 143 interrupted (resumable); else failed
//   PENDING, RUNNING, REQUEUED, CONFIGURING, COMPLETING, SUSPENDED → still going
//   CANCELLED, TIMEOUT, PREEMPTED, DEADLINE without a marker → interrupted (resumable)
//   FAILED, NODE_FAIL, OUT_OF_MEMORY, BOOT_FAIL, COMPLETED without a marker, or unknown to Slurm
//                        → failed, with the state and Slurm's reason
// The runner stores each job's handle ("slurm:<job id>"); interrupt_all() detaches (the jobs go on
// in the cluster) and a later runner adopts them by handle.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aero/runner.hpp"

namespace fast::aero {

struct SlurmOptions {
  std::string partition;                 // --partition (empty: the cluster's default)
  std::string account;                   // --account (empty: the user's default)
  std::string time_limit;                // --time, [D-]HH:MM:SS or minutes (empty: the partition's)
  int ranks = 1;                         // MPI ranks per run (srun -n); 1 runs the solver directly
  int threads = 1;                       // OpenMP threads per rank (--cpus-per-task)
  int max_jobs = 16;                     // runs queued or running at once (attached runner)
  std::vector<std::string> sbatch_args;  // further sbatch options, one directive each
  int grace_s = 120;                     // SIGUSR1 this long before the time limit (checkpoint, requeue)
  double poll_s = 2;                     // interval of squeue queries, s
  bool detach = false;                   // submit and leave: running() stays 0, nothing is waited for
};

// The text of a run's job script (see the header comment); `program` is the solver's absolute path.
std::string slurm_job_script(const Job& job, const SlurmOptions& options, const std::filesystem::path& program);

// "slurm:123" → 123; nullopt for another back end's handle.
std::optional<std::int64_t> parse_slurm_handle(const std::string& handle);

// The state Slurm reports for a job (squeue, else scontrol), e.g. "RUNNING", with its reason when
// Slurm gives one ("PENDING (Resources)"); "unknown to Slurm" once it is purged.
std::string slurm_job_state(std::int64_t slurm_id);

// Ask the jobs to stop (scancel --signal=TERM --full): their solvers checkpoint and exit.
void cancel_slurm_jobs(const std::vector<std::int64_t>& slurm_ids);

class SlurmExecutor final : public Executor {
 public:
  // RuntimeError when sbatch, squeue, scontrol or scancel are not in PATH or the solver is absent;
  // InputError for ranks, threads or max_jobs < 1.
  SlurmExecutor(SolverCommand command, SlurmOptions options);
  std::string name() const override { return "slurm"; }
  int slots() const override { return options_.detach ? 1 << 30 : options_.max_jobs; }
  std::size_t running() const override { return options_.detach ? 0 : jobs_.size(); }
  void start(const Job& job) override;
  std::optional<JobResult> wait_one(double timeout_s) override;
  void interrupt_all() override;
  std::string handle(std::int64_t job_id) const override;
  bool adopt(const Job& job, const std::string& handle) override;

 private:
  struct Tracked {
    Job job;
    std::int64_t slurm_id = 0;
    std::chrono::steady_clock::time_point since;
  };
  std::optional<JobResult> ended(const Tracked& t, bool query_slurm) const;
  std::filesystem::path program_;
  SlurmOptions options_;
  std::map<std::int64_t, Tracked> jobs_;            // by job id
  std::map<std::int64_t, std::int64_t> submitted_;  // job id → Slurm id of every job this runner knew
  std::chrono::steady_clock::time_point last_query_{};
};

}  // namespace fast::aero
