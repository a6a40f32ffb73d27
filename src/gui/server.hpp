#pragma once
// The HTTP server of `fast gui` (cpp-httplib): the JSON API of api.hpp under /api/, and the
// front end's static files (index.html, ES modules, three.js from node_modules) from one folder.
//
// Security: binds to the given host (127.0.0.1 unless the user asks otherwise); every /api/ request
// must carry the session token (header X-Fast-Token, or ?token= for downloads) or gets 401; request
// bodies above max_body_bytes get 413; static paths are resolved inside the folder only (a path with
// "..", a backslash or a NUL, or one that leaves the folder through a link, is 404), GET only.
//
// API errors: a JSON body {"error": "<one line>"} with the status (400 bad input, 401 no token,
// 404 unknown manikin/name/route, 409 name exists or busy, 413 too large, 429 too many jobs or
// streams, 500 failure).
//
// Long work (the union export, an aero test run) runs as a job (jobs.hpp): POST /api/jobs/export or
// /api/jobs/aero-run starts it, GET /api/jobs/{id}/events streams its progress as server-sent events
// (text/event-stream: "progress" events, then one "end" event with the final state), POST
// /api/jobs/{id}/cancel stops it, GET /api/jobs/{id} is its state and /api/jobs/{id}/file an export's file.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

namespace fast::gui {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8765;                            // 0: any free port
  std::filesystem::path db_file = "fast.db";  // the workspace database
  std::filesystem::path static_dir;           // the front end (index.html); empty: API only
  std::string token;                          // empty: a random one from /dev/urandom
  std::size_t max_body_bytes = 1u << 20;      // largest request body, bytes
  std::filesystem::path solver;  // the flow solver of aero runs; empty: fast-flow beside this program, else PATH
  std::size_t max_jobs = 2;      // long jobs (exports, aero runs) running at once
  std::size_t max_streams = 4;   // event streams open at once (each holds a server thread)
};

// 32 hex digits from /dev/urandom (RuntimeError when it cannot be read).
std::string random_token();

// True for hosts that only this machine can reach (127.0.0.0/8, ::1, localhost).
bool is_loopback_host(const std::string& host);

class Server {
 public:
  explicit Server(ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Bind the socket (RuntimeError when the port is taken); returns the port bound.
  int bind();
  // Serve until stop() (blocks; call bind() first).
  void run();
  void stop();
  // Wait until run() accepts connections (true), or false after timeout_s.
  bool wait_until_running(double timeout_s) const;

  int port() const { return port_; }
  const std::string& token() const { return options_.token; }
  // http://host:port/?token=...
  std::string url() const;

 private:
  struct Impl;
  ServerOptions options_;
  int port_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fast::gui
