// `fast aero test create/run/show/list`, `fast aero fit`, `fast dynamics` on the exported model and
// `fast report`, run as a user would, with a fake flow solver whose coefficients follow a known model
// (tests/aero/shapes.hpp, write_fake_trim_solver: C_Z = −1, C_X = 0, C_m = −0.01 (α − 110°) per
// degree; trim at 110°). Bad input exits 2 with one line "error: ..." and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "../aero/shapes.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using Result = fast::test::CliResult;
using fast::test::slurp;

// Run `fast ARGS` in `dir`, capturing stdout and stderr.
Result run(const fs::path& dir, const std::string& args) {
  return fast::test::run_cli(dir, FAST_BINARY, args);
}

void expect_input_error(const fs::path& dir, const std::string& args, const std::string& fragment) {
  const Result r = run(dir, args);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
  EXPECT_TRUE(r.err.starts_with("error: ")) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

std::string fmt_vertex(double x, double y, double z) {
  char b[96];
  std::snprintf(b, sizeof b, "%.6f %.6f %.6f", x, y, z);
  return b;
}

// A closed box 1.8 x 0.7 x 0.3 m (body axes, centred on the cg) as an ASCII STL, and its
// configuration file (80 kg, S = 0.6 m², c = 1.8 m, b = 0.7 m).
fs::path write_box_configuration(const fs::path& dir) {
  fs::create_directories(dir);
  const double hx = 0.9, hy = 0.35, hz = 0.15;
  auto v = [&](int k) { return fmt_vertex((k & 1 ? hx : -hx), (k & 2 ? hy : -hy), (k & 4 ? hz : -hz)); };
  const int tri[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::ofstream stl(dir / "box.stl");
  stl << "solid box\n";
  for (const auto& t : tri) {
    stl << " facet normal 0 0 0\n  outer loop\n";
    for (int k : t) stl << "   vertex " << v(k) << "\n";
    stl << "  endloop\n endfacet\n";
  }
  stl << "endsolid box\n";
  std::ofstream f(dir / "box.toml");
  f << "name = \"box\"\n[reference]\narea_m2 = 0.6\nlength_m = 1.8\nspan_m = 0.7\n"
       "[mass]\nmass_kg = 80.0\ninertia_kg_m2 = [[2.5, 0, 0], [0, 12.0, 0], [0, 0, 13.0]]\n"
       "[[part]]\nname = \"box\"\nmesh = \"box.stl\"\n";
  return dir / "box.toml";
}

}  // namespace

TEST(AeroCli, CreateRunShowListFitDynamicsReport) {
  const fs::path dir = aero_test::scratch("cli");
  write_box_configuration(dir);
  const fs::path solver = aero_test::write_fake_trim_solver(dir / "bin", 1.0, 110.0, 0.01);

  Result r =
      run(dir, "--db fast.db aero test create box5 --manikin box.toml --alpha 90:130:10 --beta 0 --speed 40 --re 1e5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("created test box5: 5 runs"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "aero" / "box5" / "runs" / "a+110.0_b+000.0" / "case.toml"));

  r = run(dir, "--db fast.db aero test list");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("box5"), std::string::npos) << r.out;

  r = run(dir, "-q --db fast.db aero test run box5 --jobs 2 --threads 1 --solver " + solver.string());
  ASSERT_EQ(r.code, 0) << r.err;

  r = run(dir, "--db fast.db aero test show box5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status_counts"]["done"].get<int>(), 5);
  ASSERT_EQ(j["runs"].size(), 5u);
  for (const auto& run_j : j["runs"]) {
    const double a = run_j["alpha_deg"].get<double>();
    // The fake model by hand: C_m = −0.01 (α − 110), C_Z = −1, C_D = sin α.
    EXPECT_NEAR(run_j["coefficients"]["Cm"]["mean"].get<double>(), -0.01 * (a - 110), 2e-3) << a;
    EXPECT_NEAR(run_j["coefficients"]["CZ"]["mean"].get<double>(), -1.0, 2e-3) << a;
    EXPECT_NEAR(run_j["coefficients"]["CD"]["mean"].get<double>(), std::sin(a * 3.141592653589793 / 180), 2e-3) << a;
  }
  r = run(dir, "--db fast.db aero test show box5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("a+130.0_b+000.0"), std::string::npos) << r.out;

  r = run(dir, "--db fast.db aero fit box5 --order 2 -o aero.toml --plot fits.svg");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir / "aero.toml"));
  EXPECT_TRUE(fs::exists(dir / "fits.svg"));

  // The exported model read back by `fast dynamics`: trim where C_m = 0, body level, V = √(2mg/(ρS)).
  r = run(dir, "dynamics aero.toml --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  ASSERT_FALSE(d["trim"].empty());
  EXPECT_NEAR(d["trim"][0]["alpha_deg"].get<double>(), 110.0, 0.05) << r.out.substr(0, 2000);
  const double v0 = std::sqrt(2 * 80 * 9.80665 / (1.225 * 0.6));
  EXPECT_NEAR(d["trim"][0]["V0_m_s"].get<double>(), v0, 0.01 * v0);

  r = run(dir, "--db fast.db report box5 -o box5-report");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "box5-report" / "report.html"));
  EXPECT_NE(slurp(dir / "box5-report" / "report.html").find("<svg"), std::string::npos);

  // A complete run's folder deleted by hand: a warning, its results kept, nothing rerun.
  fs::remove_all(dir / "aero" / "box5" / "runs" / "a+100.0_b+000.0");
  r = run(dir, "--db fast.db aero test run box5 --solver " + solver.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("deleted"), std::string::npos) << r.err;
  r = run(dir, "--db fast.db aero test show box5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status_counts"]["done"].get<int>(), 5);
}

TEST(AeroCli, BadInputExitsTwoWithOneLineAndWritesNothing) {
  const fs::path dir = aero_test::scratch("cli-bad");
  write_box_configuration(dir);
  expect_input_error(dir, "--db fast.db aero test create x --manikin nobody --alpha 90", "nobody");
  expect_input_error(dir, "--db fast.db aero test create x --manikin missing.toml --alpha 90", "missing.toml");
  // α outside the ±45° the test grid is built for (reference 90°).
  expect_input_error(dir, "--db fast.db aero test create wide --manikin box.toml --alpha 30:150:30", "deg");
  EXPECT_FALSE(fs::exists(dir / "aero" / "wide"));
  expect_input_error(dir, "--db fast.db aero test create x --manikin box.toml --alpha 90:80:10", "alpha");
  expect_input_error(dir, "--db fast.db aero test create x --manikin box.toml --grid huge", "huge");
  expect_input_error(dir, "--db fast.db aero test create x --manikin box.toml --immersed ghost", "--immersed");
  // rate runs: bad syntax, a rate alpha that is not a static run (one line naming the option)
  expect_input_error(dir, "--db fast.db aero test create x --manikin box.toml --alpha 90 --rates q:0.05", "--rates");
  expect_input_error(dir, "--db fast.db aero test create x --manikin box.toml --alpha 90 --rates \"q=0.05;s=0.1\"",
                     "'s' is not an axis");
  expect_input_error(dir, "--db fast.db aero test create x --manikin box.toml --alpha 90 --rates-rad-s q=1e3",
                     "--rates-rad-s");
  expect_input_error(dir,
                     "--db fast.db aero test create x --manikin box.toml --alpha 80,90 --rates q=0.05 --rate-alpha 85",
                     "--rate-alpha");
  EXPECT_FALSE(fs::exists(dir / "aero" / "x"));
  expect_input_error(dir, "--db fast.db aero test show nosuch", "nosuch");
  expect_input_error(dir, "--db fast.db aero fit nosuch -o a.toml", "nosuch");
  expect_input_error(dir, "--db fast.db report nosuch", "nosuch");
  const Result r = run(dir, "--db fast.db aero test list");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("wide"), std::string::npos) << r.out;
}

// --immersed reaches every run's case (the flow case's [immersed] method) and the stored settings.
TEST(AeroCli, ImmersedMethodReachesTheRunCases) {
  const fs::path dir = aero_test::scratch("cli-immersed");
  write_box_configuration(dir);
  const Result r = run(dir,
                       "--db fast.db aero test create sharp3 --manikin box.toml --alpha 100:120:10 --beta 0 "
                       "--speed 40 --re 1e5 --immersed sharp");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string toml = slurp(dir / "aero" / "sharp3" / "runs" / "a+110.0_b+000.0" / "case.toml");
  EXPECT_NE(toml.find("[immersed]\nmethod = \"sharp\""), std::string::npos) << toml;
  const Result show = run(dir, "--db fast.db aero test show sharp3 --json");
  ASSERT_EQ(show.code, 0) << show.err;
  EXPECT_NE(show.out.find("\"immersed_method\": \"sharp\""), std::string::npos) << show.out;
}

// Ctrl-C during `fast aero test run`: every run is complete or resumable, but the command did not
// finish its work: exit 130 (128 + SIGINT) and a line saying how many runs remain.
TEST(AeroCli, InterruptedRunExits130AndSaysHowManyRunsRemain) {
  const fs::path dir = aero_test::scratch("cli-int");
  write_box_configuration(dir);
  const fs::path solver = aero_test::write_fake_solver(dir / "bin", 1.0);
  ASSERT_EQ(
      run(dir, "--db fast.db aero test create t5 --manikin box.toml --alpha 90:130:10 --beta 0 --speed 40 --re 1e5")
          .code,
      0);
  const std::string out = (dir / "int-out.txt").string(), err = (dir / "int-err.txt").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(120);
    ::setenv("FAKE_SLEEP", "60", 1);
    if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr)) ::_exit(121);
    const std::string sv = solver.string();
    ::execl(FAST_BINARY, FAST_BINARY, "--db", "fast.db", "aero", "test", "run", "t5", "--jobs", "2", "--solver",
            sv.c_str(), static_cast<char*>(nullptr));
    ::_exit(122);
  }
  // wait until the solvers run (their logs exist), then Ctrl-C
  auto started = [&] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir / "aero" / "t5" / "runs")) n += fs::exists(e.path() / "solver.log");
    return n;
  };
  for (int i = 0; i < 500 && started() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 130) << slurp(err);
  // two interrupted, three never started: all five remain
  EXPECT_NE(slurp(err).find("interrupted: 5 run(s) of test t5 remain (2 interrupted, 3 not started)"),
            std::string::npos)
      << slurp(err);
}
