#pragma once
// What every session of one Server shares (chat-multi's shared_state): options, router, metrics, the TLS
// context, the WebSocket hand-over and the registry of live sessions that stop() walks. Internal to http/.
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <boost/asio/ssl/context.hpp>

#include "http/metrics.hpp"
#include "http/router.hpp"
#include "http/server.hpp"
#include "http/upgrade.hpp"
#include "http/web_files.hpp"

namespace fayin::http {

// The part of a session that stop() needs; every call is thread-safe (it posts to the session's thread).
class SessionBase : public std::enable_shared_from_this<SessionBase> {
 public:
  virtual ~SessionBase() = default;
  // Closes the connection if no request is in flight, else lets it finish with Connection: close.
  virtual void begin_shutdown() = 0;
  // Closes the connection now.
  virtual void force_close() = 0;
  // A request is being read past its header, handled or answered.
  bool busy() const { return busy_.load(); }

 protected:
  std::atomic<bool> busy_{false};
};

struct SharedState {
  SharedState(ServerOptions options_in, const Router& router_in, Metrics& metrics_in, std::vector<WebSocketHandlers> ws_in)
      : options(std::move(options_in)), router(router_in), metrics(metrics_in), websockets(std::move(ws_in)) {}

  const ServerOptions options;
  const Router& router;
  Metrics& metrics;
  const std::vector<WebSocketHandlers> websockets;  // matched by exact path

  // The endpoint at path, or null.
  const WebSocketHandlers* websocket_at(std::string_view path) const {
    for (const WebSocketHandlers& endpoint : websockets)
      if (endpoint.path == path) return &endpoint;
    return nullptr;
  }
  std::filesystem::path web_root;                // canonical web_dir; empty: API only
  WebFiles web_files;                            // what of web_root is served, read by start()
  std::string page_csp;                          // the pages' Content-Security-Policy, set by start()
  std::optional<boost::asio::ssl::context> tls;  // set by start() when options.tls
  std::atomic<bool> stopping{false};

  void add(const std::shared_ptr<SessionBase>& session) {
    const std::lock_guard lock(mutex_);
    sessions_[session.get()] = session;
  }
  void remove(SessionBase* session) {
    const std::lock_guard lock(mutex_);
    sessions_.erase(session);
  }
  // Locked under the mutex, used outside it.
  std::vector<std::shared_ptr<SessionBase>> sessions() const {
    const std::lock_guard lock(mutex_);
    std::vector<std::shared_ptr<SessionBase>> out;
    for (const auto& [key, weak] : sessions_)
      if (auto session = weak.lock()) out.push_back(std::move(session));
    return out;
  }
  std::size_t session_count() const {
    const std::lock_guard lock(mutex_);
    return sessions_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::unordered_map<SessionBase*, std::weak_ptr<SessionBase>> sessions_;
};

// "r-00000001", counting from 1 in this process; also sent back as X-Request-Id.
std::string next_request_id();

}  // namespace fayin::http
