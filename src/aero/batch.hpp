#pragma once
// The batch back ends of the job runner, whose jobs outlive the runner:
//   slurm       every run one Slurm job, submitted with `sbatch` on this machine (a login node)
//   ssh         every run a detached process (setsid nohup) on another machine, through `ssh`
//   ssh+slurm   every run one Slurm job of another machine's cluster, submitted through `ssh`
// With a host, the run folder is copied there with `rsync -a` before the start (the case folder is
// self-contained) to <remote_dir>/<test>/runs/<label>, and copied back when the job has ended; the
// system `ssh` and `rsync` are used as they are, with the user's keys, known_hosts and ssh_config
// (BatchMode: no password is ever asked or stored).
//
// The job script (slurm_job_script), written into the run folder as job.sbatch: #SBATCH directives
// from BatchOptions (comments to bash, so the same file runs as a plain process), OMP_NUM_THREADS,
// then `<program> case.toml -o output [--restart]` (`srun -n <ranks>` when ranks > 1), with
// --restart whenever output/checkpoint.bin exists, stdout and stderr appended to solver.log, and the
// exit code written to `slurm.done` when the solver ends (slurm.done.tmp, renamed). Readable, and
// rerunnable by hand: `sbatch job.sbatch` (or `bash job.sbatch`) in that folder.
// Signals: SIGTERM to the script (scancel --signal=TERM --full; kill of the process group) is
// forwarded to the solver, which checkpoints and exits 130; with a Slurm time limit, Slurm sends
// SIGUSR1 `grace_s` before it, the script stops the solver the same way and requeues its own job
// (`scontrol requeue`, the job keeps its id), which then continues from the checkpoint.
//
// Job states, polled every poll_s:
//   marker present       → ended: exit 0 succeeded; 130 or 143 interrupted (resumable); else failed
//   Slurm: PENDING, RUNNING, REQUEUED, CONFIGURING, COMPLETING, SUSPENDED, ... → still going
//          CANCELLED, TIMEOUT, PREEMPTED, DEADLINE, NODE_FAIL, BOOT_FAIL without a marker → interrupted (resumable)
//          FAILED, OUT_OF_MEMORY, COMPLETED without a marker, unknown → failed
//   ssh:   the process alive → going; gone without a marker → failed (killed, host rebooted)
// Handles stored with each run: "slurm:<id>", "ssh+slurm://<host>/<remote folder>#<id>",
// "ssh://<host>/<remote folder>#<pid>". interrupt_all() detaches (the jobs go on); a later runner
// adopts them by handle.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aero/runner.hpp"

namespace fast::aero {

struct BatchOptions {
  std::string partition;                 // --partition (empty: the cluster's default)
  std::string account;                   // --account (empty: the user's default)
  std::string time_limit;                // --time, [D-]HH:MM:SS or minutes (empty: the partition's)
  int ranks = 1;                         // MPI ranks per run (srun -n); 1 runs the solver directly
  int threads = 1;                       // OpenMP threads per rank (--cpus-per-task)
  int max_jobs = 16;                     // runs queued or running at once (attached runner)
  std::vector<std::string> sbatch_args;  // further sbatch options, one directive each
  int grace_s = 120;                     // SIGUSR1 this long before the time limit (checkpoint, requeue)
  double poll_s = 2;                     // interval of state queries, s
  bool detach = false;                   // submit and leave: running() stays 0, nothing is waited for
  bool scheduler = true;                 // Slurm (sbatch); false: a plain process (ssh back end)
  std::string host;                      // ssh destination ([user@]host or an ssh_config alias); empty: here
  std::string remote_dir = "fast-runs";  // on the host, relative to the login folder or absolute
  std::string remote_program;            // the solver on the host (default: fast-flow from its PATH)
  std::string mpiexec = "mpirun";        // the ssh back end's MPI launcher (with its options) when ranks > 1
};

// Defaults of `fast aero test run` from the workspace configuration, fast.toml beside the database;
// the command line overrides each. Every key optional (an absent file: the built-in defaults):
//   [run]
//   backend = "slurm"          # local | slurm | ssh | ssh+slurm
//   jobs = 1                   # concurrent runs of the local back end
//   threads = 8                # solver threads per run (per rank)
//   partition = "compute"      account = "proj42"      time = "04:00:00"     ranks = 1
//   max_jobs = 16              sbatch_args = ["--qos=long"]                 grace_s = 120
//   host = "hpc-login"         remote_dir = "/scratch/jdoe/fast-runs"      remote_fast = "fast-flow"
//   mpiexec = "mpirun --oversubscribe"   # the MPI launcher of the local and ssh back ends (ranks > 1)
// InputError (file, line, key) for an unknown key or a bad value.
struct RunDefaults {
  std::string backend = "local";
  int jobs = 1;
  int threads = 1;
  BatchOptions batch;
};
RunDefaults read_run_defaults(const std::filesystem::path& workspace_file);

// "slurm", "ssh" or "ssh+slurm" for these options.
std::string batch_backend_name(const BatchOptions& o);

// The text of a run's job script (see the header comment); `program` is the solver's path and
// `folder` the run folder where the job runs (on the host for the ssh back ends).
std::string slurm_job_script(const Job& job, const BatchOptions& options, const std::filesystem::path& program,
                             const std::string& folder);

// A stored handle taken apart; nullopt for a handle of no batch back end.
struct BatchHandle {
  std::string backend;  // slurm, ssh, ssh+slurm
  std::string host;     // empty for slurm
  std::string folder;   // the run folder on the host (empty for slurm)
  std::int64_t id = 0;  // Slurm job id, or the pid of the job script's process (ssh)
};
std::optional<BatchHandle> parse_batch_handle(const std::string& handle);
// "slurm:123" → 123; nullopt for another back end's handle.
std::optional<std::int64_t> parse_slurm_handle(const std::string& handle);

// The options that reach the job of a handle (backend, host), for `status`, `wait`, `cancel`.
BatchOptions options_for_handle(const BatchHandle& h);

// What the job's machine says about it now: Slurm's state with its reason ("PENDING (Resources)"),
// "running"/"gone" for an ssh process, "ended (exit N)" once its marker is there.
std::string batch_job_state(const BatchHandle& h);

// Ask the jobs to stop (Slurm: scancel --signal=TERM --full; ssh: SIGTERM to the process group):
// their solvers checkpoint and exit.
void cancel_batch_jobs(const std::vector<BatchHandle>& jobs);

class BatchExecutor final : public Executor {
 public:
  // RuntimeError when ssh/rsync (with a host) or sbatch, squeue, scontrol, scancel (Slurm here) are
  // not in PATH, or the solver is absent here (no host); InputError for ranks, threads, max_jobs < 1.
  BatchExecutor(SolverCommand command, BatchOptions options);
  std::string name() const override { return batch_backend_name(options_); }
  int slots() const override { return options_.detach ? 1 << 30 : options_.max_jobs; }
  std::size_t running() const override { return options_.detach ? 0 : jobs_.size(); }
  void start(const Job& job) override;
  std::optional<JobResult> wait_one(double timeout_s) override;
  void interrupt_all() override;
  std::string handle(std::int64_t job_id) const override;
  bool adopt(const Job& job, const std::string& handle) override;
  // Slurm answers (squeue); with a host: it answers over ssh, the solver is there (command -v),
  // remote_dir can be written (a file is written and removed there).
  void preflight() override;

 private:
  struct Tracked {
    Job job;
    std::int64_t id = 0;  // Slurm job id or pid
    std::string folder;   // on the host (empty: the local run folder)
    std::chrono::steady_clock::time_point since;
  };
  std::optional<JobResult> ended(const Tracked& t, bool query) const;
  std::filesystem::path program_;
  BatchOptions options_;
  std::map<std::int64_t, Tracked> jobs_;       // by job id
  std::map<std::int64_t, Tracked> submitted_;  // every job this runner started or adopted
  std::chrono::steady_clock::time_point last_query_{};
};

}  // namespace fast::aero
