#pragma once
// Running the `fast` binary from a test: `fast ARGS` in a folder, stdout and stderr captured.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fast::test {

struct CliResult {
  int code = -1;  // exit status (-1 when killed by a signal)
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Run `binary ARGS` in `dir` (a shell command line; out.txt and err.txt there hold the streams).
inline CliResult run_cli(const std::filesystem::path& dir, const std::string& binary, const std::string& args) {
  const std::string out = (dir / "out.txt").string(), err = (dir / "err.txt").string();
  const std::string cmd = "cd " + dir.string() + " && " + binary + " " + args + " > " + out + " 2> " + err;
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace fast::test
