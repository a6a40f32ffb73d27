// The job registry of `fast gui`: worker threads, progress, cancel flag, result.

#include "gui/jobs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "gui/api.hpp"

namespace fast::gui {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

const char* to_string(JobState s) {
  switch (s) {
    case JobState::running:
      return "running";
    case JobState::done:
      return "done";
    case JobState::failed:
      return "failed";
    case JobState::cancelled:
      return "cancelled";
  }
  return "?";
}

struct JobRegistry::Job final : JobContext {
  JobRegistry* owner = nullptr;
  std::string id, kind, key, title;
  JobState state = JobState::running;
  double fraction_ = 0;
  std::string message = "started", error;
  std::uint64_t version = 1;
  std::atomic<bool> cancel{false};
  JobResult result;
  Clock::time_point started = Clock::now(), finished;
  std::thread thread;

  bool cancelled() const override { return cancel.load(); }
  void progress(double f, const std::string& m) override {
    {
      std::lock_guard<std::mutex> lock(owner->mutex_);
      fraction_ = std::clamp(f, 0.0, 1.0);
      message = m;
      for (char& c : message)
        if (c == '\n' || c == '\r') c = ' ';
      ++version;
    }
    owner->changed_.notify_all();
  }
};

JobRegistry::JobRegistry(std::size_t max_running, std::size_t max_kept)
    : max_running_(std::max<std::size_t>(max_running, 1)), max_kept_(std::max<std::size_t>(max_kept, 1)) {}

JobRegistry::~JobRegistry() {
  shutdown();
  std::map<std::string, std::shared_ptr<Job>> jobs;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs = jobs_;
  }
  for (auto& [id, j] : jobs)
    if (j->thread.joinable()) j->thread.join();
}

void JobRegistry::shutdown() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shut_down_ = true;
    for (auto& [id, j] : jobs_) j->cancel = true;
  }
  changed_.notify_all();
}

bool JobRegistry::stopping() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return shut_down_;
}

bool JobRegistry::busy(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, j] : jobs_)
    if (j->state == JobState::running && j->key == key) return true;
  return false;
}

json JobRegistry::to_json(const Job& j) {
  const double elapsed =
      std::chrono::duration<double>((j.state == JobState::running ? Clock::now() : j.finished) - j.started).count();
  json out{{"id", j.id},
           {"kind", j.kind},
           {"title", j.title},
           {"state", to_string(j.state)},
           {"fraction", j.fraction_},
           {"message", j.message},
           {"version", j.version},
           {"cancel_requested", j.cancel.load()},
           {"elapsed_s", elapsed},
           {"has_file", !j.result.bytes.empty()}};
  if (j.state == JobState::failed) out["error"] = j.error;
  if (j.state == JobState::done) out["result"] = j.result.json;
  return out;
}

std::shared_ptr<JobRegistry::Job> JobRegistry::find(const std::string& id) const {
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) throw ApiError(404, fmt::format("no job {}", id));
  return it->second;
}

void JobRegistry::forget_old() {
  // finished jobs beyond max_kept, oldest first (their threads have ended or are ending)
  std::size_t finished = 0;
  for (const auto& [id, j] : jobs_) finished += j->state != JobState::running;
  for (auto it = order_.begin(); it != order_.end() && finished > max_kept_;) {
    auto& j = jobs_.at(*it);
    if (j->state == JobState::running) {
      ++it;
      continue;
    }
    if (j->thread.joinable()) j->thread.join();  // returns at once: the work has ended
    jobs_.erase(*it);
    it = order_.erase(it);
    --finished;
  }
}

json JobRegistry::start(const std::string& kind, const std::string& key, const std::string& title, Work work) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (shut_down_) throw ApiError(503, "the server is stopping");
  std::size_t running = 0;
  for (const auto& [id, j] : jobs_) {
    if (j->state != JobState::running) continue;
    ++running;
    if (!key.empty() && j->key == key)
      throw ApiError(409, fmt::format("{} is already running as job {}", title, j->id));
  }
  if (running >= max_running_)
    throw ApiError(429, fmt::format("{} jobs are running (the limit); wait for one to finish or cancel one", running));
  forget_old();
  auto job = std::make_shared<Job>();
  job->owner = this;
  job->id = fmt::format("j{}", next_id_++);
  job->kind = kind;
  job->key = key;
  job->title = title;
  jobs_[job->id] = job;
  order_.push_back(job->id);
  Job* j = job.get();
  job->thread = std::thread([this, j, work = std::move(work)] {
    JobResult r;
    std::string error;
    bool ok = false;
    try {
      r = work(*j);
      ok = true;
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = "unknown error";
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      j->finished = Clock::now();
      if (j->cancel) {
        j->state = JobState::cancelled;
        j->message = "cancelled";
      } else if (ok) {
        j->state = JobState::done;
        j->fraction_ = 1;
        j->message = "done";
        j->result = std::move(r);
      } else {
        j->state = JobState::failed;
        for (char& c : error)
          if (c == '\n' || c == '\r') c = ' ';
        j->error = error;
        j->message = "failed";
      }
      ++j->version;
    }
    changed_.notify_all();
  });
  return to_json(*job);
}

json JobRegistry::get(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return to_json(*find(id));
}

json JobRegistry::list() const {
  std::lock_guard<std::mutex> lock(mutex_);
  json out = json::array();
  for (const auto& id : order_) out.push_back(to_json(*jobs_.at(id)));
  return out;
}

json JobRegistry::cancel(const std::string& id) {
  std::shared_ptr<Job> j;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    j = find(id);
    if (j->state == JobState::running && !j->cancel) {
      j->cancel = true;
      j->message = "cancelling";
      ++j->version;
    }
  }
  changed_.notify_all();
  std::lock_guard<std::mutex> lock(mutex_);
  return to_json(*j);
}

json JobRegistry::wait(const std::string& id, std::uint64_t after, double timeout_s) const {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::shared_ptr<Job> j = find(id);
  changed_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                    [&] { return shut_down_ || j->version > after || j->state != JobState::running; });
  return to_json(*j);
}

JobResult JobRegistry::file(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::shared_ptr<Job> j = find(id);
  if (j->state != JobState::done) throw ApiError(409, fmt::format("job {} is {}, not done", id, to_string(j->state)));
  if (j->result.bytes.empty()) throw ApiError(404, fmt::format("job {} has no file", id));
  return j->result;
}

}  // namespace fast::gui
