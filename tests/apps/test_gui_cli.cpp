// `fast gui` run as a user would: a missing front end is a one-line input error (exit 2); a
// non-loopback --host is served with a warning; the printed URL carries the port and a token.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("fast_test_gui_cli_" + std::to_string(::getpid()));
  fs::create_directories(d / "www");
  std::ofstream(d / "www" / "index.html") << "<!doctype html>";
  return d;
}

fast::test::CliResult run(const std::string& args) {
  return fast::test::run_cli(scratch(), FAST_BINARY, args);
}

// Start `fast ARGS` (a server), stop it by its PID after `seconds`; its stdout and stderr.
fast::test::CliResult serve_for(const std::string& args, int seconds) {
  const fs::path d = scratch();
  const std::string cmd = "cd " + d.string() + " && (" + FAST_BINARY + " " + args +
                          " > out.txt 2> err.txt & pid=$!; sleep " + std::to_string(seconds) +
                          "; kill $pid; wait $pid) >/dev/null 2>&1";
  fast::test::CliResult r;
  r.code = std::system(cmd.c_str());
  r.out = fast::test::slurp(d / "out.txt");
  r.err = fast::test::slurp(d / "err.txt");
  return r;
}

}  // namespace

TEST(GuiCli, MissingFrontEndIsAnInputError) {
  const auto r = run("--db g.db gui --port 0 --static-dir nowhere");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--static-dir"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("index.html"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(GuiCli, PrintsTheUrlAndWarnsOffLoopback) {
  const auto local = serve_for("--db g.db gui --port 0 --static-dir www", 2);
  const std::regex url(R"(fast gui: http://127\.0\.0\.1:[0-9]+/\?token=[0-9a-f]{32})");
  EXPECT_TRUE(std::regex_search(local.out, url)) << local.out << local.err;
  EXPECT_EQ(local.err.find("reachable from other machines"), std::string::npos) << local.err;
  const auto any = serve_for("--db g.db gui --host 0.0.0.0 --port 0 --static-dir www", 2);
  EXPECT_NE(any.out.find("http://0.0.0.0:"), std::string::npos) << any.out << any.err;
  EXPECT_NE(any.err.find("reachable from other machines"), std::string::npos) << any.err;
}
