#include "aero/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"
#include "core/signals.hpp"

extern char** environ;

namespace fast::aero {

namespace {

using clock = std::chrono::steady_clock;

double seconds_since(clock::time_point t) {
  return std::chrono::duration<double>(clock::now() - t).count();
}

bool is_executable(const std::filesystem::path& p) {
  return std::filesystem::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::string solver_log_reason(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, last, last_error;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    last = line;
    if (line.find("error") != std::string::npos) last_error = line;
  }
  std::string r = !last_error.empty() ? last_error : last;
  if (r.size() > 300) r = r.substr(0, 300) + "...";
  return r;
}

std::optional<std::filesystem::path> find_program(const std::filesystem::path& program) {
  if (program.string().find('/') != std::string::npos) {
    if (is_executable(program)) return std::filesystem::absolute(program);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  std::size_t pos = 0;
  while (pos <= p.size()) {
    const auto colon = p.find(':', pos);
    const std::string dir = p.substr(pos, colon == std::string::npos ? std::string::npos : colon - pos);
    pos = colon == std::string::npos ? p.size() + 1 : colon + 1;
    const std::filesystem::path cand = std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (is_executable(cand)) return std::filesystem::absolute(cand);
  }
  return std::nullopt;
}

namespace {

// The processes whose parent is `parent` (from /proc/<pid>/stat).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    std::getline(in, stat);
    const auto shut = stat.rfind(')');  // the command name may hold blanks and parentheses
    if (shut == std::string::npos) continue;
    char state = 0;
    long ppid = 0;
    if (std::sscanf(stat.c_str() + shut + 1, " %c %ld", &state, &ppid) == 2 && ppid == parent)
      found.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return found;
}

}  // namespace

std::vector<std::string> split_mpiexec(const std::string& text, const std::string& key) {
  std::vector<std::string> words;
  std::size_t at = 0;
  while ((at = text.find_first_not_of(" \t", at)) != std::string::npos) {
    const std::size_t end = text.find_first_of(" \t", at);
    words.push_back(text.substr(at, end == std::string::npos ? std::string::npos : end - at));
    at = end;
  }
  if (words.empty())
    throw InputError(ErrorContext{.key = key, .value = "\"" + text + "\"", .expected = "an MPI launcher, e.g. mpirun"});
  return words;
}

LocalExecutor::LocalExecutor(SolverCommand command, int slots)
    : extra_args_(std::move(command.extra_args)), slots_(slots) {
  if (slots < 1) throw InputError(ErrorContext{.key = "--jobs", .value = std::to_string(slots), .expected = ">= 1"});
  if (command.ranks < 1)
    throw InputError(ErrorContext{.key = "--ranks", .value = std::to_string(command.ranks), .expected = ">= 1"});
  auto p = find_program(command.program);
  if (!p)
    throw RuntimeError(ErrorContext{
        .key = "solver",
        .value = command.program.string(),
        .detail = "the flow solver executable was not found (build the fast-flow target, or give its path)"});
  program_ = *p;
  if (command.ranks > 1) {
    if (command.mpiexec.empty()) command.mpiexec = {"mpirun"};
    const auto launcher = find_program(command.mpiexec.front());
    if (!launcher)
      throw RuntimeError(ErrorContext{
          .key = "mpiexec",
          .value = command.mpiexec.front(),
          .detail = fmt::format("the MPI launcher for --ranks {} was not found (install openmpi-bin, or give "
                                "--mpiexec)",
                                command.ranks)});
    launcher_ = command.mpiexec;
    launcher_.front() = launcher->string();
    launcher_.insert(launcher_.end(), {"-np", std::to_string(command.ranks)});
  }
}

LocalExecutor::~LocalExecutor() {
  // Never leave children behind: ask them to stop, then reap them.
  for (auto& [pid, c] : children_) stop(pid);
  for (auto& [pid, c] : children_) {
    int status = 0;
    ::waitpid(pid, &status, 0);
  }
}

void LocalExecutor::start(const Job& job) {
  const std::filesystem::path dir = std::filesystem::absolute(job.run_dir);
  std::filesystem::create_directories(dir / job.output_dir);
  // Everything the child needs is prepared before fork (only async-signal-safe calls after it).
  std::vector<std::string> args = launcher_;
  args.insert(args.end(), {program_.string(), job.case_file.string(), "-o", job.output_dir.string()});
  args.insert(args.end(), extra_args_.begin(), extra_args_.end());
  args.insert(args.end(), job.extra_args.begin(), job.extra_args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_store;
  for (char** e = environ; e && *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env_store.emplace_back(*e);
  env_store.push_back(fmt::format("OMP_NUM_THREADS={}", std::max(job.threads, 1)));
  std::vector<char*> envp;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string dir_s = dir.string();
  const std::string log_s = (dir / "solver.log").string();
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0)
    throw RuntimeError(
        ErrorContext{.detail = fmt::format("cannot start the solver: fork failed ({})", std::strerror(errno))});
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(126);
    // Default signal dispositions in the solver (the runner's handlers are not inherited by exec,
    // but an ignored signal would be).
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    if (::chdir(dir_s.c_str()) != 0) ::_exit(126);
    const int fd = ::open(log_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  children_[pid] = Child{job, clock::now(), false, std::nullopt};
  log::debug("started {} (pid {}) in {}", job.label, pid, dir_s);
}

std::optional<JobResult> LocalExecutor::wait_one(double timeout_s) {
  const auto deadline = clock::now() + std::chrono::duration<double>(timeout_s);
  while (!children_.empty()) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0 && children_.count(pid)) {
      Child c = children_[pid];
      children_.erase(pid);
      JobResult r;
      r.id = c.job.id;
      r.wall_s = seconds_since(c.started);
      if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
      r.succeeded = r.exit_code == 0;
      r.interrupted = !r.succeeded && c.interrupted;
      if (!r.succeeded) {
        const std::string why = solver_log_reason(std::filesystem::absolute(c.job.run_dir) / "solver.log");
        if (r.exit_code == 127)
          r.reason = "the solver could not be executed";
        else if (r.signal)
          r.reason = fmt::format("killed by signal {} ({})", r.signal, strsignal(r.signal));
        else
          r.reason = fmt::format("exit code {}", r.exit_code);
        if (!why.empty()) r.reason += ": " + why;
      }
      return r;
    }
    // Kill jobs that ignore an interrupt for too long (a launcher's ranks first).
    for (auto& [p, c] : children_)
      if (c.interrupt_time && seconds_since(*c.interrupt_time) > kill_timeout_s_) {
        if (!launcher_.empty())
          for (const pid_t r : children_of(p)) ::kill(r, SIGKILL);
        ::kill(p, SIGKILL);
        c.interrupt_time.reset();
      }
    if (clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::nullopt;
}

void LocalExecutor::interrupt_all() {
  for (auto& [pid, c] : children_) {
    if (c.interrupted) continue;
    c.interrupted = true;
    c.interrupt_time = clock::now();
    stop(pid);
  }
}

void LocalExecutor::stop(int pid) const {
  // with a launcher: its ranks (it exits when they have); none started yet: the launcher
  const std::vector<pid_t> ranks = launcher_.empty() ? std::vector<pid_t>{} : children_of(pid);
  if (ranks.empty()) ::kill(pid, SIGTERM);
  for (const pid_t r : ranks) ::kill(r, SIGTERM);
}

std::string progress_text(int total, int finished, int failed, const std::vector<RunningJobState>& running,
                          double elapsed_s, double mean_run_s) {
  std::string s = fmt::format("{}/{} runs done", finished, total);
  if (failed) s += fmt::format(", {} failed", failed);
  double equivalent = finished + failed;
  bool all_known = true;
  for (const auto& r : running) {
    s += fmt::format("; {}", r.label);
    if (r.fraction && *r.fraction > 0) {
      const double f = std::min(*r.fraction, 1.0);
      equivalent += f;
      s += fmt::format(" {:.0f}% ETA {}", 100 * f, Progress::format_duration(r.elapsed_s * (1 - f) / f));
    } else if (mean_run_s > 0) {
      const double f = std::min(r.elapsed_s / mean_run_s, 0.99);
      equivalent += f;
      s += fmt::format(" ETA ~{}", Progress::format_duration(std::max(mean_run_s - r.elapsed_s, 0.0)));
    } else {
      all_known = false;
      s += " started";
    }
  }
  if (equivalent > 0 && (all_known || finished + failed > 0))
    s += fmt::format("; test ETA {}", Progress::format_duration(elapsed_s * (total - equivalent) / equivalent));
  return s;
}

double RunnerProgress::fraction() const {
  double done = succeeded + failed;
  if (running)
    for (const auto& r : *running)
      if (r.fraction) done += std::clamp(*r.fraction, 0.0, 1.0);
  return total > 0 ? std::min(done / total, 1.0) : 1.0;
}

RunnerSummary run_jobs(Executor& ex, const std::vector<Job>& jobs, const RunnerCallbacks& cb, const RunnerOptions& o) {
  RunnerSummary sum;
  const auto t0 = clock::now();
  auto last_report = t0;
  auto last_progress = t0;
  std::map<std::int64_t, std::pair<Job, clock::time_point>> active;
  const int total = static_cast<int>(jobs.size());
  auto running_states = [&] {
    std::vector<RunningJobState> states;
    for (const auto& [id, a] : active)
      states.push_back(
          {a.first.label, seconds_since(a.second), cb.fraction_done ? cb.fraction_done(a.first) : std::nullopt});
    return states;
  };
  auto progress = [&] {
    if (!o.on_progress) return;
    last_progress = clock::now();
    std::vector<RunningJobState> states = running_states();
    o.on_progress(RunnerProgress{.total = total,
                                 .succeeded = sum.succeeded,
                                 .failed = sum.failed,
                                 .interrupted = sum.interrupted,
                                 .running = &states,
                                 .elapsed_s = seconds_since(t0)});
  };
  std::size_t next = 0;
  bool stopping = false;
  double total_run_s = 0;
  int timed_runs = 0;
  auto finish = [&](const JobResult& r) {
    auto it = active.find(r.id);
    const Job job = it != active.end() ? it->second.first : Job{.id = r.id};
    if (it != active.end()) active.erase(it);
    if (r.succeeded) {
      ++sum.succeeded;
      total_run_s += r.wall_s;
      ++timed_runs;
    } else if (r.interrupted) {
      ++sum.interrupted;
    } else {
      ++sum.failed;
    }
    if (cb.on_finish) cb.on_finish(job, r);
    if (r.succeeded)
      log::info("run {} done in {}", job.label, Progress::format_duration(r.wall_s));
    else if (r.interrupted)
      log::info("run {} interrupted: resumable", job.label);
    else
      log::warn("run {} failed: {}", job.label, r.reason);
    progress();
  };
  progress();
  while ((next < jobs.size() && !stopping) || ex.running() > 0) {
    if (!stopping && (stop_requested() || (o.stop && o.stop()))) {
      stopping = true;
      log::warn("stop requested: waiting for {} running run(s) to checkpoint and stop; no new runs start",
                ex.running());
      ex.interrupt_all();
      if (ex.running() == 0) break;
    }
    while (!stopping && next < jobs.size() && static_cast<int>(ex.running()) < ex.slots()) {
      Job j = jobs[next++];
      // Fewer runs left than idle slots (the last runs): the threads of the slots that would stay
      // idle go to this run (the first of them takes the spare; the others keep their own).
      {
        int in_use = 0;
        for (const auto& [id, a] : active) in_use += std::max(a.first.threads, 1);
        const int base = std::max(j.threads, 1);
        const int idle = ex.slots() * base - in_use;
        const int left = static_cast<int>(jobs.size() - next) + 1;  // this one included
        if (left * base < idle) {
          j.threads = idle - (left - 1) * base;
          log::debug("run {}: {} thread(s), the idle slots' too ({} run(s) left for {} slot(s))", j.label, j.threads,
                     left, ex.slots());
        }
      }
      if (!j.handle.empty() && ex.adopt(j, j.handle)) {
        if (cb.on_adopted) cb.on_adopted(j);
        active[j.id] = {j, clock::now()};
        continue;
      }
      if (cb.on_start) cb.on_start(j);
      try {
        ex.start(j);
      } catch (const Error& e) {
        JobResult r{.id = j.id, .reason = e.what()};
        ++sum.failed;
        if (cb.on_finish) cb.on_finish(j, r);
        progress();
        continue;
      }
      if (const std::string h = ex.handle(j.id); !h.empty() && cb.on_submitted) cb.on_submitted(j, h);
      active[j.id] = {j, clock::now()};
      progress();
    }
    if (o.look_once && next == jobs.size() && !stopping) {
      stopping = true;  // the jobs that have already ended are reported, the others left running
      while (auto r = ex.wait_one(0)) finish(*r);
      ex.interrupt_all();
      if (ex.running() == 0) break;
      continue;
    }
    if (auto r = ex.wait_one(o.poll_s)) finish(*r);
    if (seconds_since(last_progress) >= o.progress_interval_s && !active.empty()) progress();
    if (seconds_since(last_report) >= o.report_interval_s && !active.empty()) {
      last_report = clock::now();
      const std::vector<RunningJobState> states = running_states();
      log::info("{}", progress_text(total, sum.succeeded, sum.failed, states, seconds_since(t0),
                                    timed_runs ? total_run_s / timed_runs : 0.0));
    }
  }
  sum.not_started = static_cast<int>(jobs.size() - next);
  sum.detached = static_cast<int>(active.size());
  sum.wall_s = seconds_since(t0);
  return sum;
}

}  // namespace fast::aero
