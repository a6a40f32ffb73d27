// The HTTP server of `fast gui`: token check, body limit, API routes, static files.

#include "gui/server.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <iterator>
#include <mutex>
#include <thread>

#include "core/error.hpp"
#include "gui/aero_api.hpp"
#include "gui/api.hpp"
#include "gui/jobs.hpp"

// after Eigen (api.hpp): httplib pulls in <resolv.h>, whose _res macro breaks Eigen's headers
#include <httplib.h>

namespace fast::gui {

using nlohmann::json;

std::string random_token() {
  std::ifstream in("/dev/urandom", std::ios::binary);
  unsigned char bytes[16] = {};
  if (!in.read(reinterpret_cast<char*>(bytes), sizeof bytes))
    throw RuntimeError("cannot read /dev/urandom for the session token");
  std::string t;
  for (const unsigned char b : bytes) t += fmt::format("{:02x}", b);
  return t;
}

bool is_loopback_host(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

namespace {

// One line: newlines of a library message become spaces.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(json{{"error", one_line(message)}}.dump(), "application/json");
}

// Constant-time comparison of the token (no early exit on the first difference).
bool same_token(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

std::string mime_type(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json" || e == ".map") return "application/json";
  if (e == ".png") return "image/png";
  if (e == ".svg") return "image/svg+xml";
  if (e == ".wasm") return "application/wasm";
  return "application/octet-stream";
}

// Debian's cpp-httplib compresses with brotli at its default quality (11) whenever a client accepts
// it: seconds per megabyte (three.module.js, 660 kB: 2.7 s against 0.03 s with gzip on a loaded
// 2-core machine), which made page loads and the report slow. Drop "br" from Accept-Encoding so that
// gzip (or nothing) is used; httplib looks for the substring "br".
void without_brotli(httplib::Request& req) {
  const auto it = req.headers.find("Accept-Encoding");
  if (it == req.headers.end() || it->second.find("br") == std::string::npos) return;
  std::string kept;
  std::size_t from = 0;
  while (from <= it->second.size()) {
    const std::size_t comma = std::min(it->second.find(',', from), it->second.size());
    std::string item = it->second.substr(from, comma - from);
    item.erase(0, item.find_first_not_of(" \t"));
    if (!item.empty() && item.find("br") == std::string::npos) kept += (kept.empty() ? "" : ", ") + item;
    from = comma + 1;
  }
  it->second = kept;
}

json parse_body(const httplib::Request& req) {
  if (req.body.empty()) return json::object();
  try {
    return json::parse(req.body);
  } catch (const json::exception& e) {
    throw ApiError(400, fmt::format("the request body is not JSON ({})", e.what()));
  }
}

}  // namespace

// The flow solver: the option, else fast-flow beside this program, else fast-flow from PATH.
std::filesystem::path solver_path(const std::filesystem::path& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && std::filesystem::exists(self.parent_path() / "fast-flow")) return self.parent_path() / "fast-flow";
  return "fast-flow";
}

struct Server::Impl {
  httplib::Server http;
  Api api;
  std::mutex mutex;  // one API call at a time (Api is not thread-safe)
  JobRegistry jobs;
  std::atomic<std::size_t> streams{0};
  Impl(const std::filesystem::path& db, std::size_t max_jobs) : api(db), jobs(max_jobs) {}

  // Run `work` under the lock and answer its JSON, or the error it throws.
  template <class Work>
  void answer(httplib::Response& res, Work&& work) {
    try {
      std::lock_guard<std::mutex> lock(mutex);
      work(res);
    } catch (const ApiError& e) {
      send_error(res, e.status(), e.what());
    } catch (const InputError& e) {
      send_error(res, 400, e.what());
    } catch (const std::bad_alloc&) {
      send_error(res, 500, "out of memory");
    } catch (const std::exception& e) {
      send_error(res, 500, e.what());
    }
    res.set_header("Cache-Control", "no-store");
  }
};

Server::Server(ServerOptions options) : options_(std::move(options)) {
  if (options_.token.empty()) options_.token = random_token();
  impl_ = std::make_unique<Impl>(options_.db_file, options_.max_jobs);
  auto& http = impl_->http;
  Impl* impl = impl_.get();
  const std::string token = options_.token;

  http.set_payload_max_length(options_.max_body_bytes);
  http.set_default_headers({{"X-Content-Type-Options", "nosniff"}, {"Referrer-Policy", "no-referrer"}});
  // The token guards the API before anything else is read.
  http.set_pre_routing_handler([token](const httplib::Request& req, httplib::Response& res) {
    without_brotli(const_cast<httplib::Request&>(req));  // the request is httplib's own, not shared
    if (req.path.rfind("/api/", 0) != 0) return httplib::Server::HandlerResponse::Unhandled;
    const std::string given =
        req.has_header("X-Fast-Token") ? req.get_header_value("X-Fast-Token") : req.get_param_value("token");
    if (same_token(given, token)) return httplib::Server::HandlerResponse::Unhandled;
    send_error(res, 401, "missing or wrong session token (open the URL that `fast gui` printed)");
    return httplib::Server::HandlerResponse::Handled;
  });
  // Statuses set by httplib itself (413, 400 on a malformed request) get a JSON message too.
  http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    send_error(res, res.status, res.status == 413 ? "request too large" : "request refused");
  });

  auto json_route = [impl](auto fn) {
    return [impl, fn](const httplib::Request& req, httplib::Response& res) {
      impl->answer(res, [&](httplib::Response& r) { r.set_content(fn(req).dump(), "application/json"); });
    };
  };
  auto id_of = [](const httplib::Request& req) { return std::string(req.matches[1]); };

  http.Get("/api/info", json_route([impl](const httplib::Request&) { return impl->api.info(); }));
  http.Post("/api/manikins",
            json_route([impl](const httplib::Request& req) { return impl->api.create(parse_body(req)); }));
  http.Get(R"(/api/manikins/([^/]+))",
           json_route([impl, id_of](const httplib::Request& req) { return impl->api.get(id_of(req)); }));
  http.Delete(R"(/api/manikins/([^/]+))", json_route([impl, id_of](const httplib::Request& req) {
                impl->api.close(id_of(req));
                return json{{"closed", id_of(req)}};
              }));
  http.Put(R"(/api/manikins/([^/]+)/body)", json_route([impl, id_of](const httplib::Request& req) {
             return impl->api.set_body(id_of(req), parse_body(req));
           }));
  http.Put(R"(/api/manikins/([^/]+)/pose)", json_route([impl, id_of](const httplib::Request& req) {
             return impl->api.set_pose(id_of(req), parse_body(req));
           }));
  http.Post(R"(/api/manikins/([^/]+)/reach)", json_route([impl, id_of](const httplib::Request& req) {
              return impl->api.reach(id_of(req), parse_body(req));
            }));
  http.Post(R"(/api/manikins/([^/]+)/equipment)", json_route([impl, id_of](const httplib::Request& req) {
              return impl->api.add_equipment(id_of(req), parse_body(req));
            }));
  http.Delete(R"(/api/manikins/([^/]+)/equipment/([^/]+))", json_route([impl, id_of](const httplib::Request& req) {
                return impl->api.remove_equipment(id_of(req), std::string(req.matches[2]));
              }));
  http.Post(R"(/api/manikins/([^/]+)/undo)",
            json_route([impl, id_of](const httplib::Request& req) { return impl->api.undo(id_of(req)); }));
  http.Post(R"(/api/manikins/([^/]+)/redo)",
            json_route([impl, id_of](const httplib::Request& req) { return impl->api.redo(id_of(req)); }));
  http.Post(R"(/api/manikins/([^/]+)/equipment/upload)", json_route([impl, id_of](const httplib::Request& req) {
              std::map<std::string, std::string> params;
              for (const auto& [k, v] : req.params) params[k] = v;
              return impl->api.upload_equipment(id_of(req), params, req.body);
            }));
  http.Put(R"(/api/manikins/([^/]+)/equipment/([^/]+))", json_route([impl, id_of](const httplib::Request& req) {
             return impl->api.place_equipment(id_of(req), std::string(req.matches[2]), parse_body(req));
           }));
  http.Get(R"(/api/manikins/([^/]+)/mass)",
           json_route([impl, id_of](const httplib::Request& req) { return impl->api.mass(id_of(req)); }));
  http.Get(R"(/api/manikins/([^/]+)/mesh)", [impl, id_of](const httplib::Request& req, httplib::Response& res) {
    impl->answer(res, [&](httplib::Response& r) {
      const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
      if (format != "json" && format != "bin") throw ApiError(400, "format: expected json or bin");
      const MeshArrays a = impl->api.mesh(id_of(req));
      if (format == "bin")
        r.set_content(mesh_binary(a), "application/octet-stream");
      else
        r.set_content(mesh_json(a).dump(), "application/json");
    });
  });
  http.Get(R"(/api/manikins/([^/]+)/export)", [impl, id_of](const httplib::Request& req, httplib::Response& res) {
    impl->answer(res, [&](httplib::Response& r) {
      auto param = [&](const char* key, const char* fallback) {
        return req.has_param(key) ? req.get_param_value(key) : std::string(fallback);
      };
      const Api::Export e = impl->api.export_file(id_of(req), param("format", "stl"), param("frame", "manikin"),
                                                  param("surface", "union"));
      r.set_header("Content-Disposition", fmt::format("attachment; filename=\"{}\"", e.filename));
      r.set_content(e.bytes, e.mime);
    });
  });
  http.Get("/api/db", json_route([impl](const httplib::Request&) { return impl->api.db_list(); }));
  http.Post("/api/db/save",
            json_route([impl](const httplib::Request& req) { return impl->api.db_save(parse_body(req)); }));
  http.Post("/api/db/load",
            json_route([impl](const httplib::Request& req) { return impl->api.db_load(parse_body(req)); }));
  http.Post("/api/db/rename",
            json_route([impl](const httplib::Request& req) { return impl->api.db_rename(parse_body(req)); }));
  http.Delete(R"(/api/db/([^/]+))",
              json_route([impl, id_of](const httplib::Request& req) { return impl->api.db_delete(id_of(req)); }));

  // Long work: jobs with progress events and cancel (jobs.hpp).
  const std::filesystem::path solver = solver_path(options_.solver);
  const std::size_t max_streams = options_.max_streams;
  http.Post("/api/jobs/export", json_route([impl](const httplib::Request& req) {
              const json body = parse_body(req);
              if (!body.is_object()) throw ApiError(400, "the request body: expected a JSON object");
              auto text = [&](const char* key, const char* fallback) {
                if (!body.contains(key)) return std::string(fallback);
                if (!body.at(key).is_string()) throw ApiError(400, fmt::format("{}: expected a string", key));
                return body.at(key).get<std::string>();
              };
              const std::string id = text("id", ""), format = text("format", "stl"), frame = text("frame", "manikin"),
                                surface = text("surface", "union");
              if (id.empty()) throw ApiError(400, "id: missing (the working manikin)");
              Api::check_export(format, frame, surface);
              auto model = impl->api.model(id);
              const std::string name = impl->api.saved_name(id);
              return impl->jobs.start(
                  "export", "", fmt::format("{} export of {}", surface, id),
                  [model, name, format, frame, surface](JobContext& job) {
                    job.progress(0, surface == "union" ? "uniting the shells" : "writing the shells");
                    const Api::Export e = Api::export_model(
                        *model, name, format, frame, surface, [&job](std::size_t done, std::size_t total) {
                          job.progress(
                              0.95 * static_cast<double>(done) / static_cast<double>(std::max<std::size_t>(total, 1)),
                              fmt::format("union step {} of {}", done, total));
                          return !job.cancelled();
                        });
                    JobResult r;
                    r.json = {{"filename", e.filename}, {"bytes", e.bytes.size()}, {"mime", e.mime}};
                    r.bytes = e.bytes;
                    r.mime = e.mime;
                    r.filename = e.filename;
                    return r;
                  });
            }));
  http.Post("/api/jobs/aero-run", json_route([impl, solver](const httplib::Request& req) {
              const json body = parse_body(req);
              if (!body.is_object() || !body.contains("test") || !body.at("test").is_string())
                throw ApiError(400, "test: missing (the name of an aero test)");
              const std::string name = body.at("test").get<std::string>();
              json rest = body;
              rest.erase("test");
              const aero_api::RunRequest r = aero_api::parse_run(impl->api.db_file(), name, rest, solver);
              const std::filesystem::path db = impl->api.db_file();
              return impl->jobs.start("aero-run", "test:" + name, "run of test " + name,
                                      [db, r](JobContext& job) { return aero_api::run(db, r, job); });
            }));
  http.Get("/api/jobs", json_route([impl](const httplib::Request&) { return impl->jobs.list(); }));
  http.Get(R"(/api/jobs/([^/]+))",
           json_route([impl, id_of](const httplib::Request& req) { return impl->jobs.get(id_of(req)); }));
  http.Post(R"(/api/jobs/([^/]+)/cancel)",
            json_route([impl, id_of](const httplib::Request& req) { return impl->jobs.cancel(id_of(req)); }));
  http.Get(R"(/api/jobs/([^/]+)/file)", [impl, id_of](const httplib::Request& req, httplib::Response& res) {
    impl->answer(res, [&](httplib::Response& r) {
      const JobResult f = impl->jobs.file(id_of(req));
      r.set_header("Content-Disposition", fmt::format("attachment; filename=\"{}\"", f.filename));
      r.set_content(f.bytes, f.mime);
    });
  });
  // Server-sent events: "progress" on every change (data: the job's JSON), one "end" with the final state.
  http.Get(R"(/api/jobs/([^/]+)/events)",
           [impl, id_of, max_streams](const httplib::Request& req, httplib::Response& res) {
             const std::string id = id_of(req);
             try {
               impl->jobs.get(id);
             } catch (const ApiError& e) {
               return send_error(res, e.status(), e.what());
             }
             if (impl->streams.fetch_add(1) >= max_streams) {
               impl->streams.fetch_sub(1);
               return send_error(res, 429, fmt::format("{} event streams are open (the limit)", max_streams));
             }
             res.set_header("Cache-Control", "no-store");
             auto last = std::make_shared<std::uint64_t>(0);
             res.set_chunked_content_provider(
                 "text/event-stream",
                 [impl, id, last](std::size_t, httplib::DataSink& sink) {
                   json j;
                   try {
                     j = impl->jobs.wait(id, *last, 10);
                   } catch (const std::exception&) {
                     sink.done();  // forgotten meanwhile
                     return true;
                   }
                   const auto version = j.at("version").get<std::uint64_t>();
                   const bool end = j.at("state") != "running";
                   if (version == *last && !end) {
                     if (impl->jobs.stopping()) {
                       sink.done();
                       return true;
                     }
                     const std::string ping = ": waiting\n\n";
                     return sink.write(ping.data(), ping.size());
                   }
                   *last = version;
                   const std::string event =
                       fmt::format("event: {}\nid: {}\ndata: {}\n\n", end ? "end" : "progress", version, j.dump());
                   if (!sink.write(event.data(), event.size())) return false;
                   if (end) sink.done();
                   return true;
                 },
                 [impl](bool) { impl->streams.fetch_sub(1); });
           });

  // Aero tests (the Tests panel, aero_api.hpp).
  http.Get("/api/backends",
           json_route([impl](const httplib::Request&) { return aero_api::backends(impl->api.db_file()); }));
  http.Get("/api/tests",
           json_route([impl](const httplib::Request&) { return aero_api::list_tests(impl->api.db_file()); }));
  http.Post("/api/tests", json_route([impl](const httplib::Request& req) {
              const json body = parse_body(req);
              if (!body.is_object() || !body.contains("id") || !body.at("id").is_string())
                throw ApiError(400, "id: missing (the working manikin to test)");
              const std::string id = body.at("id").get<std::string>();
              json rest = body;
              rest.erase("id");
              return aero_api::create_test(impl->api.db_file(), rest, *impl->api.model(id), impl->api.label(id));
            }));
  http.Get(R"(/api/tests/([^/]+))", json_route([impl, id_of](const httplib::Request& req) {
             return aero_api::test(impl->api.db_file(), id_of(req));
           }));
  http.Delete(R"(/api/tests/([^/]+))", json_route([impl, id_of](const httplib::Request& req) {
                if (impl->jobs.busy("test:" + id_of(req)))
                  throw ApiError(409, fmt::format("test {} is running; cancel its job first", id_of(req)));
                return aero_api::delete_test(impl->api.db_file(), id_of(req));
              }));
  http.Post(R"(/api/tests/([^/]+)/analysis)", json_route([impl, id_of](const httplib::Request& req) {
              return aero_api::analysis(impl->api.db_file(), id_of(req), parse_body(req));
            }));
  http.Get(R"(/api/tests/([^/]+)/runs/([^/]+)/slice)", json_route([impl, id_of](const httplib::Request& req) {
             return aero_api::flow_slice(impl->api.db_file(), id_of(req), std::string(req.matches[2]));
           }));
  http.Get(R"(/api/tests/([^/]+)/runs/([^/]+)/surface)", json_route([impl, id_of](const httplib::Request& req) {
             return aero_api::surface_pressure(impl->api.db_file(), id_of(req), std::string(req.matches[2]));
           }));
  http.Get(R"(/api/tests/([^/]+)/report/([^/]+))", [impl, id_of](const httplib::Request& req, httplib::Response& res) {
    impl->answer(res, [&](httplib::Response& r) {
      const auto [bytes, mime] = aero_api::report_file(impl->api.db_file(), id_of(req), std::string(req.matches[2]));
      // the report is the project's own HTML; no script may run from it on the API's origin
      r.set_header("Content-Security-Policy", "default-src 'none'; style-src 'unsafe-inline'; img-src data:");
      r.set_content(bytes, mime);
    });
  });

  // Static files: GET only, inside static_dir only.
  std::filesystem::path root;
  if (!options_.static_dir.empty()) root = std::filesystem::weakly_canonical(options_.static_dir);
  http.Get(".*", [root](const httplib::Request& req, httplib::Response& res) {
    if (req.path.rfind("/api/", 0) == 0) return send_error(res, 404, "no API route " + req.path);
    const std::string& p = req.path;
    const bool unsafe = root.empty() || p.empty() || p[0] != '/' || p.find("..") != std::string::npos ||
                        p.find('\\') != std::string::npos || p.find('\0') != std::string::npos;
    if (unsafe) return send_error(res, 404, "not found");
    std::error_code ec;
    const std::filesystem::path file =
        std::filesystem::weakly_canonical(root / (p == "/" ? std::string("index.html") : p.substr(1)), ec);
    const auto rel = file.lexically_relative(root);
    const bool inside = !ec && !rel.empty() && rel.native().rfind("..", 0) != 0;
    if (!inside || !std::filesystem::is_regular_file(file, ec)) return send_error(res, 404, "not found");
    std::ifstream in(file, std::ios::binary);
    res.set_content(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()), mime_type(file));
    res.set_header("Cache-Control", "no-cache");
  });
}

Server::~Server() {
  stop();
}

int Server::bind() {
  auto& http = impl_->http;
  if (options_.port == 0) {
    port_ = http.bind_to_any_port(options_.host);
  } else {
    port_ = http.bind_to_port(options_.host, options_.port) ? options_.port : -1;
  }
  if (port_ <= 0) throw RuntimeError(fmt::format("cannot listen on {}:{} (in use?)", options_.host, options_.port));
  return port_;
}

void Server::run() {
  impl_->http.listen_after_bind();
}

void Server::stop() {
  if (!impl_) return;
  impl_->jobs.shutdown();  // running jobs are cancelled (aero runs stay resumable); event streams end
  impl_->http.stop();
}

bool Server::wait_until_running(double timeout_s) const {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!impl_->http.is_running()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::string Server::url() const {
  const std::string host = options_.host.find(':') != std::string::npos ? "[" + options_.host + "]" : options_.host;
  return fmt::format("http://{}:{}/?token={}", host, port_, options_.token);
}

}  // namespace fast::gui
