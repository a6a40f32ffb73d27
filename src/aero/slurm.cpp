#include "aero/slurm.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"

namespace fast::aero {

namespace {

using clock = std::chrono::steady_clock;

struct CommandOutput {
  int exit_code = -1;
  std::string out;  // stdout and stderr
};

// Run argv[0] (looked up in PATH) with the arguments, no shell, collecting its output; killed after
// `timeout_s` (a controller that does not answer), then exit_code = -1.
CommandOutput run_command(const std::vector<std::string>& argv, const std::filesystem::path& cwd = {},
                          double timeout_s = 60) {
  int fd[2];
  if (::pipe(fd) != 0) throw RuntimeError(fmt::format("cannot run {}: pipe failed", argv.front()));
  const pid_t pid = ::fork();
  if (pid < 0) throw RuntimeError(fmt::format("cannot run {}: fork failed", argv.front()));
  if (pid == 0) {
    ::dup2(fd[1], 1);
    ::dup2(fd[1], 2);
    ::close(fd[0]);
    ::close(fd[1]);
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  ::close(fd[1]);
  CommandOutput r;
  const auto deadline = clock::now() + std::chrono::duration<double>(timeout_s);
  char buf[4096];
  for (;;) {
    pollfd p{fd[0], POLLIN, 0};
    const int ms = static_cast<int>(
        std::max<double>(0, std::chrono::duration<double, std::milli>(deadline - clock::now()).count()));
    if (::poll(&p, 1, std::min(ms, 1000)) > 0) {
      const ssize_t n = ::read(fd[0], buf, sizeof buf);
      if (n <= 0) break;
      r.out.append(buf, static_cast<std::size_t>(n));
    } else if (clock::now() >= deadline) {
      ::kill(pid, SIGKILL);
      break;
    }
  }
  ::close(fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  while (!r.out.empty() && (r.out.back() == '\n' || r.out.back() == '\r')) r.out.pop_back();
  return r;
}

// A one-line form of a command's output for an error message.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s.size() > 300 ? s.substr(0, 300) + "..." : s;
}

// Single-quoted for bash.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// `scontrol show job -o ID` → its JobState and Reason, or nullopt when Slurm no longer knows it.
std::optional<std::pair<std::string, std::string>> scontrol_state(std::int64_t id) {
  const CommandOutput c = run_command({"scontrol", "show", "job", "-o", std::to_string(id)});
  if (c.exit_code != 0) return std::nullopt;
  auto field = [&](const std::string& key) {
    const auto at = c.out.find(key + "=");
    if (at == std::string::npos) return std::string();
    const auto from = at + key.size() + 1;
    return c.out.substr(from, c.out.find(' ', from) - from);
  };
  return std::pair{field("JobState"), field("Reason")};
}

const std::vector<std::string> kGoing = {"PENDING",     "RUNNING",     "REQUEUED",   "REQUEUE_HOLD",
                                         "REQUEUE_FED", "CONFIGURING", "COMPLETING", "SUSPENDED",
                                         "RESIZING",    "SIGNALING",   "STAGE_OUT",  "RESV_DEL_HOLD"};
const std::vector<std::string> kResumable = {"CANCELLED", "TIMEOUT", "PREEMPTED", "DEADLINE"};

bool in(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

constexpr const char* kMarker = "slurm.done";

}  // namespace

std::string slurm_job_script(const Job& job, const SlurmOptions& o, const std::filesystem::path& program) {
  const std::string dir = std::filesystem::absolute(job.run_dir).string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# FAST aero run " << job.label << ", written by `fast aero test run --backend slurm`.\n"
    << "# Submit it again by hand with: cd " << quoted(dir) << " && sbatch job.sbatch\n"
    << "#SBATCH --job-name="
    << "fast-" << job.label << "\n"
    << "#SBATCH --chdir=" << dir << "\n"
    << "#SBATCH --output=slurm-%j.log\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --ntasks=" << o.ranks << "\n"
    << "#SBATCH --cpus-per-task=" << o.threads << "\n"
    << "#SBATCH --requeue\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  if (!o.time_limit.empty())
    s << "#SBATCH --time=" << o.time_limit << "\n#SBATCH --signal=B:USR1@" << o.grace_s << "\n";
  for (const auto& a : o.sbatch_args) s << "#SBATCH " << a << "\n";
  s << "set -u\n"
    << "cd " << quoted(dir) << " || exit 1\n"
    << "export OMP_NUM_THREADS=" << o.threads << "\n"
    << "rm -f " << kMarker << "\n"
    << "args=(" << quoted(job.case_file.string()) << " -o " << quoted(job.output_dir.string()) << ")\n"
    << "[ -f " << quoted((job.output_dir / "checkpoint.bin").string()) << " ] && args+=(--restart)\n";
  const std::string launch = o.ranks > 1 ? fmt::format("srun --ntasks={} --cpus-per-task={} ", o.ranks, o.threads) : "";
  s << "echo \"$(date -u +%FT%TZ) job ${SLURM_JOB_ID:-?} on $(hostname): " << launch << program.string()
    << " ${args[*]}\" >> solver.log\n"
    << launch << quoted(program.string()) << " \"${args[@]}\" >> solver.log 2>&1 &\n"
    << "pid=$!\n"
    << "requeue=0\n"
    << "trap 'kill -TERM $pid 2>/dev/null' TERM INT\n"
    << "trap 'requeue=1; kill -TERM $pid 2>/dev/null' USR1\n"
    << "while :; do wait $pid; rc=$?; kill -0 $pid 2>/dev/null || break; done\n"
    << "if [ $requeue = 1 ]; then\n"
    << "  echo \"$(date -u +%FT%TZ) time limit near: checkpointed, requeued\" >> solver.log\n"
    << "  scontrol requeue \"$SLURM_JOB_ID\" && exit 0\n"
    << "fi\n"
    << "echo $rc > " << kMarker << ".tmp && mv -f " << kMarker << ".tmp " << kMarker << "\n"
    << "exit $rc\n";
  return s.str();
}

std::optional<std::int64_t> parse_slurm_handle(const std::string& handle) {
  if (handle.rfind("slurm:", 0) != 0) return std::nullopt;
  try {
    std::size_t used = 0;
    const long long id = std::stoll(handle.substr(6), &used);
    if (used == handle.size() - 6 && id > 0) return id;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::string slurm_job_state(std::int64_t id) {
  const CommandOutput q = run_command({"squeue", "-h", "-j", std::to_string(id), "-o", "%T %r"});
  if (q.exit_code == 0 && !q.out.empty()) {
    std::string state = q.out.substr(0, q.out.find(' '));
    const std::string reason = q.out.find(' ') == std::string::npos ? "" : q.out.substr(q.out.find(' ') + 1);
    return reason.empty() || reason == "None" ? state : fmt::format("{} ({})", state, reason);
  }
  if (const auto s = scontrol_state(id))
    return s->second.empty() || s->second == "None" ? s->first : fmt::format("{} ({})", s->first, s->second);
  return "unknown to Slurm";
}

void cancel_slurm_jobs(const std::vector<std::int64_t>& ids) {
  if (ids.empty()) return;
  std::vector<std::string> argv = {"scancel", "--signal=TERM", "--full"};
  for (auto id : ids) argv.push_back(std::to_string(id));
  const CommandOutput c = run_command(argv);
  if (c.exit_code != 0) throw RuntimeError(fmt::format("scancel failed: {}", one_line(c.out)));
}

SlurmExecutor::SlurmExecutor(SolverCommand command, SlurmOptions options) : options_(std::move(options)) {
  for (const char* tool : {"sbatch", "squeue", "scontrol", "scancel"})
    if (!find_program(tool))
      throw RuntimeError(
          fmt::format("--backend slurm: {} is not in PATH (run on a Slurm login node, or use "
                      "--backend ssh+slurm)",
                      tool));
  const auto p = find_program(command.program);
  if (!p) throw RuntimeError(fmt::format("--backend slurm: the solver {} was not found", command.program.string()));
  program_ = *p;
  auto positive = [](const char* key, int v) {
    if (v < 1) throw InputError(ErrorContext{.key = key, .value = std::to_string(v), .expected = ">= 1"});
  };
  positive("--ranks", options_.ranks);
  positive("--threads", options_.threads);
  positive("--max-jobs", options_.max_jobs);
}

void SlurmExecutor::start(const Job& job) {
  const std::filesystem::path dir = std::filesystem::absolute(job.run_dir);
  Job j = job;
  j.threads = options_.threads;  // the job script asks Slurm for them
  write_file_atomic(dir / "job.sbatch", slurm_job_script(j, options_, program_));
  std::error_code ec;
  std::filesystem::remove(dir / kMarker, ec);
  const CommandOutput c = run_command({"sbatch", "--parsable", "job.sbatch"}, dir);
  std::int64_t id = 0;
  try {
    id = std::stoll(c.out.substr(0, c.out.find(';')));
  } catch (const std::exception&) {
  }
  if (c.exit_code != 0 || id <= 0)
    throw RuntimeError(fmt::format("sbatch of {} failed: {}", (dir / "job.sbatch").string(), one_line(c.out)));
  log::info("run {}: submitted as Slurm job {}", job.label, id);
  submitted_[job.id] = id;
  if (!options_.detach) jobs_[job.id] = Tracked{job, id, clock::now()};
}

bool SlurmExecutor::adopt(const Job& job, const std::string& handle) {
  const auto id = parse_slurm_handle(handle);
  if (!id) return false;
  submitted_[job.id] = *id;
  if (!options_.detach) jobs_[job.id] = Tracked{job, *id, clock::now()};
  return true;
}

std::string SlurmExecutor::handle(std::int64_t job_id) const {
  const auto it = submitted_.find(job_id);
  return it == submitted_.end() ? std::string() : fmt::format("slurm:{}", it->second);
}

std::optional<JobResult> SlurmExecutor::ended(const Tracked& t, bool query_slurm) const {
  JobResult r;
  r.id = t.job.id;
  r.wall_s = std::chrono::duration<double>(clock::now() - t.since).count();
  const std::filesystem::path dir = std::filesystem::absolute(t.job.run_dir);
  std::ifstream marker(dir / kMarker);
  if (int code = 0; marker >> code) {
    r.exit_code = code;
    r.succeeded = code == 0;
    r.interrupted = code == 130 || code == 143;
    if (!r.succeeded) {
      r.reason = fmt::format("Slurm job {}: exit code {}", t.slurm_id, code);
      if (const std::string why = solver_log_reason(dir / "solver.log"); !why.empty()) r.reason += ": " + why;
    }
    return r;
  }
  if (!query_slurm) return std::nullopt;
  const CommandOutput q = run_command({"squeue", "-h", "-j", std::to_string(t.slurm_id), "-o", "%T"});
  if (q.exit_code == 0 && in(kGoing, q.out)) return std::nullopt;
  const auto s = scontrol_state(t.slurm_id);
  if (s && in(kGoing, s->first)) return std::nullopt;
  // left the queue without writing its marker: the script never ran to its end
  std::ifstream again(dir / kMarker);
  if (int code = 0; again >> code) return ended(t, false);
  const std::string state = s ? s->first : "unknown to Slurm";
  r.interrupted = s && in(kResumable, s->first);
  r.reason = fmt::format("Slurm job {} {}{}", t.slurm_id, state,
                         s && !s->second.empty() && s->second != "None" ? " (" + s->second + ")" : "");
  if (const std::string why = solver_log_reason(dir / "solver.log"); !why.empty()) r.reason += ": " + why;
  return r;
}

std::optional<JobResult> SlurmExecutor::wait_one(double timeout_s) {
  const auto deadline = clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const bool query = std::chrono::duration<double>(clock::now() - last_query_).count() >= options_.poll_s;
    if (query) last_query_ = clock::now();
    for (auto it = jobs_.begin(); it != jobs_.end(); ++it)
      if (auto r = ended(it->second, query)) {
        jobs_.erase(it);
        return r;
      }
    if (clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

void SlurmExecutor::interrupt_all() {
  if (jobs_.empty()) return;
  std::string ids;
  for (const auto& [id, t] : jobs_) ids += (ids.empty() ? "" : ", ") + std::to_string(t.slurm_id);
  log::info(
      "{} Slurm job(s) go on in the cluster ({}); `fast aero test status` and `wait` pick them up, "
      "`fast aero test cancel` stops them",
      jobs_.size(), ids);
  jobs_.clear();
}

}  // namespace fast::aero
