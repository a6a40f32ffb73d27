#pragma once
// Long work of `fast gui` (the CGAL union export, an aero test run) on worker threads: one registry
// of jobs, each with an id ("j1", "j2", ...), a kind, a state (running, done, failed, cancelled), a
// progress fraction 0..1 with a one-line message, a cancel flag, and its result (JSON, and for an
// export the file's bytes) or error. The server streams a job's changes as server-sent events
// (server.cpp) and cancels it on request; the work polls JobContext::cancelled() at the points where
// it can stop.
//
// Bounded: at most max_running jobs run at once (a further start is ApiError 429), and at most
// max_kept finished jobs are remembered (the oldest are forgotten). One job per key at a time (a
// second run of the same test while one runs is ApiError 409).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

namespace fast::gui {

enum class JobState { running, done, failed, cancelled };
const char* to_string(JobState s);

// What the work sees of its job.
class JobContext {
 public:
  virtual ~JobContext() = default;
  virtual bool cancelled() const = 0;
  // fraction 0..1 (clamped), message one line.
  virtual void progress(double fraction, const std::string& message) = 0;
};

struct JobResult {
  nlohmann::json json = nlohmann::json::object();
  std::string bytes, mime, filename;  // a file to download (exports), else empty
};

class JobRegistry {
 public:
  using Work = std::function<JobResult(JobContext&)>;
  explicit JobRegistry(std::size_t max_running = 2, std::size_t max_kept = 64);
  // Cancels every running job and waits for their threads.
  ~JobRegistry();
  JobRegistry(const JobRegistry&) = delete;
  JobRegistry& operator=(const JobRegistry&) = delete;

  // Start `work` on a new thread; returns the job's JSON (below). 429 when max_running run; 409 when
  // a running job has the same non-empty key. A work that throws ends "failed" with the message; one
  // that returns after its cancel flag was set ends "cancelled".
  nlohmann::json start(const std::string& kind, const std::string& key, const std::string& title, Work work);
  // {id, kind, title, state, fraction, message, version, error?, result?, elapsed_s, has_file}; 404 unknown id.
  nlohmann::json get(const std::string& id) const;
  nlohmann::json list() const;
  // Set the cancel flag (a finished job is left as it is); the job's JSON. 404 unknown id.
  nlohmann::json cancel(const std::string& id);
  // Wait until the job's version exceeds `after` or it has finished, at most timeout_s; the job's
  // JSON then (version tells whether it changed). 404 unknown id.
  nlohmann::json wait(const std::string& id, std::uint64_t after, double timeout_s) const;
  // The file of a finished job (409 when the job has not finished well, 404 without a file).
  JobResult file(const std::string& id) const;
  // True while a job with this key runs.
  bool busy(const std::string& key) const;
  // Cancel everything and make waiters return (server stop); stopping() is true afterwards.
  void shutdown();
  bool stopping() const;

 private:
  struct Job;
  std::shared_ptr<Job> find(const std::string& id) const;
  static nlohmann::json to_json(const Job& j);
  void forget_old();

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::list<std::string> order_;  // ids, oldest first
  std::size_t max_running_, max_kept_;
  int next_id_ = 1;
  bool shut_down_ = false;
};

}  // namespace fast::gui
