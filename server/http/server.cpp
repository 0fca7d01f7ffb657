#include "http/server.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/ssl/context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <csignal>
#include <mutex>
#include <thread>
#include <vector>

#include "http/listener.hpp"
#include "http/log.hpp"
#include "http/security_headers.hpp"
#include "http/shared_state.hpp"

namespace fayin::http {
namespace net = boost::asio;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// stop() checks this often whether in-flight requests are done and, later, whether viewers have closed.
constexpr auto kShutdownPoll = std::chrono::milliseconds(20);
// After the shutdown hooks, how long WebSocket viewers get to send their close frames and go.
constexpr auto kViewerDrain = std::chrono::seconds(1);

// 1,000+ viewers need more descriptors than the usual soft limit of 1024; the hard limit is ours to take.
void raise_descriptor_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur >= limit.rlim_max) return;
  const rlim_t before = limit.rlim_cur;
  limit.rlim_cur = limit.rlim_max;
  if (setrlimit(RLIMIT_NOFILE, &limit) != 0) {
    http_log()->info("event=rlimit_nofile_unchanged soft={}", before);
    return;
  }
  http_log()->debug("event=rlimit_nofile soft={} now={}", before, limit.rlim_cur);
}

std::expected<void, std::string> load_tls(net::ssl::context& context, const TlsFiles& files) {
  const auto readable = [](const fs::path& path) -> std::error_code {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec) && !ec) ec = std::make_error_code(std::errc::no_such_file_or_directory);
    return ec;
  };
  context.set_options(net::ssl::context::default_workarounds | net::ssl::context::no_sslv2 | net::ssl::context::no_sslv3 |
                      net::ssl::context::no_tlsv1 | net::ssl::context::no_tlsv1_1 | net::ssl::context::single_dh_use);
  if (const auto ec = readable(files.certificate_chain))
    return std::unexpected(fmt::format("tls certificate {}: {}", files.certificate_chain.string(), ec.message()));
  if (const auto ec = readable(files.private_key))
    return std::unexpected(fmt::format("tls key {}: {}", files.private_key.string(), ec.message()));
  boost::system::error_code ec;
  context.use_certificate_chain_file(files.certificate_chain.string(), ec);
  if (ec) return std::unexpected(fmt::format("tls certificate {}: {}", files.certificate_chain.string(), ec.message()));
  context.use_private_key_file(files.private_key.string(), net::ssl::context::pem, ec);
  if (ec) return std::unexpected(fmt::format("tls key {}: {}", files.private_key.string(), ec.message()));
  return {};
}

}  // namespace

struct Server::Impl {
  Impl(ServerOptions options, const Router& router, Metrics& metrics, std::vector<WebSocketHandlers> websockets)
      : state(std::make_shared<SharedState>(std::move(options), router, metrics, std::move(websockets))),
        ioc(1),
        work(net::make_work_guard(ioc)),
        stop_strand(net::make_strand(ioc)),
        stop_timer(stop_strand) {
    for (int i = 1; i < std::max(1, state->options.threads); ++i) {
      more.push_back(std::make_unique<net::io_context>(1));
      more_work.push_back(net::make_work_guard(*more.back()));
    }
  }

  // One io_context per network thread, each run by that thread alone (a concurrency hint of 1): a connection's
  // handlers and its frames' ticks then run on one thread, with no wake-ups of another (issue 21). ioc is the
  // first; it also runs the listener, the stop sequence and the work of other layers.
  std::shared_ptr<SharedState> state;
  // The other threads' io_contexts, declared before ioc so that they outlive it: a pending accept on ioc holds
  // the socket it will hand to one of them, and ioc's destruction destroys that socket (ASan saw it freed after
  // its io_context). Nothing of theirs refers to ioc.
  std::vector<std::unique_ptr<net::io_context>> more;
  std::vector<net::executor_work_guard<net::io_context::executor_type>> more_work;
  net::io_context ioc;
  net::executor_work_guard<net::io_context::executor_type> work;  // run() lasts until stop() completes
  net::strand<net::io_context::executor_type> stop_strand;        // the stop sequence and the signal set
  net::steady_timer stop_timer;
  std::optional<net::signal_set> signals;
  std::shared_ptr<Listener> listener;
  unsigned short port = 0;
  std::atomic<bool> stop_requested{false};
  Clock::time_point deadline;

  std::mutex hooks_mutex;
  std::vector<std::function<void()>> hooks;

  std::vector<net::io_context*> threads() {
    std::vector<net::io_context*> all = {&ioc};
    for (auto& c : more) all.push_back(c.get());
    return all;
  }

  void stop_all() {
    ioc.stop();
    for (auto& c : more) c->stop();
  }

  static void run_loop(net::io_context& ioc) {
    // Handlers catch what they invite; this is the last line so one stray exception does not end a thread.
    for (;;) {
      try {
        ioc.run();
        return;
      } catch (const std::exception& e) { http_log()->error("event=handler_exception error=\"{}\"", e.what()); }
    }
  }

  // The stop sequence, on stop_strand: stop accepting -> in-flight requests finish (bounded) -> hooks ->
  // close what is left -> viewers drain (bounded) -> io_context stops.
  void begin_stop() {
    state->stopping = true;
    if (listener) listener->close();
    if (signals) signals->cancel();
    for (const auto& session : state->sessions()) session->begin_shutdown();
    deadline = Clock::now() + state->options.limits.shutdown_grace;
    http_log()->info("event=stopping grace_ms={}", state->options.limits.shutdown_grace.count());
    poll_requests();
  }

  void poll_requests() {
    const auto sessions = state->sessions();
    const bool in_flight = std::any_of(sessions.begin(), sessions.end(), [](const auto& s) { return s->busy(); });
    if (!in_flight || Clock::now() >= deadline) return finish_requests();
    stop_timer.expires_after(kShutdownPoll);
    stop_timer.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) poll_requests();
    });
  }

  void finish_requests() {
    std::vector<std::function<void()>> to_call;
    {
      const std::lock_guard lock(hooks_mutex);
      to_call.swap(hooks);
    }
    for (auto& hook : to_call) {
      try {
        hook();
      } catch (const std::exception& e) { http_log()->error("event=shutdown_hook_threw error=\"{}\"", e.what()); }
    }
    for (const auto& session : state->sessions()) session->force_close();
    deadline = Clock::now() + kViewerDrain;
    poll_viewers();
  }

  void poll_viewers() {
    const bool drained =
        state->session_count() == 0 && state->metrics.viewers_open.load() <= 0 && state->metrics.connections_open.load() <= 0;
    if (drained || Clock::now() >= deadline) {
      http_log()->info("event=stopped");
      work.reset();
      for (auto& w : more_work) w.reset();
      stop_all();
      return;
    }
    stop_timer.expires_after(kShutdownPoll);
    stop_timer.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) poll_viewers();
    });
  }
};

Server::Server(ServerOptions options, const Router& router, Metrics& metrics, WebSocketHandlers websocket)
    : Server(std::move(options), router, metrics, std::vector<WebSocketHandlers>{std::move(websocket)}) {}

Server::Server(ServerOptions options, const Router& router, Metrics& metrics, std::vector<WebSocketHandlers> websockets)
    : impl_(std::make_unique<Impl>(std::move(options), router, metrics, std::move(websockets))) {}

Server::~Server() { impl_->stop_all(); }

const ServerOptions& Server::options() const { return impl_->state->options; }
unsigned short Server::port() const { return impl_->port; }
boost::asio::io_context& Server::io_context() { return impl_->ioc; }

std::expected<void, std::string> Server::start() {
  SharedState& state = *impl_->state;
  const ServerOptions& options = state.options;
  if (options.threads < 1) return std::unexpected(fmt::format("--threads {}: must be at least 1", options.threads));
  raise_descriptor_limit();

  if (!options.web_dir.empty()) {
    std::error_code ec;
    state.web_root = fs::canonical(options.web_dir, ec);
    if (ec || !fs::is_directory(state.web_root)) {
      http_log()->warn("event=no_web_dir dir=\"{}\" serving=api_only", options.web_dir.string());
      state.web_root.clear();
    }
  }
  if (!state.web_root.empty()) {
    state.web_files = read_web_files(state.web_root);
    if (state.web_files.import_map_hash.empty())
      http_log()->warn("event=no_import_map file=\"{}\" csp=without_inline_scripts", (state.web_root / "js/page_head.js").string());
  }
  state.page_csp = page_policy(state.web_files.import_map_hash);
  if (options.tls) {
    auto& context = state.tls.emplace(net::ssl::context::tls_server);
    if (auto loaded = load_tls(context, *options.tls); !loaded) {
      state.tls.reset();
      return loaded;
    }
  }

  impl_->listener = std::make_shared<Listener>(impl_->ioc, impl_->threads(), impl_->state);
  const auto port = impl_->listener->open(options.host, options.port);
  if (!port) return std::unexpected(port.error());
  impl_->port = *port;
  impl_->listener->run();

  if (options.handle_signals) {
    impl_->signals.emplace(impl_->stop_strand, SIGINT, SIGTERM);
    impl_->signals->async_wait([this](const boost::system::error_code& ec, int signal) {
      if (ec) return;
      http_log()->info("event=signal signal={}", signal);
      stop();
    });
  }
  http_log()->info("event=listening url={}://{}:{}", options.tls ? "https" : "http", options.host, impl_->port);
  return {};
}

void Server::run() {
  std::vector<std::thread> threads;
  threads.reserve(impl_->more.size());
  for (auto& c : impl_->more) threads.emplace_back([&ioc = *c] { Impl::run_loop(ioc); });
  Impl::run_loop(impl_->ioc);
  for (auto& thread : threads) thread.join();
}

void Server::stop() {
  if (impl_->stop_requested.exchange(true)) return;
  net::post(impl_->stop_strand, [impl = impl_.get()] { impl->begin_stop(); });
}

void Server::on_shutdown(std::function<void()> hook) {
  const std::lock_guard lock(impl_->hooks_mutex);
  impl_->hooks.push_back(std::move(hook));
}

}  // namespace fayin::http
