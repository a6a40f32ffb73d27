// `fast gui`'s long work and Tests panel over HTTP: jobs with server-sent progress events and cancel
// (the union export, an aero test run) and the aero test endpoints. A Server on a free loopback port,
// httplib::Client against it; the aero runs use the fake solvers of tests/aero/shapes.hpp, whose
// coefficients follow a known model, so that the fit, trim and terminal velocity the server reports
// are checked against that model, and the stored rows against the aero library read directly.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "../aero/shapes.hpp"
#include "aero/aero_test.hpp"
#include "aero/runner.hpp"
#include "core/units.hpp"
#include "gui/api.hpp"
#include "gui/jobs.hpp"
#include "gui/server.hpp"
#include "manikin/export.hpp"
#include "manikin/manikin.hpp"
#include "manikin/spec_json.hpp"
#include "manikin/store.hpp"
#include "mesh/mesh_check.hpp"
#include "mesh/mesh_io.hpp"

// after Eigen: httplib pulls in <resolv.h>, whose _res macro breaks Eigen's headers
#include <httplib.h>

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Event {
  std::string name;
  json data;
};

class GuiJobs : public ::testing::Test {
 protected:
  // The fake solver of the runs: `trim` (coefficients with a trim at 88 deg) or `slow` (pure drag;
  // FAKE_SLEEP delays it, SIGTERM stops it as fast-flow would).
  void start(bool slow_solver, std::size_t max_jobs = 2) {
    dir_ = aero_test::scratch(std::string("gui-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fast::gui::ServerOptions o;
    o.port = 0;
    o.db_file = dir_ / "fast.db";
    o.max_body_bytes = 64 * 1024;
    o.max_jobs = max_jobs;
    o.solver = slow_solver ? aero_test::write_fake_solver(dir_ / "bin", 1.0)
                           : aero_test::write_fake_trim_solver(dir_ / "bin", kCz0, kTrimDeg, kCmSlope);
    server_ = std::make_unique<fast::gui::Server>(o);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
    ASSERT_TRUE(server_->wait_until_running(10));
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(120, 0);
    auth_ = {{"X-Fast-Token", server_->token()}};
  }
  void TearDown() override {
    ::unsetenv("FAKE_SLEEP");
    if (server_) server_->stop();
    if (thread_.joinable()) thread_.join();
    server_.reset();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  json call(const std::string& method, const std::string& path, const json& body = nullptr, int* status = nullptr) {
    httplib::Result r = method == "GET"      ? client_->Get(path, auth_)
                        : method == "DELETE" ? client_->Delete(path, auth_)
                                             : client_->Post(path, auth_, body.dump(), "application/json");
    EXPECT_TRUE(r) << method << " " << path;
    if (!r) return nullptr;
    if (status) {
      *status = r->status;
    } else {
      EXPECT_EQ(r->status, 200) << method << " " << path << ": " << r->body;
    }
    return json::parse(r->body, nullptr, false);
  }
  std::string refused(const std::string& method, const std::string& path, const json& body, int want) {
    int status = 0;
    const json j = call(method, path, body, &status);
    EXPECT_EQ(status, want) << method << " " << path << ": " << j.dump();
    EXPECT_TRUE(j.is_object() && j.contains("error")) << j.dump();
    const std::string e = j.is_object() ? j.value("error", std::string()) : std::string();
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    return e;
  }
  // The event stream of a job until its end event (or `stop` returns true on an event).
  std::vector<Event> events(const std::string& job, const std::function<bool(const Event&)>& stop = {}) {
    std::vector<Event> out;
    std::string buffer;
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(120, 0);
    std::string content_type;
    c.Get(
        "/api/jobs/" + job + "/events", auth_,
        [&](const httplib::Response& r) {
          content_type = r.get_header_value("Content-Type");
          return r.status == 200;
        },
        [&](const char* data, std::size_t n) {
          buffer.append(data, n);
          for (auto end = buffer.find("\n\n"); end != std::string::npos; end = buffer.find("\n\n")) {
            const std::string block = buffer.substr(0, end);
            buffer.erase(0, end + 2);
            Event e;
            std::istringstream lines(block);
            for (std::string line; std::getline(lines, line);) {
              if (line.rfind("event: ", 0) == 0) e.name = line.substr(7);
              if (line.rfind("data: ", 0) == 0) e.data = json::parse(line.substr(6));
            }
            if (e.name.empty()) continue;  // a comment (keep-alive)
            out.push_back(e);
            if (e.name == "end" || (stop && stop(e))) return false;
          }
          return true;
        });
    EXPECT_EQ(content_type.rfind("text/event-stream", 0), 0u) << content_type;
    return out;
  }
  // A working manikin of the survey's median man in the box pose: its id.
  std::string manikin() {
    const json s = call("POST", "/api/manikins", {{"preset", 50}, {"sex", "male"}, {"pose", "box"}});
    return s.at("id").get<std::string>();
  }
  std::vector<std::string> test_names() {
    std::vector<std::string> n;
    for (const auto& t : fast::aero::list_tests(dir_ / "fast.db")) n.push_back(t.name);
    return n;
  }

  static constexpr double kCz0 = 1.2, kTrimDeg = 88, kCmSlope = 0.01;
  fs::path dir_;
  std::unique_ptr<fast::gui::Server> server_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
  httplib::Headers auth_;
};

// Progress fractions of a stream: within [0, 1] and never decreasing.
void expect_monotone(const std::vector<Event>& ev) {
  double last = 0;
  for (const auto& e : ev) {
    const double f = e.data.at("fraction").get<double>();
    EXPECT_GE(f, last - 1e-12) << e.data.dump();
    EXPECT_LE(f, 1.0);
    last = f;
  }
}

TEST_F(GuiJobs, CreatesRunsAndAnalysesATinyTestOfTheWorkingManikin) {
  start(false);
  const std::string id = manikin();
  const json t = call("POST", "/api/tests",
                      {{"id", id},
                       {"name", "tiny"},
                       {"alpha", "80,100"},
                       {"beta", "0"},
                       {"speed_m_s", 40},
                       {"grid", 6},
                       {"flow_lengths", 2}});
  // the stored test, read by the aero library: the matrix, the speed and the manikin's mass
  const fast::aero::AeroTest stored = fast::aero::load_test(dir_ / "fast.db", "tiny");
  ASSERT_EQ(stored.runs.size(), 2u);
  EXPECT_EQ(stored.record.alpha_deg, (std::vector<double>{80, 100}));
  EXPECT_DOUBLE_EQ(stored.record.airspeed_m_s, 40);
  const json state = call("GET", "/api/manikins/" + id);
  const auto model = fast::manikin::ManikinModel::build(fast::manikin::spec_from_json(state.at("spec"), "test"));
  const double mass = model.total_body().mass;
  EXPECT_NEAR(json::parse(stored.record.configuration_json).at("mass_kg").get<double>(), mass, 1e-9);
  for (const auto& r : stored.runs) EXPECT_EQ(r.status, fast::aero::RunStatus::pending);
  EXPECT_EQ(t.at("runs").size(), 2u);
  const json list = call("GET", "/api/tests");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].at("pending"), 2);

  // run it as a job: monotone progress events, then the end with both runs done
  const json job = call("POST", "/api/jobs/aero-run", {{"test", "tiny"}});
  EXPECT_EQ(job.at("state"), "running");
  const auto ev = events(job.at("id").get<std::string>());
  ASSERT_FALSE(ev.empty());
  expect_monotone(ev);
  EXPECT_EQ(ev.back().name, "end");
  EXPECT_EQ(ev.back().data.at("state"), "done") << ev.back().data.dump();
  EXPECT_EQ(ev.back().data.at("result").at("succeeded"), 2);
  EXPECT_DOUBLE_EQ(ev.back().data.at("fraction").get<double>(), 1.0);
  for (const auto& r : fast::aero::load_test(dir_ / "fast.db", "tiny").runs)
    EXPECT_EQ(r.status, fast::aero::RunStatus::done);

  // the analysis: the fake model's coefficients, its trim and terminal velocity
  const json a = call("POST", "/api/tests/tiny/analysis", json::object());
  const json* cm = nullptr;
  for (const auto& c : a.at("coefficients"))
    if (c.at("name") == "Cm") cm = &c;
  ASSERT_NE(cm, nullptr);
  ASSERT_EQ(cm->at("points").size(), 2u);
  for (const auto& p : cm->at("points")) {
    const double alpha = p.at("alpha_deg").get<double>();
    EXPECT_NEAR(p.at("mean").get<double>(), -kCmSlope * (alpha - kTrimDeg), 2e-3) << alpha;
  }
  // the fitted curve crosses zero at the trim
  const auto& curve = cm->at("curves").at(0);
  const auto& al = curve.at("alpha_deg");
  const auto& v = curve.at("value");
  ASSERT_EQ(al.size(), v.size());
  EXPECT_NEAR(al.front().get<double>(), 80, 1e-9);
  EXPECT_NEAR(al.back().get<double>(), 100, 1e-9);
  EXPECT_GT(v.front().get<double>(), 0);
  EXPECT_LT(v.back().get<double>(), 0);
  ASSERT_TRUE(a.at("trim").is_object()) << a.dump();
  EXPECT_NEAR(a.at("trim").at("alpha_deg").get<double>(), kTrimDeg, 0.3);
  EXPECT_TRUE(a.at("trim").at("statically_stable").get<bool>());
  // terminal speed of the model: the resultant force cz0 q S balances the weight
  const double area = json::parse(stored.record.configuration_json).at("reference").at("area_m2").get<double>();
  ASSERT_GE(a.at("terminal").size(), 1u);
  const json& sea = a.at("terminal")[0];
  EXPECT_NEAR(sea.at("altitude_m").get<double>(), 0, 1e-9);
  const double expected =
      std::sqrt(2 * mass * fast::units::standard_gravity_m_s2 / (sea.at("density_kg_m3").get<double>() * area * kCz0));
  EXPECT_NEAR(sea.at("airspeed_m_s").get<double>(), expected, 0.01 * expected);
  EXPECT_NEAR(sea.at("density_kg_m3").get<double>(), 1.225, 1e-3);
  EXPECT_FALSE(a.at("modes").empty());
  EXPECT_TRUE(call("GET", "/api/tests/tiny").at("report_ready").get<bool>());

  // the report through the token-protected endpoint, nothing else from the folder
  const auto r = client_->Get("/api/tests/tiny/report/report.html", auth_);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type").rfind("text/html", 0), 0u);
  EXPECT_NE(r->body.find("tiny"), std::string::npos);
  EXPECT_EQ(client_->Get("/api/tests/tiny/report/report.html")->status, 401);
  for (const char* bad : {"..%2F..%2Ffast.db", "..", "report", "aero.toml.bak", "%2e%2e%2freport.html"})
    refused("GET", std::string("/api/tests/tiny/report/") + bad, nullptr, 404);
  fs::create_symlink(dir_ / "fast.db", fs::path(stored.record.folder) / "report" / "link.csv");
  refused("GET", "/api/tests/tiny/report/link.csv", nullptr, 404);
  // the fake solver writes no flow field: the slice says so
  EXPECT_NE(refused("GET", "/api/tests/tiny/runs/" + stored.runs[0].label + "/slice", nullptr, 404).find("flow field"),
            std::string::npos);
  refused("GET", "/api/tests/tiny/runs/a+000.0_b+000.0/slice", nullptr, 404);

  // a second run of the complete test has nothing to do; delete removes rows and folder
  const auto again = events(call("POST", "/api/jobs/aero-run", {{"test", "tiny"}}).at("id").get<std::string>());
  EXPECT_EQ(again.back().data.at("result").at("skipped_done"), 2);
  EXPECT_TRUE(call("DELETE", "/api/tests/tiny").empty());
  EXPECT_TRUE(test_names().empty());
  EXPECT_FALSE(fs::exists(stored.record.folder));
}

TEST_F(GuiJobs, RefusesBadTestRequestsAndChangesNothing) {
  start(false);
  const std::string id = manikin();
  call("POST", "/api/tests", {{"id", id}, {"name", "kept"}, {"alpha", "80,100"}, {"grid", 6}});
  const auto before = fast::aero::load_test(dir_ / "fast.db", "kept");
  const auto folders = std::distance(fs::directory_iterator(dir_ / "aero"), fs::directory_iterator());
  auto body = [&](json patch) {
    json b = {{"id", id}, {"name", "new"}, {"alpha", "80,100"}, {"grid", 6}};
    b.merge_patch(patch);
    return b;
  };
  EXPECT_NE(refused("POST", "/api/tests", body({{"alpha", "80:100:0"}}), 400).find("alpha"), std::string::npos);
  refused("POST", "/api/tests", body({{"alpha", "eighty"}}), 400);
  refused("POST", "/api/tests", body({{"alpha", json::array({80, 100})}}), 400);
  refused("POST", "/api/tests", body({{"beta", "0:10:-5"}}), 400);
  refused("POST", "/api/tests", body({{"speed_m_s", -5}}), 400);
  refused("POST", "/api/tests", body({{"grid", 1}}), 400);
  refused("POST", "/api/tests", body({{"grid", "superfine"}}), 400);
  refused("POST", "/api/tests", body({{"name", "../escape"}}), 400);
  refused("POST", "/api/tests", body({{"name", "kept"}}), 409);
  refused("POST", "/api/tests", body({{"id", "m99"}}), 404);
  refused("POST", "/api/tests", "not an object", 400);
  refused("GET", "/api/tests/none", nullptr, 404);
  refused("DELETE", "/api/tests/none", nullptr, 404);
  refused("POST", "/api/tests/none/analysis", json::object(), 404);
  EXPECT_NE(refused("POST", "/api/tests/kept/analysis", json::object(), 400).find("no run is complete"),
            std::string::npos);
  refused("POST", "/api/tests/kept/analysis", {{"order", 9}}, 400);
  refused("POST", "/api/jobs/aero-run", {{"test", "none"}}, 404);
  refused("POST", "/api/jobs/aero-run", json::object(), 400);
  // no fast.toml [run]: the cluster back ends are not offered, nor accepted
  EXPECT_EQ(call("GET", "/api/backends").at("backends"), json::array({"local"}));
  EXPECT_NE(refused("POST", "/api/jobs/aero-run", {{"test", "kept"}, {"backend", "slurm"}}, 400).find("slurm"),
            std::string::npos);
  refused("POST", "/api/jobs/aero-run", {{"test", "kept"}, {"jobs", 0}}, 400);
  refused("POST", "/api/jobs/nope/cancel", json::object(), 404);
  refused("GET", "/api/jobs/nope", nullptr, 404);
  refused("GET", "/api/jobs/nope/events", nullptr, 404);
  refused("GET", "/api/jobs/nope/file", nullptr, 404);
  // oversize: 413 before anything is read
  const auto big = client_->Post("/api/tests", auth_, std::string(100 * 1024, ' '), "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_EQ(client_->Post("/api/tests", body(json::object()).dump(), "application/json")->status, 401);
  // nothing changed: one test, its runs as they were, no new folder
  EXPECT_EQ(test_names(), std::vector<std::string>{"kept"});
  const auto after = fast::aero::load_test(dir_ / "fast.db", "kept");
  ASSERT_EQ(after.runs.size(), before.runs.size());
  for (std::size_t k = 0; k < after.runs.size(); ++k) {
    EXPECT_EQ(after.runs[k].status, fast::aero::RunStatus::pending);
    EXPECT_EQ(after.runs[k].attempts, before.runs[k].attempts);
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "aero"), fs::directory_iterator()), folders);
  EXPECT_TRUE(call("GET", "/api/jobs").empty());
}

// The cluster back ends are offered only when the workspace's fast.toml [run] names one (nothing is
// started here: no Slurm in these tests); a bad fast.toml is a one-line 400.
TEST_F(GuiJobs, ClusterBackEndsComeFromTheWorkspaceConfiguration) {
  start(false);
  EXPECT_EQ(call("GET", "/api/backends").at("backends"), json::array({"local"}));
  std::ofstream(dir_ / "fast.toml") << "[run]\nbackend = \"slurm\"\njobs = 3\npartition = \"short\"\n";
  const json b = call("GET", "/api/backends");
  EXPECT_EQ(b.at("backends"), json::array({"local", "slurm"}));
  EXPECT_EQ(b.at("default"), "slurm");
  EXPECT_EQ(b.at("jobs"), 3);
  const std::string id = manikin();
  call("POST", "/api/tests", {{"id", id}, {"name", "t"}, {"alpha", "80,100"}, {"grid", 6}});
  // ssh is a back end, but not this workspace's
  EXPECT_NE(refused("POST", "/api/jobs/aero-run", {{"test", "t"}, {"backend", "ssh"}}, 400).find("local, slurm"),
            std::string::npos);
  std::ofstream(dir_ / "fast.toml") << "[run]\nbackend = \"pbs\"\n";
  refused("GET", "/api/backends", nullptr, 400);
  EXPECT_TRUE(call("GET", "/api/jobs").empty());
}

TEST_F(GuiJobs, CancelStopsARunningAeroRunAndLeavesItResumable) {
  start(true);
  ::setenv("FAKE_SLEEP", "30", 1);  // each run would take 30 s
  const std::string id = manikin();
  call("POST", "/api/tests", {{"id", id}, {"name", "slow"}, {"alpha", "80,100"}, {"grid", 6}});
  const json job = call("POST", "/api/jobs/aero-run", {{"test", "slow"}});
  const std::string jid = job.at("id").get<std::string>();
  // a second run of the same test while this one runs: 409
  EXPECT_NE(refused("POST", "/api/jobs/aero-run", {{"test", "slow"}}, 409).find(jid), std::string::npos);
  refused("DELETE", "/api/tests/slow", nullptr, 409);
  // wait until a run is running (the progress names it), then cancel
  const auto t0 = Clock::now();
  const auto first = events(jid, [](const Event& e) {
    return e.data.at("message").get<std::string>().find("a+080.0_b+000.0") != std::string::npos;
  });
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(first.back().name, "progress");
  bool seen_running = false;
  for (const auto& r : fast::aero::load_test(dir_ / "fast.db", "slow").runs)
    seen_running |= r.status == fast::aero::RunStatus::running;
  EXPECT_TRUE(seen_running);
  const auto t_cancel = Clock::now();
  EXPECT_TRUE(call("POST", "/api/jobs/" + jid + "/cancel", json::object()).at("cancel_requested").get<bool>());
  const auto rest = events(jid);
  const double stop_s = seconds_since(t_cancel);
  ASSERT_FALSE(rest.empty());
  EXPECT_EQ(rest.back().name, "end");
  EXPECT_EQ(rest.back().data.at("state"), "cancelled");
  EXPECT_LT(stop_s, 10.0);  // the 30 s runs were stopped, not waited for
  EXPECT_LT(seconds_since(t0), 25.0);
  // interrupted runs are pending again (resumable), none failed, none done
  for (const auto& r : fast::aero::load_test(dir_ / "fast.db", "slow").runs)
    EXPECT_EQ(r.status, fast::aero::RunStatus::pending);
  EXPECT_EQ(call("GET", "/api/jobs/" + jid).at("state"), "cancelled");
  // cancelling a finished job changes nothing
  EXPECT_EQ(call("POST", "/api/jobs/" + jid + "/cancel", json::object()).at("state"), "cancelled");
  // and it runs to the end afterwards
  ::unsetenv("FAKE_SLEEP");
  const auto done = events(call("POST", "/api/jobs/aero-run", {{"test", "slow"}}).at("id").get<std::string>());
  EXPECT_EQ(done.back().data.at("state"), "done");
  EXPECT_EQ(done.back().data.at("result").at("succeeded"), 2);
}

TEST_F(GuiJobs, UnionExportJobReportsItsStepsAndCanBeCancelled) {
#if defined(__SANITIZE_ADDRESS__)
  // a manikin's whole CGAL union takes minutes under AddressSanitizer (exact arithmetic; over the
  // test's 300 s): the Release suite runs this test, the sanitizer suite the registry tests
  GTEST_SKIP() << "the union export job under AddressSanitizer (minutes); run in the Release suite";
#endif
  start(false, 2);
  const std::string id = manikin();
  const json state = call("GET", "/api/manikins/" + id);
  const auto model = fast::manikin::ManikinModel::build(fast::manikin::spec_from_json(state.at("spec"), "test"));
  const std::size_t steps = fast::manikin::surface_shells(model).size() - 1;  // the library's count
  refused("POST", "/api/jobs/export", {{"id", id}, {"format", "ply"}}, 400);
  refused("POST", "/api/jobs/export", {{"id", id}, {"surface", "hull"}}, 400);
  refused("POST", "/api/jobs/export", {{"id", "m99"}}, 404);

  // the limit on jobs: two run, a third is refused; cancelled within a union step or two
  const json a = call("POST", "/api/jobs/export", {{"id", id}, {"surface", "union"}});
  const json b = call("POST", "/api/jobs/export", {{"id", id}, {"surface", "union"}});
  EXPECT_NE(refused("POST", "/api/jobs/export", {{"id", id}}, 429).find("limit"), std::string::npos);
  const auto t_cancel = Clock::now();
  call("POST", "/api/jobs/" + b.at("id").get<std::string>() + "/cancel", json::object());
  const auto eb = events(b.at("id").get<std::string>());
  EXPECT_EQ(eb.back().data.at("state"), "cancelled");
  EXPECT_LT(seconds_since(t_cancel), 10.0);
  EXPECT_NE(refused("GET", "/api/jobs/" + b.at("id").get<std::string>() + "/file", nullptr, 409).find("cancelled"),
            std::string::npos);

  // the other one to its end: one progress event per union step, monotone, then the file
  const auto ea = events(a.at("id").get<std::string>());
  expect_monotone(ea);
  ASSERT_EQ(ea.back().name, "end");
  EXPECT_EQ(ea.back().data.at("state"), "done") << ea.back().data.dump();
  std::size_t last_step = 0;
  for (const auto& e : ea) {
    std::size_t k = 0, n = 0;
    if (std::sscanf(e.data.at("message").get<std::string>().c_str(), "union step %zu of %zu", &k, &n) == 2) {
      EXPECT_EQ(n, steps);
      EXPECT_GT(k, last_step);
      last_step = k;
    }
  }
  EXPECT_EQ(last_step, steps);
  const auto file = client_->Get("/api/jobs/" + a.at("id").get<std::string>() + "/file?token=" + server_->token());
  ASSERT_TRUE(file);
  EXPECT_EQ(file->status, 200);
  EXPECT_EQ(ea.back().data.at("result").at("bytes").get<std::size_t>(), file->body.size());
  std::ofstream(dir_ / "union.stl", std::ios::binary) << file->body;
  const auto mesh = fast::mesh::read_stl<fast::frame::Manikin>(dir_ / "union.stl");
  const auto report = fast::mesh::check_mesh(mesh.vertices, mesh.triangles);
  // closed and outward (slivers of float32 rounding may have near-zero area: not asked here)
  EXPECT_TRUE(report.watertight()) << report.text();
  EXPECT_EQ(report.inverted_shells, 0u);
  EXPECT_EQ(report.shells.size(), 1u);
  // the union encloses about the volume of the library's segment shells (less their overlaps, plus the
  // joint fillers)
  const double shells_m3 = fast::manikin::report_json(model).at("mesh").at("volume_m3").get<double>();
  EXPECT_GT(report.signed_volume, 0.75 * shells_m3);
  EXPECT_LT(report.signed_volume, 1.25 * shells_m3);
}

}  // namespace

namespace {

// The registry alone: limits, keys, errors and forgetting, with works that wait for a flag.
TEST(GuiJobRegistry, LimitsKeysFailuresAndForgetting) {
  using fast::gui::JobContext;
  using fast::gui::JobRegistry;
  using fast::gui::JobResult;
  std::atomic<bool> release{false};
  auto waiting = [&](JobContext& job) {
    while (!release && !job.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    job.progress(0.5, "line one\nline two");
    return JobResult{.json = {{"ok", true}}};
  };
  JobRegistry reg(2, 3);
  const json a = reg.start("test", "k", "first", waiting);
  auto status_of = [](const auto& fn) {
    try {
      fn();
    } catch (const fast::gui::ApiError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      return e.status();
    }
    return 200;
  };
  EXPECT_EQ(status_of([&] { reg.start("test", "k", "same key", waiting); }), 409);
  const json b = reg.start("test", "", "second", waiting);
  EXPECT_EQ(status_of([&] { reg.start("test", "", "third", waiting); }), 429);
  EXPECT_TRUE(reg.busy("k"));
  EXPECT_EQ(status_of([&] { reg.get("j99"); }), 404);
  EXPECT_EQ(status_of([&] { reg.cancel("j99"); }), 404);
  EXPECT_EQ(status_of([&] { reg.file(a.at("id")); }), 409);
  release = true;
  for (const json& j : {a, b}) {
    json now = reg.get(j.at("id"));
    for (int k = 0; k < 400 && now.at("state") == "running"; ++k) now = reg.wait(j.at("id"), now.at("version"), 1);
    EXPECT_EQ(now.at("state"), "done");
    EXPECT_EQ(now.at("result").at("ok"), true);
    EXPECT_DOUBLE_EQ(now.at("fraction").get<double>(), 1.0);
  }
  EXPECT_FALSE(reg.busy("k"));
  EXPECT_EQ(status_of([&] { reg.file(a.at("id")); }), 404);  // done, but no file
  // a work that throws ends failed with its message on one line
  const json f =
      reg.start("test", "", "failing", [](JobContext&) -> JobResult { throw std::runtime_error("broken\nbadly"); });
  json ff = reg.get(f.at("id"));
  for (int k = 0; k < 400 && ff.at("state") == "running"; ++k) ff = reg.wait(f.at("id"), ff.at("version"), 1);
  EXPECT_EQ(ff.at("state"), "failed");
  EXPECT_EQ(ff.at("error"), "broken badly");
  // at most 3 finished jobs are kept: the oldest are forgotten when a new one starts
  const json g = reg.start("test", "", "fourth", waiting);  // a, b, f finished: none forgotten yet
  json gg = reg.get(g.at("id"));
  for (int k = 0; k < 400 && gg.at("state") == "running"; ++k) gg = reg.wait(g.at("id"), gg.at("version"), 1);
  EXPECT_EQ(status_of([&] { reg.get(a.at("id")); }), 200);
  reg.start("test", "", "fifth", waiting);  // four finished: the oldest, a, goes
  EXPECT_EQ(status_of([&] { reg.get(a.at("id")); }), 404);
  EXPECT_EQ(status_of([&] { reg.get(b.at("id")); }), 200);
  EXPECT_EQ(reg.list().size(), 4u);
  reg.shutdown();
  EXPECT_EQ(status_of([&] { reg.start("test", "", "after", waiting); }), 503);
}

}  // namespace

namespace {

// The flow views of a run of the real fast-flow (built beside this test; skipped otherwise): a tiny
// test at α = 90° (6 cells per body length, 2 body lengths of flow). The numbers are checked against
// physics, not against the server: the pressure in the fluid stays within what the free stream can
// give (below about 1.3 q: stagnation is q, plus the start-up transient of so short a run), the
// body's cells lie in the slice near the cg, and the side of the body facing the flow carries a
// higher mean pressure than the side facing downstream.
TEST_F(GuiJobs, FlowSliceAndSurfacePressureOfARealRun) {
  char buf[4096] = {};
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  const fs::path solver =
      fs::path(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0)).parent_path() / "fast-flow";
  if (!fs::exists(solver)) GTEST_SKIP() << "fast-flow not built beside this test (" << solver << ")";
  dir_ = aero_test::scratch("gui-real");
  fast::gui::ServerOptions o;
  o.port = 0;
  o.db_file = dir_ / "fast.db";
  o.solver = solver;
  server_ = std::make_unique<fast::gui::Server>(o);
  port_ = server_->bind();
  thread_ = std::thread([this] { server_->run(); });
  ASSERT_TRUE(server_->wait_until_running(10));
  client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
  client_->set_read_timeout(120, 0);
  auth_ = {{"X-Fast-Token", server_->token()}};
  const std::string id = manikin();
  call("POST", "/api/tests",
       {{"id", id}, {"name", "real"}, {"alpha", "90"}, {"speed_m_s", 40}, {"grid", 6}, {"flow_lengths", 2}});
  const auto ev = events(call("POST", "/api/jobs/aero-run", {{"test", "real"}}).at("id").get<std::string>());
  ASSERT_EQ(ev.back().data.at("state"), "done") << ev.back().data.dump();
  const auto t = fast::aero::load_test(dir_ / "fast.db", "real");
  ASSERT_EQ(t.runs.size(), 1u);
  const std::string label = t.runs[0].label;
  const double q = 0.5 * t.record.density_kg_m3 * 40 * 40;

  const json s = call("GET", "/api/tests/real/runs/" + label + "/slice");
  const int nx = s.at("nx"), nz = s.at("nz");
  ASSERT_EQ(s.at("pressure_pa").size(), static_cast<std::size_t>(nz));
  ASSERT_EQ(s.at("pressure_pa")[0].size(), static_cast<std::size_t>(nx));
  ASSERT_EQ(s.at("x_m").size(), static_cast<std::size_t>(nx));
  for (int i = 1; i < nx; ++i) EXPECT_GT(s.at("x_m")[i].get<double>(), s.at("x_m")[i - 1].get<double>());
  int solid = 0;
  for (const auto& row : s.at("solid"))
    for (const auto& c : row) solid += c.get<int>();
  EXPECT_GT(solid, 0);
  EXPECT_LT(s.at("max").get<double>(), 1.3 * q);
  EXPECT_GT(s.at("max").get<double>(), 0.3 * q);  // a stagnation region ahead of the body
  EXPECT_LT(s.at("min").get<double>(), 0.0);      // suction beside and behind it

  const json p = call("GET", "/api/tests/real/runs/" + label + "/surface");
  const std::size_t nt = p.at("triangles");
  ASSERT_EQ(p.at("indices").size(), 3 * nt);
  ASSERT_EQ(p.at("pressure_pa").size(), nt);
  EXPECT_LT(p.at("unsampled").get<std::size_t>(), nt / 10);
  const auto& pos = p.at("positions_m");
  const auto& idx = p.at("indices");
  double up = 0, down = 0;
  int n_up = 0, n_down = 0;
  for (std::size_t k = 0; k < nt; ++k) {
    if (p.at("pressure_pa")[k].is_null()) continue;
    Eigen::Vector3d v[3];
    for (int c = 0; c < 3; ++c) {
      const std::size_t i = idx[3 * k + static_cast<std::size_t>(c)].get<std::size_t>();
      v[c] = {pos[3 * i].get<double>(), pos[3 * i + 1].get<double>(), pos[3 * i + 2].get<double>()};
    }
    const double p_k = p.at("pressure_pa")[k].get<double>();
    if ((v[1] - v[0]).cross(v[2] - v[0]).x() < 0) {
      up += p_k;
      ++n_up;
    } else {
      down += p_k;
      ++n_down;
    }
  }
  ASSERT_GT(n_up, 0);
  ASSERT_GT(n_down, 0);
  EXPECT_GT(up / n_up, down / n_down + 0.1 * q);
  refused("GET", "/api/tests/real/runs/none/surface", nullptr, 404);

  // the same run again on 2 MPI ranks, whose fields are .pvtr pieces: the views read from the
  // pieces put together are those of the one-rank field (to the Float32 of the files)
  const auto mpirun = fast::aero::find_program("mpirun");
  if (!mpirun) GTEST_SKIP() << "no mpirun: the views of a run on several ranks are not checked";
  const fs::path run = fs::path(t.record.folder) / t.runs[0].case_dir;
  const std::string cmd = "cd '" + run.string() + "' && OMP_NUM_THREADS=1 '" + mpirun->string() +
                          "' --allow-run-as-root --oversubscribe -np 2 '" + solver.string() +
                          "' case.toml -q --no-progress -o output2 >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  fs::rename(run / "output", run / "output1");
  fs::rename(run / "output2", run / "output");
  int pvtr = 0;
  for (const auto& e : fs::directory_iterator(run / "output" / "fields")) pvtr += e.path().extension() == ".pvtr";
  ASSERT_GT(pvtr, 0);
  const json s2 = call("GET", "/api/tests/real/runs/" + label + "/slice");
  ASSERT_EQ(s2.at("nx"), s.at("nx"));
  ASSERT_EQ(s2.at("nz"), s.at("nz"));
  EXPECT_EQ(s2.at("solid"), s.at("solid"));
  EXPECT_EQ(s2.at("x_m"), s.at("x_m"));
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i)
      EXPECT_NEAR(s2.at("pressure_pa")[k][i].get<double>(), s.at("pressure_pa")[k][i].get<double>(), 1e-5 * q);
  const json p2 = call("GET", "/api/tests/real/runs/" + label + "/surface");
  ASSERT_EQ(p2.at("pressure_pa").size(), nt);
  for (std::size_t k = 0; k < nt; ++k) {
    ASSERT_EQ(p2.at("pressure_pa")[k].is_null(), p.at("pressure_pa")[k].is_null()) << k;
    if (!p.at("pressure_pa")[k].is_null()) {
      EXPECT_NEAR(p2.at("pressure_pa")[k].get<double>(), p.at("pressure_pa")[k].get<double>(), 1e-5 * q);
    }
  }
}

}  // namespace
