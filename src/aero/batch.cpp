#include "aero/batch.hpp"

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
#include "core/config.hpp"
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
std::string sh_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A POSIX shell command on `host` (through ssh, BatchMode: never a password prompt), or here.
CommandOutput on_host(const std::string& host, const std::string& cmd, double timeout_s = 120) {
  if (host.empty()) return run_command({"sh", "-c", cmd}, {}, timeout_s);
  // through sh whatever the login shell is (csh users)
  return run_command({"ssh", "-o", "BatchMode=yes", host, "sh -c " + sh_quoted(cmd)}, {}, timeout_s);
}

CommandOutput on_host_checked(const std::string& host, const std::string& cmd, const std::string& what) {
  const CommandOutput c = on_host(host, cmd);
  if (c.exit_code != 0)
    throw RuntimeError(fmt::format("{}{} failed (exit {}): {}", what, host.empty() ? "" : " on " + host, c.exit_code,
                                   one_line(c.out)));
  return c;
}

// rsync -a --delete of a folder's content onto another (one side on the host): the copy equals it.
void copy_folder(const std::string& from, const std::string& to) {
  const CommandOutput c = run_command({"rsync", "-a", "--delete", from + "/", to + "/"}, {}, 3600);
  if (c.exit_code != 0) throw RuntimeError(fmt::format("rsync {} {} failed: {}", from, to, one_line(c.out)));
}

// JobState and Reason of a Slurm job (scontrol show job -o, on the host), nullopt once Slurm has
// forgotten it.
std::optional<std::pair<std::string, std::string>> scontrol_state(const std::string& host, std::int64_t id) {
  const CommandOutput c = on_host(host, fmt::format("scontrol show job -o {}", id));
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
const std::vector<std::string> kResumable = {"CANCELLED", "TIMEOUT", "PREEMPTED", "DEADLINE", "NODE_FAIL", "BOOT_FAIL"};

bool in(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

constexpr const char* kMarker = "slurm.done";

// The state of a Slurm job, with its reason: squeue while queued or running, then scontrol.
std::string slurm_state(const std::string& host, std::int64_t id) {
  const CommandOutput q = on_host(host, fmt::format("squeue -h -j {} -o '%T %r'", id));
  if (q.exit_code == 0 && !q.out.empty()) {
    const auto sp = q.out.find(' ');
    const std::string state = q.out.substr(0, sp);
    const std::string reason = sp == std::string::npos ? "" : q.out.substr(sp + 1);
    return reason.empty() || reason == "None" ? state : fmt::format("{} ({})", state, reason);
  }
  if (const auto s = scontrol_state(host, id))
    return s->second.empty() || s->second == "None" ? s->first : fmt::format("{} ({})", s->first, s->second);
  return "unknown to Slurm";
}

// The run folder on the host: <remote_dir>/<test>/runs/<label> (the local folder's last three parts).
std::string remote_folder(const BatchOptions& o, const Job& job) {
  const auto local = std::filesystem::absolute(job.run_dir);
  return (std::filesystem::path(o.remote_dir) / local.parent_path().parent_path().filename() / "runs" /
          local.filename())
      .string();
}

}  // namespace

RunDefaults read_run_defaults(const std::filesystem::path& file) {
  RunDefaults d;
  if (!std::filesystem::exists(file)) return d;
  const Config cfg = Config::from_file(file);
  const Section run = cfg.root().section("run");
  d.backend = run.text("backend", {.def = d.backend, .choices = {"local", "slurm", "ssh", "ssh+slurm"}});
  d.jobs = static_cast<int>(run.integer("jobs", {.def = d.jobs, .min = 1}));
  d.threads = static_cast<int>(run.integer("threads", {.def = d.threads, .min = 1}));
  BatchOptions& b = d.batch;
  b.partition = run.text("partition", {.def = b.partition});
  b.account = run.text("account", {.def = b.account});
  b.time_limit = run.text("time", {.def = b.time_limit});
  b.ranks = static_cast<int>(run.integer("ranks", {.def = b.ranks, .min = 1}));
  b.max_jobs = static_cast<int>(run.integer("max_jobs", {.def = b.max_jobs, .min = 1}));
  if (run.has("sbatch_args")) b.sbatch_args = run.texts("sbatch_args");
  b.grace_s = static_cast<int>(run.integer("grace_s", {.def = b.grace_s, .min = 1}));
  b.host = run.text("host", {.def = b.host});
  b.remote_dir = run.text("remote_dir", {.def = b.remote_dir});
  b.remote_program = run.text("remote_fast", {.def = b.remote_program});
  b.mpiexec = run.text("mpiexec", {.def = b.mpiexec});
  split_mpiexec(b.mpiexec, "run.mpiexec");  // not blank
  cfg.finish();
  return d;
}

std::string batch_backend_name(const BatchOptions& o) {
  if (o.host.empty()) return "slurm";
  return o.scheduler ? "ssh+slurm" : "ssh";
}

std::string slurm_job_script(const Job& job, const BatchOptions& o, const std::filesystem::path& program,
                             const std::string& dir) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# FAST aero run " << job.label << ", written by `fast aero test run --backend " << batch_backend_name(o)
    << "`.\n"
    << "# Run it again by hand with: cd " << sh_quoted(dir) << " && " << (o.scheduler ? "sbatch" : "bash")
    << " job.sbatch\n"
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
  const std::string launch =
      o.ranks > 1 ? (o.scheduler ? fmt::format("srun --ntasks={} --cpus-per-task={} ", o.ranks, o.threads)
                                 : fmt::format("{} -np {} ", o.mpiexec, o.ranks))
                  : "";
  s << "set -u\n"
    << "cd " << sh_quoted(dir) << " || exit 1\n"
    << "export OMP_NUM_THREADS=" << o.threads << "\n"
    << "rm -f " << kMarker << "\n"
    << "args=(" << sh_quoted(job.case_file.string()) << " -o " << sh_quoted(job.output_dir.string()) << ")\n"
    << "[ -f " << sh_quoted((job.output_dir / "checkpoint.bin").string()) << " ] && args+=(--restart)\n"
    << "echo \"$(date -u +%FT%TZ) job ${SLURM_JOB_ID:-$$} on $(hostname): " << launch << program.string()
    << " ${args[*]}\" >> solver.log\n"
    << launch << sh_quoted(program.string()) << " \"${args[@]}\" >> solver.log 2>&1 &\n"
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

std::optional<BatchHandle> parse_batch_handle(const std::string& handle) {
  auto number = [](const std::string& t) -> std::optional<std::int64_t> {
    try {
      std::size_t used = 0;
      const long long id = std::stoll(t, &used);
      if (used == t.size() && id > 0) return id;
    } catch (const std::exception&) {
    }
    return std::nullopt;
  };
  if (handle.rfind("slurm:", 0) == 0) {
    if (const auto id = number(handle.substr(6))) return BatchHandle{"slurm", "", "", *id};
    return std::nullopt;
  }
  for (const std::string backend : {"ssh+slurm", "ssh"}) {
    const std::string prefix = backend + "://";
    if (handle.rfind(prefix, 0) != 0) continue;
    const std::string rest = handle.substr(prefix.size());
    const auto slash = rest.find('/'), hash = rest.rfind('#');
    if (slash == std::string::npos || hash == std::string::npos || hash < slash || slash == 0) return std::nullopt;
    const auto id = number(rest.substr(hash + 1));
    if (!id) return std::nullopt;
    return BatchHandle{backend, rest.substr(0, slash), rest.substr(slash + 1, hash - slash - 1), *id};
  }
  return std::nullopt;
}

std::optional<std::int64_t> parse_slurm_handle(const std::string& handle) {
  const auto h = parse_batch_handle(handle);
  if (!h || h->backend != "slurm") return std::nullopt;
  return h->id;
}

BatchOptions options_for_handle(const BatchHandle& h) {
  BatchOptions o;
  o.host = h.host;
  o.scheduler = h.backend != "ssh";
  return o;
}

std::string batch_job_state(const BatchHandle& h) {
  if (h.backend != "ssh") {
    if (!h.folder.empty()) {
      const CommandOutput m = on_host(h.host, fmt::format("cat {}/{}", sh_quoted(h.folder), kMarker));
      if (m.exit_code == 0) return fmt::format("ended (exit {})", one_line(m.out));
    }
    return slurm_state(h.host, h.id);
  }
  const CommandOutput c = on_host(
      h.host, fmt::format("cat {0}/{1} 2>/dev/null || {{ kill -0 {2} 2>/dev/null && echo running; }} || echo gone",
                          sh_quoted(h.folder), kMarker, h.id));
  if (c.exit_code != 0) return fmt::format("unreachable: {}", one_line(c.out));
  return c.out == "running" || c.out == "gone" ? c.out : fmt::format("ended (exit {})", c.out);
}

void cancel_batch_jobs(const std::vector<BatchHandle>& jobs) {
  std::map<std::pair<std::string, std::string>, std::string> ids;  // (backend, host) → id list
  for (const auto& j : jobs) {
    auto& list = ids[{j.backend, j.host}];
    list += std::string(list.empty() ? "" : " ") + (j.backend == "ssh" ? "-" : "") + std::to_string(j.id);
  }
  for (const auto& [where, list] : ids) {
    const std::string cmd = where.first == "ssh" ? "kill -TERM " + list : "scancel --signal=TERM --full " + list;
    on_host_checked(where.second, cmd, where.first == "ssh" ? "kill" : "scancel");
  }
}

BatchExecutor::BatchExecutor(SolverCommand command, BatchOptions options) : options_(std::move(options)) {
  std::vector<const char*> tools;
  if (options_.host.empty())
    tools = {"sbatch", "squeue", "scontrol", "scancel"};
  else
    tools = {"ssh", "rsync"};
  for (const char* tool : tools)
    if (!find_program(tool))
      throw RuntimeError(options_.host.empty()
                             ? fmt::format("--backend slurm: {} is not in PATH (run on a Slurm login node, or use "
                                           "--backend ssh+slurm --host LOGIN-NODE)",
                                           tool)
                             : fmt::format("--backend {}: {} is not in PATH", name(), tool));
  if (options_.host.empty()) {
    const auto p = find_program(command.program);
    if (!p) throw RuntimeError(fmt::format("--backend slurm: the solver {} was not found", command.program.string()));
    program_ = *p;
  } else {
    program_ = options_.remote_program.empty() ? std::string("fast-flow") : options_.remote_program;
  }
  auto positive = [](const char* key, int v) {
    if (v < 1) throw InputError(ErrorContext{.key = key, .value = std::to_string(v), .expected = ">= 1"});
  };
  positive("--ranks", options_.ranks);
  positive("--threads", options_.threads);
  positive("--max-jobs", options_.max_jobs);
}

void BatchExecutor::preflight() {
  const std::string& host = options_.host;
  if (options_.scheduler) on_host_checked(host, "squeue -h -o %i > /dev/null", "squeue");
  if (host.empty()) return;
  const std::string prog = program_.string();
  const CommandOutput c = on_host(host, fmt::format("command -v {} > /dev/null", sh_quoted(prog)));
  if (c.exit_code == 255)
    throw RuntimeError(fmt::format("--backend {}: cannot reach {}: {}", name(), host, one_line(c.out)));
  if (c.exit_code != 0)
    throw RuntimeError(
        fmt::format("--backend {}: the solver {} is not on {} (install FAST there, or give "
                    "--remote-fast PATH)",
                    name(), prog, host));
  const std::string probe = (std::filesystem::path(options_.remote_dir) / ".fast-write-probe").string();
  const CommandOutput w = on_host(host, fmt::format("mkdir -p {0} && head -c 65536 /dev/zero > {1} && rm -f {1}",
                                                    sh_quoted(options_.remote_dir), sh_quoted(probe)));
  if (w.exit_code != 0)
    throw RuntimeError(fmt::format("--backend {}: cannot write into {} on {}: {}", name(), options_.remote_dir, host,
                                   one_line(w.out)));
}

void BatchExecutor::start(const Job& job) {
  const std::filesystem::path dir = std::filesystem::absolute(job.run_dir);
  Job j = job;
  j.threads = options_.threads;  // the job script asks for them
  std::error_code ec;
  std::filesystem::remove(dir / kMarker, ec);
  std::string folder = dir.string();
  const std::string& host = options_.host;
  if (!host.empty()) {
    // the folder on the host, absolute (the job script and Slurm's --chdir need it so)
    const std::string rel = remote_folder(options_, job);
    folder = on_host_checked(host, fmt::format("mkdir -p {0} && cd {0} && rm -f {1} && pwd", sh_quoted(rel), kMarker),
                             "preparing " + rel)
                 .out;
  }
  write_file_atomic(dir / "job.sbatch", slurm_job_script(j, options_, program_, folder));
  if (!host.empty()) copy_folder(dir.string(), host + ":" + folder);
  std::int64_t id = 0;
  CommandOutput c;
  if (options_.scheduler) {
    c = host.empty() ? run_command({"sbatch", "--parsable", "job.sbatch"}, dir)
                     : on_host(host, fmt::format("cd {} && sbatch --parsable job.sbatch", sh_quoted(folder)));
  } else {
    c = on_host(host, fmt::format("cd {} && {{ setsid nohup bash job.sbatch > /dev/null 2>&1 < /dev/null & echo $!; }}",
                                  sh_quoted(folder)));
  }
  try {
    id = std::stoll(c.out.substr(0, c.out.find(';')));
  } catch (const std::exception&) {
  }
  if (c.exit_code != 0 || id <= 0)
    throw RuntimeError(fmt::format("{} of {}{} failed: {}", options_.scheduler ? "sbatch" : "starting",
                                   folder + "/job.sbatch", host.empty() ? "" : " on " + host, one_line(c.out)));
  log::info("run {}: {} {}{}", job.label, options_.scheduler ? "submitted as Slurm job" : "started as process", id,
            host.empty() ? "" : " on " + host);
  Tracked t{job, id, host.empty() ? std::string() : folder, clock::now()};
  submitted_[job.id] = t;
  if (!options_.detach) jobs_[job.id] = t;
}

bool BatchExecutor::adopt(const Job& job, const std::string& handle) {
  const auto h = parse_batch_handle(handle);
  if (!h || h->backend != name() || h->host != options_.host) return false;
  Tracked t{job, h->id, h->folder, clock::now()};
  submitted_[job.id] = t;
  if (!options_.detach) jobs_[job.id] = t;
  return true;
}

std::string BatchExecutor::handle(std::int64_t job_id) const {
  const auto it = submitted_.find(job_id);
  if (it == submitted_.end()) return {};
  if (options_.host.empty()) return fmt::format("slurm:{}", it->second.id);
  return fmt::format("{}://{}/{}#{}", name(), options_.host, it->second.folder, it->second.id);
}

std::optional<JobResult> BatchExecutor::ended(const Tracked& t, bool query) const {
  JobResult r;
  r.id = t.job.id;
  r.wall_s = std::chrono::duration<double>(clock::now() - t.since).count();
  const std::filesystem::path dir = std::filesystem::absolute(t.job.run_dir);
  const std::string& host = options_.host;
  auto from_marker = [&]() -> std::optional<JobResult> {
    std::ifstream marker(dir / kMarker);
    int code = 0;
    if (!(marker >> code)) return std::nullopt;
    r.exit_code = code;
    r.succeeded = code == 0;
    r.interrupted = code == 130 || code == 143;
    if (!r.succeeded) {
      r.reason = fmt::format("{} {}: exit code {}", options_.scheduler ? "Slurm job" : "process", t.id, code);
      if (const std::string why = solver_log_reason(dir / "solver.log"); !why.empty()) r.reason += ": " + why;
    }
    return r;
  };
  if (host.empty())
    if (auto m = from_marker()) return m;
  if (!query) return std::nullopt;
  std::string state, reason;
  if (!host.empty()) {
    // one round trip: the marker, else the job's state
    const std::string probe =
        options_.scheduler
            ? fmt::format("cat {0}/{1} 2>/dev/null || squeue -h -j {2} -o %T 2>/dev/null | grep . || echo gone",
                          sh_quoted(t.folder), kMarker, t.id)
            : fmt::format("cat {0}/{1} 2>/dev/null || {{ kill -0 {2} 2>/dev/null && echo RUNNING; }} || echo gone",
                          sh_quoted(t.folder), kMarker, t.id);
    const CommandOutput c = on_host(host, probe);
    if (c.exit_code != 0) {
      log::warn("run {}: cannot reach {} ({}); trying again", t.job.label, host, one_line(c.out));
      return std::nullopt;
    }
    if (in(kGoing, c.out)) return std::nullopt;
    // ended: bring the folder back (outputs, solver.log, marker)
    try {
      copy_folder(host + ":" + t.folder, dir.string());
    } catch (const RuntimeError& e) {
      log::warn("run {}: {}; trying again", t.job.label, e.what());
      return std::nullopt;
    }
    if (auto m = from_marker()) return m;
    state = c.out;
    if (options_.scheduler)
      if (const auto s = scontrol_state(host, t.id)) std::tie(state, reason) = *s;
  } else {
    const CommandOutput q = run_command({"squeue", "-h", "-j", std::to_string(t.id), "-o", "%T"});
    if (q.exit_code == 0 && in(kGoing, q.out)) return std::nullopt;
    const auto s = scontrol_state("", t.id);
    if (s && in(kGoing, s->first)) return std::nullopt;
    if (auto m = from_marker()) return m;  // written while Slurm was asked
    state = s ? s->first : "unknown to Slurm";
    if (s) reason = s->second;
  }
  r.interrupted = options_.scheduler && in(kResumable, state);
  if (options_.scheduler)
    r.reason = fmt::format("Slurm job {} {}{}", t.id, state == "gone" ? "unknown to Slurm" : state,
                           !reason.empty() && reason != "None" ? " (" + reason + ")" : "");
  else
    r.reason =
        fmt::format("process {} on {} ended without writing its exit code (killed, or the host restarted)", t.id, host);
  if (const std::string why = solver_log_reason(dir / "solver.log"); !why.empty()) r.reason += ": " + why;
  return r;
}

std::optional<JobResult> BatchExecutor::wait_one(double timeout_s) {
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

void BatchExecutor::interrupt_all() {
  if (jobs_.empty()) return;
  std::string ids;
  for (const auto& [id, t] : jobs_) ids += (ids.empty() ? "" : ", ") + std::to_string(t.id);
  log::info(
      "{} job(s) go on ({}{}); `fast aero test status` and `wait` pick them up, `fast aero test cancel` "
      "stops them",
      jobs_.size(), ids, options_.host.empty() ? "" : " on " + options_.host);
  jobs_.clear();
}

}  // namespace fast::aero
