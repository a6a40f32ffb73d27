// `fast gui`: serve the graphical interface (src/gui/server.hpp) on a local port and print its URL.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include "command.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/signals.hpp"
#include "gui/server.hpp"

namespace {

// The front-end folder: --static-dir, else $FAST_GUI_DIR, else the gui/ folder of the source tree.
std::string default_static_dir() {
  if (const char* env = std::getenv("FAST_GUI_DIR"); env && *env) return env;
#ifdef FAST_GUI_SOURCE_DIR
  return FAST_GUI_SOURCE_DIR;
#else
  return "gui";
#endif
}

void setup(CLI::App& root) {
  struct Opts {
    std::string host = "127.0.0.1", static_dir, solver;
    int port = 8765;
    std::size_t max_jobs = 2;
    bool open = false;
    std::size_t max_body = 1u << 20;
  };
  auto o = std::make_shared<Opts>();
  auto* c =
      root.add_subcommand("gui",
                          "Graphical interface in the browser: create, pose and equip manikins (prints the URL with "
                          "its session token; Ctrl-C stops it)");
  c->add_option("--port", o->port, "TCP port (0: any free port)")->check(CLI::Range(0, 65535))->capture_default_str();
  c->add_option("--host", o->host,
                "Address to bind (default loopback only; any other address lets other machines connect)")
      ->capture_default_str();
  c->add_flag("--open", o->open, "Open the URL in the default browser (xdg-open)");
  c->add_option("--static-dir", o->static_dir, "Folder of the front end (index.html; default: the installed gui/)");
  c->add_option("--max-request", o->max_body, "Largest request body, bytes")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30))
      ->capture_default_str();
  c->add_option("--solver", o->solver,
                "Flow solver of the Tests panel's runs (default: fast-flow beside fast, else from PATH)");
  c->add_option("--max-jobs", o->max_jobs, "Long jobs (union exports, aero runs) running at once")
      ->check(CLI::Range(std::size_t{1}, std::size_t{16}))
      ->capture_default_str();
  c->callback([o] {
    fast::gui::ServerOptions opt;
    opt.host = o->host;
    opt.port = o->port;
    opt.db_file = fast::cli::global_options().db;
    opt.static_dir = o->static_dir.empty() ? default_static_dir() : o->static_dir;
    opt.max_body_bytes = o->max_body;
    opt.solver = o->solver;
    opt.max_jobs = o->max_jobs;
    if (!std::filesystem::is_regular_file(opt.static_dir / "index.html"))
      throw fast::InputError(fast::ErrorContext{.key = "--static-dir",
                                                .value = opt.static_dir.string(),
                                                .expected = "the front-end folder (with index.html)"});
    if (!std::filesystem::is_directory(opt.static_dir / "node_modules" / "three"))
      fast::log::warn(
          "{}: node_modules/three is missing (run npm ci there, or scripts/setup.sh): the page will not draw",
          opt.static_dir.string());
    if (!fast::gui::is_loopback_host(opt.host))
      fast::log::warn("--host {}: the GUI is reachable from other machines (anyone with the token can use it)",
                      opt.host);
    fast::gui::Server server(opt);
    server.bind();
    std::printf("fast gui: %s\n", server.url().c_str());
    std::fflush(stdout);
    if (o->open) {
      const std::string cmd = "xdg-open '" + server.url() + "' >/dev/null 2>&1 &";
      if (std::system(cmd.c_str()) != 0) fast::log::warn("--open: could not start xdg-open; open the URL by hand");
    }
    // Ctrl-C (or SIGTERM): running aero runs are asked to stop (they stay resumable), then the
    // server stops; a second Ctrl-C ends the program at once.
    fast::install_stop_handlers();
    std::atomic<bool> served{false};
    std::thread watcher([&] {
      while (!served && !fast::stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      server.stop();
    });
    server.run();
    served = true;
    watcher.join();
  });
}

const bool registered = fast::cli::register_command({"gui", 90, &setup});

}  // namespace
