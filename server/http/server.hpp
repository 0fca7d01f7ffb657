#pragma once
// The HTTP/1.1 server: listener, sessions (plain or TLS), static files, /healthz and /metrics, and the
// hand-over of WebSocket upgrades. Light on purpose: no Beast or Asio here (pimpl), so main and the CLI
// compile quickly. The executor is in http/executor.hpp; the WebSocket hand-over types in http/upgrade.hpp.
#include <chrono>
#include <cstddef>
#include <expected>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace boost::asio {
class io_context;
}

namespace fayin::http {

class Router;
class Metrics;
struct WebSocketHandlers;  // http/upgrade.hpp

// What one client may cost the server. Every limit answers with a JSON error or a close, never a crash.
struct Limits {
  // Connections open at once (HTTP and any the WebSocket layer counts in Metrics::connections_open); one
  // more is accepted, answered 503 and closed, so the client learns why. Well under RLIMIT_NOFILE.
  std::size_t max_connections = 4096;
  // Request line and headers; over it: 431. Browsers send < 2 KiB; 8 KiB is what common proxies allow.
  std::size_t header_bytes = 8 * 1024;
  // Request body; over it (or a Content-Length above it): 413. The largest API document is a few KiB.
  std::size_t body_bytes = 1024 * 1024;
  // From accept to the TLS handshake done and the first byte of the first request read.
  std::chrono::milliseconds handshake_timeout = std::chrono::seconds(10);
  // From a request's first byte to its last: bounds slowloris clients that trickle a header.
  std::chrono::milliseconds request_timeout = std::chrono::seconds(15);
  // Between a response written and the next request's first byte on a keep-alive connection.
  std::chrono::milliseconds idle_timeout = std::chrono::seconds(60);
  // Writing one response; generous because a 32 MiB asset over a slow link takes a while.
  std::chrono::milliseconds write_timeout = std::chrono::seconds(60);
  // Largest WebSocket message the WebSocket layer accepts (Beast's default is 16 MiB); read by that layer.
  std::size_t ws_message_bytes = 64 * 1024;
  // How long stop() lets in-flight requests finish before closing their connections.
  std::chrono::milliseconds shutdown_grace = std::chrono::seconds(5);
};

struct TlsFiles {
  std::filesystem::path certificate_chain;  // PEM, leaf first
  std::filesystem::path private_key;        // PEM, unencrypted
};

struct ServerOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 8080;     // 0: any free port; port() tells which
  int threads = 2;                // network threads, one io_context each
  std::filesystem::path web_dir;  // static files; empty or missing: API only
  Limits limits;
  std::optional<TlsFiles> tls;  // set: HTTPS only (and wss:// for the stream)
  bool handle_signals = false;  // SIGINT and SIGTERM call stop()
  // DNS names this server answers to besides IP addresses and localhost (http/origin.hpp, host_refusal).
  std::vector<std::string> public_hosts;
  // Reverse proxies believed about the client's address (http/forwarded.hpp), as canonical IP addresses; a
  // request from one of them is from the last address of its X-Forwarded-For.
  std::vector<std::string> trusted_proxies;
  // Besides loopback peers, GET /metrics is answered to "Authorization: Bearer TOKEN" with this token; empty:
  // loopback only. A request forwarded by a proxy (X-Forwarded-For) is never a loopback scrape.
  std::string metrics_token;
};

// Dispatch, in order: GET/HEAD /healthz ({"status":"ok"}) and /metrics (Prometheus text) are answered by the
// server itself, before the router; a WebSocket upgrade to an endpoint's WebSocketHandlers::path is handed over once
// WebSocketHandlers::admit (when set) lets it through, else answered with admit's refusal (other
// upgrades 404; a plain GET there 426); then the router (HEAD served by GET routes; a path matched under
// other methods 405 with Allow); then, for GET/HEAD outside /api/, a static file; else 404. Every error is
// JSON {"error","detail"}; every response carries Server: fayin and X-Request-Id.
//
// A handler runs on its connection's thread and may answer later from any thread: Respond may be called
// once (later calls are ignored); if every copy is dropped uncalled the client gets 500 "no_response"; an
// answer for a connection closed meanwhile is dropped. A handler that throws gives 500 "internal_error"
// (logged with the request id). The connection waits for the answer without a timeout of its own.
class Server {
 public:
  // router and metrics must outlive the server. The router is read by several threads and must not change
  // once start() has been called.
  Server(ServerOptions options, const Router& router, Metrics& metrics, WebSocketHandlers websocket);
  // Several WebSocket endpoints, each at its own path (the first one whose path matches takes the upgrade).
  Server(ServerOptions options, const Router& router, Metrics& metrics, std::vector<WebSocketHandlers> websockets);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Loads TLS files, resolves, binds and listens, and raises RLIMIT_NOFILE to its hard limit. Errors name
  // what failed: "--listen 127.0.0.1:80: Permission denied", "tls certificate /etc/x.pem: No such file...".
  std::expected<void, std::string> start();
  // The bound port (the chosen one when options.port was 0); valid after start() succeeded.
  unsigned short port() const;
  const ServerOptions& options() const;

  // Runs options.threads threads (this one included), each with an io_context of its own that the listener hands
  // connections to in turn; returns once stop() completed.
  void run();
  // Graceful stop, from any thread (or SIGINT/SIGTERM with handle_signals); returns at once, run() returns
  // when it is done. Stops accepting and closes idle connections; lets in-flight requests finish for up to
  // limits.shutdown_grace (their responses carry Connection: close); then calls every shutdown hook, closes
  // the connections still open, waits up to 1 s for WebSocket viewers (Metrics::viewers_open) to reach 0
  // so their close frames go out, and stops the io_context. A second call does nothing.
  void stop();
  // Called once, on a server thread, during stop() after in-flight requests are done; the WebSocket layer
  // registers one that sends its viewers a close frame. Register before run().
  void on_shutdown(std::function<void()> hook);

  // The first thread's io_context (the listener's): for timers and work of other layers (see http/executor.hpp).
  boost::asio::io_context& io_context();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fayin::http
