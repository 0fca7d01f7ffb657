// One HTTP/1.1 connection, plain or TLS (the session is a template on the stream, as in Beast's
// advanced_server_flex). One request at a time: read, dispatch, write, then read the next.
//
//   [TLS handshake] -> wait for first byte -> read header -> [read body] -> dispatch -> write -> wait ...
//
// Chunked request bodies are refused after the header (411) without being parsed: Beast 1.74 asserts when a
// chunked body's last chunk arrives split across reads (DESIGN.md §6), and the API never needs one.
#include <fmt/format.h>

#include <atomic>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <chrono>
#include <type_traits>

#include "http/forwarded.hpp"
#include "http/log.hpp"
#include "http/origin.hpp"
#include "http/request_parser.hpp"
#include "http/security_headers.hpp"
#include "http/session.hpp"
#include "http/shared_state.hpp"
#include "http/static_files.hpp"
#include "http/target.hpp"

namespace fayin::http {
namespace beast = boost::beast;
namespace net = boost::asio;
namespace bhttp = boost::beast::http;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

std::string next_request_id() {
  static std::atomic<std::uint64_t> counter{0};
  return fmt::format("r-{:08d}", counter.fetch_add(1, std::memory_order_relaxed) + 1);
}

namespace {

// The first read of a request takes whatever arrived, up to this much; the parser continues from the buffer.
constexpr std::size_t kFirstReadBytes = 1024;
// After a response with Connection: close, unread input is drained for this long (or this many bytes) before
// the socket closes, so the kernel does not reset the connection and discard the response in flight.
constexpr auto kLingerTimeout = std::chrono::milliseconds(500);
constexpr std::size_t kLingerBytes = 64 * 1024;
constexpr auto kTlsShutdownTimeout = std::chrono::seconds(1);
constexpr std::string_view kServerName = "fayin";

using SslStream = beast::ssl_stream<beast::tcp_stream>;
template <class Stream>
constexpr bool kIsTls = std::is_same_v<Stream, SslStream>;

// Beast 1.74 has its own string_view (boost::string_view); these cross to and from std's.
std::string_view to_std(beast::string_view text) { return {text.data(), text.size()}; }
beast::string_view to_beast(std::string_view text) { return {text.data(), text.size()}; }

bool is_parse_error(const beast::error_code& ec) {
  static const auto& category = bhttp::make_error_code(bhttp::error::bad_method).category();
  return ec.category() == category && ec != bhttp::error::end_of_stream && ec != bhttp::error::partial_message;
}

void count_response(Metrics& metrics, int status, Clock::time_point started) {
  metrics.requests_total.fetch_add(1, std::memory_order_relaxed);
  if (status >= 500)
    metrics.responses_5xx.fetch_add(1, std::memory_order_relaxed);
  else if (status >= 400)
    metrics.responses_4xx.fetch_add(1, std::memory_order_relaxed);
  metrics.observe_request_seconds(std::chrono::duration<double>(Clock::now() - started).count());
}

ApiResponse method_not_allowed(std::string_view method, std::string_view path, std::string_view allow) {
  ApiResponse response =
      error_response(405, "method_not_allowed", fmt::format("{} is not allowed on {}; allowed: {}", method, path, allow));
  response.headers.emplace_back("Allow", allow);
  return response;
}

std::string join_methods(const std::vector<std::string>& methods) {
  std::string out;
  for (const auto& method : methods) out += (out.empty() ? "" : ", ") + method;
  return out;
}

template <class Stream>
class HttpSession final : public SessionBase {
 public:
  HttpSession(tcp::socket&& socket, std::shared_ptr<SharedState> state)
      : stream_(make_stream(std::move(socket), *state)), state_(std::move(state)), stream_executor_(stream_.get_executor()) {
    state_->metrics.connections_open.fetch_add(1, std::memory_order_relaxed);
    state_->metrics.connections_total.fetch_add(1, std::memory_order_relaxed);
  }
  ~HttpSession() override {
    state_->metrics.connections_open.fetch_sub(1, std::memory_order_relaxed);
    state_->remove(this);
  }

  void run() {
    state_->add(shared_from_this());
    // The accept handler ran on the listener's strand; continue on this connection's thread.
    net::dispatch(stream_.get_executor(), [self = self()] { self->start(); });
  }

  void begin_shutdown() override {
    net::post(stream_executor_, [self = self()] {
      self->closing_ = true;
      if (!self->busy()) self->close_now();
    });
  }
  void force_close() override {
    net::post(stream_executor_, [self = self()] { self->close_now(); });
  }

  // A handler's response, posted here by Respond. Stale (an earlier request's) or late ones are dropped.
  void on_response(std::uint64_t generation, ApiResponse response) {
    if (generation != generation_ || !awaiting_handler_) return;
    awaiting_handler_ = false;
    if (handed_over_ || !lowest().socket().is_open()) {  // closed meanwhile (stop() or a write error): drop
      busy_ = false;
      return;
    }
    do_write(std::move(response));
  }

 private:
  static Stream make_stream(tcp::socket&& socket, SharedState& state) {
    if constexpr (kIsTls<Stream>)
      return Stream(beast::tcp_stream(std::move(socket)), *state.tls);
    else
      return Stream(std::move(socket));
  }

  std::shared_ptr<HttpSession> self() { return std::static_pointer_cast<HttpSession>(shared_from_this()); }
  beast::tcp_stream& lowest() { return beast::get_lowest_layer(stream_); }
  const Limits& limits() const { return state_->options.limits; }

  void close_now() {
    if (handed_over_) return;
    lowest().close();
  }

  void start() {
    if constexpr (kIsTls<Stream>)
      do_handshake();
    else
      do_wait(limits().handshake_timeout);
  }

  void do_handshake() {
    lowest().expires_after(limits().handshake_timeout);
    stream_.async_handshake(net::ssl::stream_base::server, [self = self()](beast::error_code ec) { self->on_handshake(ec); });
  }

  void on_handshake(beast::error_code ec) {
    if (ec) return fail(ec, "tls handshake");
    do_wait(limits().handshake_timeout);
  }

  // Waits for the first byte of the next request with the first-byte or idle timeout; the request timeout
  // starts when it arrives.
  void do_wait(std::chrono::milliseconds timeout) {
    if (closing_ || state_->stopping) return close_now();
    if (buffer_.size() > 0) {
      started_ = Clock::now();
      return do_read_header();
    }
    lowest().expires_after(timeout);
    stream_.async_read_some(buffer_.prepare(kFirstReadBytes),
                            [self = self()](beast::error_code ec, std::size_t n) { self->on_wait(ec, n); });
  }

  void on_wait(beast::error_code ec, std::size_t bytes) {
    if (ec) return fail(ec, "wait for request");
    buffer_.commit(bytes);
    started_ = Clock::now();
    do_read_header();
  }

  void do_read_header() {
    request_id_ = next_request_id();
    method_ = "-";
    route_ = "-";
    head_ = false;
    keep_alive_ = false;
    parser_.emplace();
    configure_request_parser(*parser_, limits());
    lowest().expires_after(limits().request_timeout);
    bhttp::async_read_header(stream_, buffer_, *parser_, [self = self()](beast::error_code ec, std::size_t) { self->on_read_header(ec); });
  }

  void on_read_header(beast::error_code ec) {
    if (ec) return on_read_error(ec, "read header");
    busy_ = true;
    method_ = std::string(to_std(parser_->get().method_string()));
    if (refuses_transfer_encoding(*parser_))
      return reply_and_close(error_response(411, "chunked_body_refused",
                                            "request bodies must be sent with Content-Length; Transfer-Encoding is not accepted"));
    if (parser_->is_done()) return on_read(ec);
    bhttp::async_read(stream_, buffer_, *parser_, [self = self()](beast::error_code read_ec, std::size_t) { self->on_read(read_ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) return on_read_error(ec, "read body");
    lowest().expires_never();  // a handler may take its time; write and the next wait set their own
    handle_request(parser_->release());
  }

  void on_read_error(beast::error_code ec, std::string_view what) {
    if (ec == bhttp::error::header_limit)
      return reply_and_close(
          error_response(431, "header_too_large", fmt::format("the request header exceeds {} bytes", limits().header_bytes)));
    if (ec == bhttp::error::body_limit)
      return reply_and_close(error_response(413, "body_too_large", fmt::format("the request body exceeds {} bytes", limits().body_bytes)));
    if (is_parse_error(ec))
      return reply_and_close(error_response(400, "bad_request", fmt::format("the request is not valid HTTP/1.1: {}", ec.message())));
    busy_ = false;
    fail(ec, what);
  }

  void reply_and_close(ApiResponse response) {
    busy_ = true;
    keep_alive_ = false;
    do_write(std::move(response));
  }

  void handle_request(HttpRequest request) {
    keep_alive_ = request.keep_alive();
    head_ = request.method() == bhttp::verb::head;
    const bool get_or_head = head_ || request.method() == bhttp::verb::get;
    auto target = parse_target(to_std(request.target()));
    if (!target) return do_write(error_response(400, "bad_target", target.error()));
    const std::string& path = target->path;
    route_ = path;

    if (path == "/healthz" || path == "/metrics") {
      if (!get_or_head) return do_write(method_not_allowed(method_, path, "GET, HEAD"));
      if (path == "/healthz")
        return do_write(ApiResponse{.status = 200, .content_type = "application/json", .body = R"({"status":"ok"})", .headers = {}});
      if (auto refusal = metrics_refusal(request)) return do_write(std::move(*refusal));
      return do_write(ApiResponse{.status = 200,
                                  .content_type = "text/plain; version=0.0.4; charset=utf-8",
                                  .body = state_->metrics.prometheus_text(),
                                  .headers = {{"Cache-Control", "no-store"}}});
    }

    if (auto refusal = host_refusal(to_std(request[bhttp::field::host]), state_->options.public_hosts))
      return do_write(error_response(421, "misdirected_request", *refusal));
    const WebSocketHandlers* websocket = state_->websocket_at(path);
    const bool upgrade = beast::websocket::is_upgrade(request);
    const OriginRequest origin{.method = method_,
                               .origin = to_std(request[bhttp::field::origin]),
                               .host = to_std(request[bhttp::field::host]),
                               .has_cookie = request.count(bhttp::field::cookie) > 0,
                               .tls = kIsTls<Stream>,
                               .websocket = upgrade};
    if (auto refusal = origin_refusal(origin)) return do_write(error_response(403, "bad_origin", *refusal));
    if (upgrade) {
      const bool has_handler = websocket && (kIsTls<Stream> ? bool(websocket->tls) || bool(websocket->tls_admitted)
                                                            : bool(websocket->plain) || bool(websocket->plain_admitted));
      if (has_handler) {
        std::any admitted;
        if (websocket->admit_with) {
          auto found = websocket->admit_with(request);
          if (!found) return do_write(std::move(found.error()));
          admitted = std::move(*found);
        } else if (websocket->admit) {
          if (std::optional<ApiResponse> refusal = websocket->admit(request)) return do_write(std::move(*refusal));
        }
        return hand_over(std::move(request), *websocket, std::move(admitted));
      }
      return do_write(error_response(404, "not_found", fmt::format("no WebSocket endpoint at {}", path)));
    }
    if (websocket) {
      if (!get_or_head) return do_write(method_not_allowed(method_, path, "GET"));
      ApiResponse response = error_response(426, "upgrade_required", fmt::format("{} is a WebSocket endpoint", path));
      response.headers = {{"Upgrade", "websocket"}, {"Connection", "Upgrade"}};
      return do_write(std::move(response));
    }

    const RouteMatch match = state_->router.match(method_, path);
    if (match.route) return call_handler(*match.route, std::move(request), std::move(*target), match.params);
    if (!match.allowed_methods.empty()) return do_write(method_not_allowed(method_, path, join_methods(match.allowed_methods)));
    if (get_or_head && !path.starts_with("/api/") && !state_->web_root.empty() && state_->web_files.serves(path)) {
      const auto if_none_match = request[bhttp::field::if_none_match];
      if (auto file = serve_static(state_->web_root, path, to_std(if_none_match))) return do_write(std::move(*file));
    }
    do_write(error_response(404, "not_found", fmt::format("nothing at {}", path)));
  }

  // Completes one request once, from any thread; a Respond dropped without being called answers 500 so the
  // connection is never left waiting. It holds the session: while a handler works no async operation does.
  struct Responder {
    std::shared_ptr<HttpSession> session;
    net::any_io_executor executor;
    std::uint64_t generation;
    std::atomic<bool> done{false};

    void deliver(ApiResponse response) noexcept {
      if (done.exchange(true)) return;
      try {
        net::post(executor, [live = std::move(session), generation = generation, response = std::move(response)]() mutable {
          live->on_response(generation, std::move(response));
        });
      } catch (const std::exception& e) { http_log()->error("event=respond_failed error=\"{}\"", e.what()); }
    }
    ~Responder() {
      if (!done.load()) deliver(error_response(500, "no_response", "the handler returned without answering the request"));
    }
  };

  void call_handler(const Route& route, HttpRequest request, Target target, const std::map<std::string, std::string>& params) {
    route_ = route.pattern;  // the pattern, not the path: ids in paths stay out of the log
    const ApiRequest api{.method = method_,
                         .path = std::move(target.path),
                         .query = std::move(target.query),
                         .params = params,
                         .content_type = std::string(to_std(request[bhttp::field::content_type])),
                         .body = std::move(request.body()),
                         .request_id = request_id_,
                         .cookie = std::string(to_std(request[bhttp::field::cookie])),
                         .origin = std::string(to_std(request[bhttp::field::origin])),
                         .host = std::string(to_std(request[bhttp::field::host])),
                         .remote_address = remote_address(request),
                         .tls = kIsTls<Stream>};
    ++generation_;
    awaiting_handler_ = true;
    auto responder = std::make_shared<Responder>(self(), stream_executor_, generation_);
    try {
      route.handler(api, [responder](ApiResponse response) { responder->deliver(std::move(response)); });
    } catch (const std::exception& e) {
      http_log()->error("request id={} event=handler_threw route={} error=\"{}\"", request_id_, route_, e.what());
      responder->deliver(error_response(500, "internal_error", fmt::format("the server failed on request {}", request_id_)));
    } catch (...) {
      http_log()->error("request id={} event=handler_threw route={}", request_id_, route_);
      responder->deliver(error_response(500, "internal_error", fmt::format("the server failed on request {}", request_id_)));
    }
  }

  // The client's address: the peer's (an IPv4 client of an IPv6 socket as IPv4), or, when the peer is a
  // trusted proxy, the address it forwarded (http/forwarded.hpp).
  std::string remote_address(const HttpRequest& request) {
    boost::system::error_code ec;
    const auto endpoint = lowest().socket().remote_endpoint(ec);
    if (ec) return {};
    auto address = endpoint.address();
    if (address.is_v6() && address.to_v6().is_v4_mapped())
      address = boost::asio::ip::make_address_v4(boost::asio::ip::v4_mapped, address.to_v6());
    return client_address(address.to_string(), to_std(request["X-Forwarded-For"]), state_->options.trusted_proxies);
  }

  // /metrics is for the machine's own scraper: a loopback peer that forwards no one else's request, or a
  // request bearing the configured token (ServerOptions::metrics_token).
  std::optional<ApiResponse> metrics_refusal(const HttpRequest& request) {
    const std::string& token = state_->options.metrics_token;
    const std::string_view authorization = to_std(request[bhttp::field::authorization]);
    if (!token.empty() && authorization == "Bearer " + token) return std::nullopt;
    boost::system::error_code ec;
    const auto peer = lowest().socket().remote_endpoint(ec);
    const bool loopback =
        !ec && (peer.address().is_loopback() || (peer.address().is_v6() && peer.address().to_v6().is_v4_mapped() &&
                                                 net::ip::make_address_v4(net::ip::v4_mapped, peer.address().to_v6()).is_loopback()));
    if (loopback && request.count("X-Forwarded-For") == 0) return std::nullopt;
    return error_response(403, "metrics_forbidden",
                          token.empty() ? "/metrics is served to loopback peers only"
                                        : "/metrics is served to loopback peers or with Authorization: Bearer and the metrics token");
  }

  void hand_over(HttpRequest request, const WebSocketHandlers& websocket, std::any admitted) {
    lowest().expires_never();
    handed_over_ = true;
    busy_ = false;
    count_response(state_->metrics, 101, started_);
    log_request({request_id_, method_, route_, 101, elapsed_ms(), 0});
    try {
      if constexpr (kIsTls<Stream>) {
        if (websocket.tls_admitted)
          websocket.tls_admitted(std::move(stream_), std::move(request), std::move(admitted));
        else
          websocket.tls(std::move(stream_), std::move(request));
      } else {
        if (websocket.plain_admitted)
          websocket.plain_admitted(std::move(stream_), std::move(request), std::move(admitted));
        else
          websocket.plain(std::move(stream_), std::move(request));
      }
    } catch (const std::exception& e) {
      http_log()->error("request id={} event=websocket_handler_threw error=\"{}\"", request_id_, e.what());
    }
  }

  void do_write(ApiResponse response) {
    status_ = response.status;
    add_security_headers(response, state_->page_csp, kIsTls<Stream>);
    const bool keep_alive = keep_alive_ && !closing_ && !state_->stopping;
    response_ = {};
    response_.version(11);
    response_.result(static_cast<unsigned>(response.status));
    response_.set(bhttp::field::server, to_beast(kServerName));
    response_.set("X-Request-Id", request_id_);
    for (const auto& [name, value] : response.headers) response_.set(to_beast(name), to_beast(value));
    response_.keep_alive(keep_alive);
    const bool no_body = response.status == 304 || response.status == 204 || response.status < 200;
    if (!no_body) response_.set(bhttp::field::content_type, to_beast(response.content_type));
    if (no_body) {
      // 304 and 204 carry no body and no Content-Length (RFC 9110 §8.6).
    } else if (head_) {
      response_.set(bhttp::field::content_length, std::to_string(response.body.size()));
    } else {
      response_.body() = std::move(response.body);
      response_.prepare_payload();
    }
    lowest().expires_after(limits().write_timeout);
    bhttp::async_write(stream_, response_, [self = self()](beast::error_code ec, std::size_t bytes) { self->on_write(ec, bytes); });
  }

  void on_write(beast::error_code ec, std::size_t bytes) {
    count_response(state_->metrics, status_, started_);
    log_request({request_id_, method_, route_, status_, elapsed_ms(), bytes});
    busy_ = false;
    if (ec) return fail(ec, "write");
    if (!response_.keep_alive()) return do_close();
    response_ = {};
    do_wait(limits().idle_timeout);
  }

  void do_close() {
    if constexpr (kIsTls<Stream>) {
      lowest().expires_after(kTlsShutdownTimeout);
      stream_.async_shutdown([self = self()](beast::error_code ec) { self->on_shutdown(ec); });
    } else {
      beast::error_code ignored;
      lowest().socket().shutdown(tcp::socket::shutdown_send, ignored);
      lowest().expires_after(kLingerTimeout);
      do_linger();
    }
  }

  void on_shutdown(beast::error_code ec) {
    if (ec) fail(ec, "tls shutdown");
    close_now();
  }

  void do_linger() {
    buffer_.consume(buffer_.size());
    stream_.async_read_some(buffer_.prepare(kFirstReadBytes),
                            [self = self()](beast::error_code ec, std::size_t n) { self->on_linger(ec, n); });
  }

  void on_linger(beast::error_code ec, std::size_t bytes) {
    lingered_ += bytes;
    if (ec || lingered_ > kLingerBytes) return close_now();  // the usual end: the client's EOF
    buffer_.commit(bytes);
    do_linger();
  }

  double elapsed_ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - started_).count(); }

  Stream stream_;
  std::shared_ptr<SharedState> state_;
  net::any_io_executor stream_executor_;  // kept apart from stream_, which is moved out at a hand-over
  beast::flat_buffer buffer_;
  std::optional<RequestParser> parser_;
  bhttp::response<bhttp::string_body> response_;

  // The request in progress; touched only on the connection's thread.
  std::string request_id_ = "-";
  std::string method_ = "-";
  std::string route_ = "-";
  Clock::time_point started_ = Clock::now();
  int status_ = 0;
  bool head_ = false;
  bool keep_alive_ = false;
  bool closing_ = false;           // stop() was called: no keep-alive, close when idle
  bool handed_over_ = false;       // stream_ now belongs to the WebSocket layer
  bool awaiting_handler_ = false;  // a handler holds a Respond for generation_
  std::uint64_t generation_ = 0;
  std::size_t lingered_ = 0;
};

// Answers 503 and closes: the connection is accepted only so the client learns why.
struct RefusedConnection : std::enable_shared_from_this<RefusedConnection> {
  explicit RefusedConnection(tcp::socket&& socket) : stream(std::move(socket)) {}
  beast::tcp_stream stream;
  bhttp::response<bhttp::string_body> response;
  beast::flat_buffer buffer;

  void run(const ApiResponse& body) {
    response.version(11);
    response.result(static_cast<unsigned>(body.status));
    response.set(bhttp::field::server, to_beast(kServerName));
    response.set("X-Request-Id", next_request_id());
    response.set(bhttp::field::content_type, to_beast(body.content_type));
    response.set(bhttp::field::retry_after, "1");
    response.set("X-Content-Type-Options", "nosniff");
    response.set("Referrer-Policy", "same-origin");
    response.keep_alive(false);
    response.body() = body.body;
    response.prepare_payload();
    stream.expires_after(kLingerTimeout * 2);  // write and drain together; a refused client gets no patience
    bhttp::async_write(stream, response, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return fail(ec, "write 503");
      beast::error_code ignored;
      self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
      self->do_drain();
    });
  }
  void do_drain() {
    buffer.consume(buffer.size());
    stream.async_read_some(buffer.prepare(kFirstReadBytes), [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      if (ec) return;  // EOF or the deadline: close by going out of scope
      self->buffer.commit(n);
      self->do_drain();
    });
  }
};

}  // namespace

void run_session(tcp::socket socket, const std::shared_ptr<SharedState>& state) {
  if (state->tls)
    std::make_shared<HttpSession<SslStream>>(std::move(socket), state)->run();
  else
    std::make_shared<HttpSession<beast::tcp_stream>>(std::move(socket), state)->run();
}

void refuse_connection(tcp::socket socket, const std::shared_ptr<SharedState>& state) {
  state->metrics.connections_refused.fetch_add(1, std::memory_order_relaxed);
  http_log()->info("event=connection_refused reason=max_connections limit={}", state->options.limits.max_connections);
  if (state->tls) return;  // the socket closes here
  auto refused = std::make_shared<RefusedConnection>(std::move(socket));
  net::dispatch(refused->stream.get_executor(), [refused] {
    refused->run(error_response(503, "too_many_connections", "the server is at its connection limit; retry later"));
  });
}

}  // namespace fayin::http
