#pragma once
// Atomic file writes: content goes to a temporary file beside the target, is flushed to disk, and
// is renamed over the target only when complete. An interrupted program leaves either the old file
// or the new one, never half of one. A failed write (open, write, flush, close, fsync, rename) is a
// one-line RuntimeError "<target>: cannot write: <strerror>" (e.g. "No space left on device"); the
// temporary is removed and the target keeps its previous content.
// Fault injection for tests (docs/reliability.md): FAST_FAULT_FULL_DISK="<file name>:<n>[,...]"
// makes the n-th atomic write of a file with that name in this process fail with ENOSPC, as on a
// full disk (its content goes to /dev/full).

#include <filesystem>
#include <fstream>
#include <string_view>

namespace fast {

// Write `content` to `path` atomically (parent folders are created). RuntimeError on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Stream-style atomic writer: write to stream(), then commit(). Destroyed without commit(), the
// temporary file is removed and the target is untouched.
class AtomicWriter {
 public:
  explicit AtomicWriter(std::filesystem::path path, std::ios::openmode mode = std::ios::out);
  ~AtomicWriter();
  AtomicWriter(const AtomicWriter&) = delete;
  AtomicWriter& operator=(const AtomicWriter&) = delete;

  std::ostream& stream() { return out_; }
  const std::filesystem::path& temporary_path() const { return tmp_; }
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
  bool injected_failure_ = false;  // FAST_FAULT_FULL_DISK without /dev/full: commit() fails
};

// Remove the temporaries "<name>.tmp.<pid>" that writers killed before their commit (kill -9, a
// crash) left in `folder`: those whose process no longer exists on this machine and that were not
// modified for `min_age_s` seconds (a writer on another machine sharing the folder keeps its file
// fresh while it writes). Returns how many were removed; errors are ignored (best effort).
int remove_stale_temporaries(const std::filesystem::path& folder, double min_age_s = 60);

// Read a whole file; InputError naming the file when it cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace fast
