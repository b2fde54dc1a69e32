// tthex view -- the HTTP side over cpp-httplib: the token check, the page's
// files, the API routes onto Session, and a clean stop on SIGINT/SIGTERM.
// No mesh logic here.
#include "view/view.h"

#include "core/error.h"
#include "core/file_io.h"
#include "hexmesh/dice.h"
#include "hexmesh/io/mesh_io.h"
#include "view/session.h"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <pthread.h>
#include <spawn.h>
#include <sys/random.h>
#include <sys/wait.h>
#include <unistd.h>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

extern char** environ;

namespace tthex::view {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kCookie = "tthex_token";

std::string random_token() {
  unsigned char b[32];  // 256 bits
  std::size_t got = 0;
  while (got < sizeof b) {
    const ssize_t n = getrandom(b + got, sizeof b - got, 0);
    if (n <= 0) throw Error("tthex view: no random bytes for the token");
    got += static_cast<std::size_t>(n);
  }
  static const char* hex = "0123456789abcdef";
  std::string t;
  for (unsigned char c : b) t += {hex[c >> 4], hex[c & 15]};
  return t;
}

// Same time whatever the first differing byte.
bool same(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

std::string cookie_value(const std::string& header, const std::string& name) {
  std::size_t i = 0;
  while (i < header.size()) {
    std::size_t j = header.find(';', i);
    if (j == std::string::npos) j = header.size();
    std::string kv = header.substr(i, j - i);
    kv.erase(0, kv.find_first_not_of(' '));
    if (kv.rfind(name + "=", 0) == 0) return kv.substr(name.size() + 1);
    i = j + 1;
  }
  return {};
}

bool authorized(const httplib::Request& req, const std::string& token) {
  if (req.has_param("token") && same(req.get_param_value("token"), token))
    return true;
  const std::string auth = req.get_header_value("Authorization");
  if (auth.rfind("Bearer ", 0) == 0 && same(auth.substr(7), token)) return true;
  return same(cookie_value(req.get_header_value("Cookie"), kCookie), token);
}

// The page's files, read once at start.
struct Assets {
  fs::path dir;
  std::map<std::string, std::pair<std::string, std::string>>
      files;  // name -> type, bytes
};

fs::path self_dir() {
  std::error_code ec;
  return fs::read_symlink("/proc/self/exe", ec).parent_path();
}

Assets load_assets() {
  // TTHEX_VIEW_WEB, when set, is the only place looked at; else the build
  // tree's bundle, then the installed one.
  std::vector<fs::path> dirs;
  if (const char* e = std::getenv("TTHEX_VIEW_WEB")) {
    dirs.emplace_back(e);
  } else {
#ifdef TTHEX_VIEW_WEB_BUILD_DIR
    dirs.emplace_back(TTHEX_VIEW_WEB_BUILD_DIR);
#endif
    dirs.push_back(self_dir() / "../share/tthex/view");
  }
  for (const fs::path& d : dirs) {
    if (!fs::exists(d / "index.html") || !fs::exists(d / "app.js")) continue;
    Assets a{d, {}};
    const std::pair<const char*, const char*> kFiles[] = {
        {"index.html", "text/html; charset=utf-8"},
        {"app.js", "application/javascript; charset=utf-8"},
        {"app.css", "text/css; charset=utf-8"},
        {"app.js.map", "application/json; charset=utf-8"}};
    for (const auto& [name, type] : kFiles)
      if (fs::exists(d / name))
        a.files[name] = {type, read_file((d / name).string())};
    return a;
  }
  std::string where;
  for (const fs::path& d : dirs)
    where += (where.empty() ? "" : ", ") + d.string();
  throw IoError(
      "tthex view: the page's assets are not built (no index.html and app.js "
      "in " +
      where + "); build them with: cmake --build build --target view_web");
}

// Debian's cpp-httplib brotli- or gzip-compresses "text/*", exactly
// "application/javascript" and exactly "application/json" when the browser
// accepts it: seconds for the 0.6 MB script on a busy machine, for nothing
// on 127.0.0.1. With a charset parameter the types are not compressed.
void send_json(httplib::Response& res, int status, const json& j) {
  res.status = status;
  res.set_content(j.dump(), "application/json; charset=utf-8");
}

// Runs a handler, turning refusals into 4xx/5xx answers with a message.
template <class F>
void answer(httplib::Response& res, F&& f) {
  try {
    f();
  } catch (const RequestError& e) {
    send_json(res, e.status(), {{"error", e.what()}});
  } catch (const InvalidInput& e) {
    send_json(res, 400, {{"error", e.what()}});
  } catch (const std::exception& e) {
    send_json(res, 500, {{"error", e.what()}});
  }
}

json body_json(const httplib::Request& req) {
  if (req.body.empty()) return json::object();
  try {
    return json::parse(req.body);
  } catch (const json::parse_error& e) {
    throw RequestError(400, std::string("malformed JSON: ") + e.what());
  }
}

void routes(httplib::Server& svr, Session& s, const Assets& assets,
            const std::string& token) {
  svr.Get(
      "/", [&assets, &token](const httplib::Request&, httplib::Response& res) {
        const auto& [type, bytes] = assets.files.at("index.html");
        res.set_header("Set-Cookie", std::string(kCookie) + "=" + token +
                                         "; Path=/; HttpOnly; SameSite=Strict");
        res.set_header("Cache-Control", "no-store");
        res.set_content(bytes, type.c_str());
      });
  svr.Get(R"(/(app\.js|app\.css|app\.js\.map))",
          [&assets](const httplib::Request& req, httplib::Response& res) {
            const auto it = assets.files.find(req.matches[1]);
            if (it == assets.files.end())
              return send_json(res, 404, {{"error", "no such file"}});
            res.set_content(it->second.second, it->second.first.c_str());
          });
  auto get_json = [&svr](const char* path, auto f) {
    svr.Get(path, [f](const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] { send_json(res, 200, f(req)); });
    });
  };
  auto post_json = [&svr](const char* path, auto f) {
    svr.Post(path, [f](const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] { send_json(res, 200, f(body_json(req))); });
    });
  };
  auto get_blob = [&svr](const char* path, auto f) {
    svr.Get(path, [f](const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] { res.set_content(f(req), "application/octet-stream"); });
    });
  };
  get_json("/api/summary",
           [&s](const httplib::Request&) { return s.summary(); });
  get_json(R"(/api/node/([^/]*))",
           [&s](const httplib::Request& r) { return s.node(r.matches[1]); });
  post_json("/api/coarsen", [&s](const json& j) { return s.coarsen(j); });
  post_json("/api/undo", [&s](const json&) { return s.undo(); });
  post_json("/api/redo", [&s](const json&) { return s.redo(); });
  post_json("/api/smooth", [&s](const json& j) { return s.smooth(j); });
  post_json("/api/save", [&s](const json& j) { return s.save(j); });
  get_blob("/api/boundary",
           [&s](const httplib::Request&) { return s.boundary(); });
  get_blob("/api/cut", [&s](const httplib::Request& r) {
    return s.cut(r.get_param_value("axis"), r.get_param_value("offset"),
                 r.has_param("metric") ? r.get_param_value("metric")
                                       : "scaled_jacobian");
  });
  get_blob("/api/metric", [&s](const httplib::Request& r) {
    return s.metric(r.has_param("name") ? r.get_param_value("name")
                                        : "scaled_jacobian");
  });
}

void configure(httplib::Server& svr, const std::string& token) {
  svr.set_payload_max_length(std::size_t(1) << 20);  // commands are small
  svr.set_pre_routing_handler([&token](const httplib::Request& req,
                                       httplib::Response& res) {
    if (authorized(req, token))
      return httplib::Server::HandlerResponse::Unhandled;
    send_json(
        res, 403,
        {{"error",
          "forbidden: this tthex view needs its token (the URL it printed)"}});
    return httplib::Server::HandlerResponse::Handled;
  });
  svr.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const char* what = res.status == 404 ? "no such route"
                       : res.status == 413
                           ? "request body too large (1 MiB at most)"
                           : "bad request";
    send_json(res, res.status, {{"error", what}});
  });
}

HexMesh load(const std::string& path, std::string& source) {
  MeshFile f = read_mesh(path);
  if (f.tets) {
    HexMesh m = dice(*f.tets);
    source = path + " (" + std::to_string(f.tets->num_tets()) + " tets, diced)";
    return m;
  }
  f.hexes->build_adjacency();
  source = path;
  return std::move(*f.hexes);
}

void open_browser(const std::string& url) {
  pid_t pid = 0;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  char* argv[] = {const_cast<char*>("xdg-open"), const_cast<char*>(url.c_str()),
                  nullptr};
  if (posix_spawnp(&pid, "xdg-open", &fa, nullptr, argv, environ) == 0)
    std::thread([pid] { waitpid(pid, nullptr, 0); }).detach();
  else
    std::fprintf(stderr,
                 "tthex view: could not run xdg-open; open the URL yourself\n");
  posix_spawn_file_actions_destroy(&fa);
}

}  // namespace

int run_view(const ViewOptions& opt) {
  if (opt.port < 0 || opt.port > 65535)
    throw InvalidInput("--port: expected 0 to 65535");
  // SIGINT/SIGTERM go to sigwait below: block them before any thread starts
  // (the library's thread pool starts its workers on the first parallel
  // loop, while the mesh loads; they inherit this mask)
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);
  const Assets assets = load_assets();
  SessionOptions so;
  std::error_code ec;
  so.root = fs::canonical(
      opt.root.empty() ? fs::current_path() : fs::path(opt.root), ec);
  if (ec)
    throw IoError("tthex view: cannot resolve the save folder: " +
                  ec.message());
  HexMesh m = load(opt.mesh, so.source);
  Session session(std::move(m), so);
  session.summary();  // the quality and the boundary, before the page asks
  session.boundary();
  const std::string token = random_token();

  httplib::Server svr;
  configure(svr, token);
  routes(svr, session, assets, token);
  const int port =
      opt.port == 0 ? svr.bind_to_any_port("127.0.0.1")
                    : (svr.bind_to_port("127.0.0.1", opt.port) ? opt.port : -1);
  if (port <= 0)
    throw IoError("tthex view: cannot listen on 127.0.0.1:" +
                  std::to_string(opt.port));
  const std::string url =
      "http://127.0.0.1:" + std::to_string(port) + "/?token=" + token;
  std::printf("%s\n", url.c_str());
  std::fflush(stdout);
  std::fprintf(stderr,
               "tthex view: %s, serving on 127.0.0.1:%d (Ctrl-C stops)\n",
               so.source.c_str(), port);
  std::atomic<bool> failed = false, done = false;
  std::thread listener([&] {
    failed = !svr.listen_after_bind();
    done = true;
    kill(getpid(), SIGTERM);  // wakes sigwait if the server stops by itself
  });
  if (opt.open_browser) open_browser(url);
  int sig = 0;
  sigwait(&sigs, &sig);
  // stop() does nothing before the listener runs: a signal right after the
  // URL line must not leave it serving
  while (!svr.is_running() && !done)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  svr.stop();
  listener.join();
  std::fprintf(stderr, "tthex view: stopped\n");
  return failed ? 1 : 0;
}

}  // namespace tthex::view
