#pragma once
// Running the solver on many case directories: an Executor interface and the local back end.
//
// An Executor starts jobs without blocking, reports finished ones, and can ask running ones to stop.
// run_jobs() drives any Executor: it keeps `slots()` jobs running, reports progress with an ETA per
// run and for the whole set, and on Ctrl-C (fast::stop_requested()) stops launching, asks running
// jobs to stop (the solver checkpoints and exits) and waits for them, so that every run is either
// complete or resumable.
//
// LocalExecutor runs `PROGRAM CASE.toml -o OUTPUT [extra args]` as child processes (fork + execve),
// each in its run folder, with OMP_NUM_THREADS = threads, stdout and stderr to <run>/solver.log, in
// its own process group (so that one Ctrl-C reaches the runner, which forwards exactly one SIGTERM),
// and with PR_SET_PDEATHSIG so that a child stops if the runner dies. With ranks > 1 the child is
// the MPI launcher, `MPIEXEC... -np RANKS PROGRAM CASE.toml -o OUTPUT ...` (Open MPI's mpirun by
// default; its options, e.g. --oversubscribe, come with it), OMP_NUM_THREADS = threads per rank,
// and a stop goes to the ranks themselves (the launcher's children): Open MPI's mpirun would turn a
// SIGTERM of its own into SIGKILL of the ranks a second later, before a large checkpoint is out.
//
// A batch back end (BatchExecutor, batch.hpp: Slurm, SSH, SSH + Slurm) writes a job script into the run folder and
// submits it; its jobs outlive the runner: handle() names a started job for the database, adopt() lets a later runner
// take it over, and interrupt_all() detaches instead of stopping the jobs. Nothing else changes: jobs are
// self-contained case folders and results are read from them afterwards.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fast::aero {

struct Job {
  std::int64_t id = 0;  // caller's id (the run's database id)
  std::string label;
  std::filesystem::path run_dir;     // the case folder; the working directory of the solver
  std::filesystem::path case_file;   // relative to run_dir
  std::filesystem::path output_dir;  // relative to run_dir
  int threads = 1;
  std::vector<std::string> extra_args;  // for this job only (e.g. "--restart")
  std::string handle;                   // a job an earlier runner started (Executor::handle()): adopted, not started
};

struct JobResult {
  std::int64_t id = 0;
  bool succeeded = false;
  bool interrupted = false;  // stopped on request (resumable), not failed
  int exit_code = -1;        // -1 when killed by a signal
  int signal = 0;
  double wall_s = 0;
  std::string reason;  // why it failed ("exit code 3: error: ..." from the log)
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string name() const = 0;
  // Jobs that may run at once.
  virtual int slots() const = 0;
  virtual std::size_t running() const = 0;
  // Start a job (returns at once). RuntimeError when it cannot be started.
  virtual void start(const Job& job) = 0;
  // A job that has finished, waiting up to timeout_s; nullopt when none finished in that time.
  virtual std::optional<JobResult> wait_one(double timeout_s) = 0;
  // Ask every running job to stop (graceful: the solver checkpoints); a batch back end detaches
  // instead (its jobs go on; running() becomes 0).
  virtual void interrupt_all() = 0;
  // The back end's name for a started job that outlives this process ("slurm:123"), to be stored
  // with the run; empty for jobs that end with the runner (local processes).
  virtual std::string handle(std::int64_t /*job_id*/) const { return {}; }
  // Take over a job that an earlier runner started, by its handle: wait_one() then reports it (at
  // once when it has already ended). False when the handle is not this back end's.
  virtual bool adopt(const Job& /*job*/, const std::string& /*handle*/) { return false; }
  // Checks made once before anything is started or recorded (a host that answers, a solver there,
  // a folder it can write): RuntimeError naming what is missing.
  virtual void preflight() {}
};

// The last line of a solver log that says "error", else its last non-empty line (≤ 300 characters).
std::string solver_log_reason(const std::filesystem::path& log);

struct SolverCommand {
  std::filesystem::path program = "fast-flow";  // a path, or a name looked up in PATH
  std::vector<std::string> extra_args;
  int ranks = 1;                               // MPI ranks per run (local back end); 1: no launcher
  std::vector<std::string> mpiexec{"mpirun"};  // the launcher (looked up in PATH) and its options
};

// The launcher words of an `mpiexec` option or `[run] mpiexec` string, split at blanks
// ("mpirun --oversubscribe" → {"mpirun", "--oversubscribe"}); InputError (key `key`) when empty.
std::vector<std::string> split_mpiexec(const std::string& text, const std::string& key);

// Resolve a program name through PATH (a name with a '/' is taken as a path). nullopt when absent.
std::optional<std::filesystem::path> find_program(const std::filesystem::path& program);

class LocalExecutor final : public Executor {
 public:
  // RuntimeError when the program (or, with ranks > 1, the launcher) does not exist or is not
  // executable; InputError for slots or ranks < 1.
  LocalExecutor(SolverCommand command, int slots);
  ~LocalExecutor() override;
  std::string name() const override { return "local"; }
  int slots() const override { return slots_; }
  std::size_t running() const override { return children_.size(); }
  void start(const Job& job) override;
  std::optional<JobResult> wait_one(double timeout_s) override;
  void interrupt_all() override;
  // Seconds to wait for jobs after interrupt_all() before killing them.
  void set_kill_timeout(double s) { kill_timeout_s_ = s; }

 private:
  struct Child {
    Job job;
    std::chrono::steady_clock::time_point started;
    bool interrupted = false;
    std::optional<std::chrono::steady_clock::time_point> interrupt_time;
  };
  std::filesystem::path program_;
  std::vector<std::string> extra_args_;
  std::vector<std::string> launcher_;  // empty: the program runs alone; else launcher and options up to -np N
  int slots_;
  double kill_timeout_s_ = 120;
  std::map<int, Child> children_;  // by pid
  void stop(int pid) const;        // SIGTERM to the solver (a launcher's ranks)
};

struct RunnerCallbacks {
  std::function<void(const Job&)> on_start;                          // before the job starts
  std::function<void(const Job&, const JobResult&)> on_finish;       // after it ended
  std::function<std::optional<double>(const Job&)> fraction_done;    // 0..1 of a running job, if known
  std::function<void(const Job&, const std::string&)> on_submitted;  // started, with its handle
  std::function<void(const Job&)> on_adopted;                        // taken over from a handle
};

struct RunnerSummary {
  int succeeded = 0, failed = 0, interrupted = 0, not_started = 0;
  int detached = 0;  // started or adopted, still running on a batch back end when the runner left
  double wall_s = 0;
};

struct RunningJobState {
  std::string label;
  double elapsed_s = 0;
  std::optional<double> fraction;
};
// The state of a set of jobs, for a caller that shows progress (fast gui).
struct RunnerProgress {
  int total = 0, succeeded = 0, failed = 0, interrupted = 0;
  const std::vector<RunningJobState>* running = nullptr;  // the running jobs (label, elapsed, fraction if known)
  double elapsed_s = 0;
  // (succeeded + failed + Σ fraction of the running jobs whose fraction is known) / total
  double fraction() const;
};

struct RunnerOptions {
  double report_interval_s = 5;  // progress line interval
  double poll_s = 0.2;           // wait granularity
  bool look_once = false;        // start or adopt the jobs, report those already ended, then detach
  // Stop as on Ctrl-C (no new job starts, running ones are asked to stop and waited for) when this
  // returns true: a caller's own cancel (fast gui) beside fast::stop_requested().
  std::function<bool()> stop;
  // Called when a job starts or ends and every progress_interval_s while jobs run.
  std::function<void(const RunnerProgress&)> on_progress;
  double progress_interval_s = 1;
};

// Run every job through `executor`. Stops early on fast::stop_requested().
// Threads: each job runs with its own `threads`, except when fewer jobs are left than idle slots
// (the last runs of a set): the job then started also gets the threads of the slots that would stay
// idle, so the slots' threads (slots × threads) stay in use; e.g. a job alone gets all of them.
RunnerSummary run_jobs(Executor& executor, const std::vector<Job>& jobs, const RunnerCallbacks& callbacks,
                       const RunnerOptions& options = {});

// Text of the progress report for a set of jobs (exposed for tests): e.g.
// "3/8 runs done, 1 failed; running a+090.0_b+000.0 45% ETA 1:02; test ETA 5:10".
std::string progress_text(int total, int finished, int failed, const std::vector<RunningJobState>& running,
                          double elapsed_s, double mean_run_s);

}  // namespace fast::aero
