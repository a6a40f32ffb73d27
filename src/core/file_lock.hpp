#pragma once
// An exclusive lock on a file (flock(2)), held while the FileLock object lives.
//
// The kernel drops the lock when the holder's process ends, however it ends (Ctrl-C, a crash,
// kill -9), so a dead holder never leaves a stale lock behind; the lock file itself stays in place
// and holds the holder's PID, for messages only. The descriptor is close-on-exec: child programs
// (the solver) do not inherit the lock.

#include <filesystem>
#include <optional>

namespace fast {

class FileLock {
 public:
  // Take the lock without waiting (the file and its folder are created): nullopt when another
  // holder (another process, or another FileLock of this one) has it. RuntimeError naming the file
  // when it cannot be opened.
  static std::optional<FileLock> try_acquire(const std::filesystem::path& file);
  // The PID the current holder wrote into `file`; 0 when unknown.
  static long holder_pid(const std::filesystem::path& file);

  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

  const std::filesystem::path& path() const { return path_; }

 private:
  FileLock(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::filesystem::path path_;
};

}  // namespace fast
