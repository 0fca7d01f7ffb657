#pragma once
// A real Server on 127.0.0.1, any free port, running on a background thread, with a test router:
//   GET  /api/v1/hello         {"hello":"world"}
//   GET  /api/v1/items/{id}    {"id": id, "q": query q}
//   POST /api/v1/echo          the parsed JSON body, dumped back (parse_json_body's errors otherwise)
//   GET  /api/v1/slow          answered from another thread after kSlowResponse
//   GET  /api/v1/throws        throws std::runtime_error
//   GET  /api/v1/silent        drops its Respond without calling it
// a web dir (web/ with a page, js/page_head.js with kTestImportMap, js/, css/, a node_modules package with files
// the map reaches and files it does not, files the pages do not use, a dotfile and a subdirectory;
// root/CMakeLists.txt beside it holds "SECRET" for traversal tests) and a WebSocket echo at /api/v1/stream (plain and TLS).
#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "http/metrics.hpp"
#include "http/router.hpp"
#include "http/server.hpp"

namespace fayin::http::testing {

inline constexpr auto kSlowResponse = std::chrono::milliseconds(200);
// The web dir's import map (web/js/page_head.js's kImportMap): an exact name and a prefix.
inline constexpr const char* kTestImportMap =
    R"({"imports":{"lib":"/node_modules/lib/main.js","lib/addons/":"/node_modules/lib/addons/"}})";

// Limits short enough for timeout tests, long enough that a loaded CI machine does not trip them elsewhere.
Limits short_limits();

// A self-signed certificate for 127.0.0.1 made with the openssl CLI (once per process); nullopt if that fails.
std::optional<TlsFiles> test_certificate();

class TestServer {
 public:
  explicit TestServer(Limits limits = {}, std::optional<TlsFiles> tls = std::nullopt);
  ~TestServer();

  unsigned short port() const { return server_->port(); }
  Server& server() { return *server_; }
  Metrics& metrics() { return metrics_; }
  const std::filesystem::path& web_dir() const { return web_dir_; }
  int slow_started() const { return slow_started_.load(); }
  bool hook_called() const { return hook_called_.load(); }
  // Calls stop() and waits (bounded) for run() to return; true when it did.
  bool stop_and_wait(std::chrono::milliseconds timeout = std::chrono::seconds(10));
  // run() has returned.
  bool stopped() const;

 private:
  void make_web_dir();
  void add_routes();

  std::filesystem::path root_;
  std::filesystem::path web_dir_;
  Router router_;
  Metrics metrics_;
  std::unique_ptr<Server> server_;
  std::future<void> run_;
  std::atomic<int> slow_started_{0};
  std::atomic<bool> hook_called_{false};
  std::mutex helpers_mutex_;
  std::vector<std::thread> helpers_;  // joined before the server goes: they post into its io_context
};

}  // namespace fayin::http::testing
