// One member's live channel (Beast's chat-multi websocket_session, as ws/viewer_session.cpp): a read loop that
// hands each text message to the hub and a bounded queue of shared messages written one at a time. Everything
// runs on the connection's thread; the hub calls send() and close(), which post onto it.
#include "rooms/room_session.hpp"

#include <spdlog/spdlog.h>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <nlohmann/json.hpp>

#include <any>
#include <charconv>
#include <deque>
#include <string>

#include "http/target.hpp"
#include "ws/messages.hpp"

namespace fayin::rooms {
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;

namespace {

// A close that waits this long for a pending write (a member that stopped reading) cuts the connection.
constexpr auto kCloseWait = std::chrono::milliseconds(500);
constexpr std::uint16_t kClosePolicy = 1008;

std::optional<std::int64_t> room_of(const http::HttpRequest& request) {
  auto target = http::parse_target(std::string_view(request.target().data(), request.target().size()));
  if (!target) return std::nullopt;
  const auto it = target->query.find("room");
  if (it == target->query.end()) return std::nullopt;
  std::int64_t id = 0;
  const char* end = it->second.data() + it->second.size();
  const auto [ptr, ec] = std::from_chars(it->second.data(), end, id);
  if (ec != std::errc() || ptr != end || id < 1) return std::nullopt;
  return id;
}

template <class Stream>
class RoomSession : public Connection, public std::enable_shared_from_this<RoomSession<Stream>> {
 public:
  RoomSession(std::shared_ptr<RoomHub> hub, http::Metrics& metrics, const ChannelLimits& limits, Identity who, Stream&& stream)
      : hub_(std::move(hub)),
        metrics_(metrics),
        limits_(limits),
        who_(std::move(who)),
        ws_(std::move(stream)),
        timer_(ws_.get_executor()) {}

  ~RoomSession() override {
    if (id_) hub_->disconnect(*id_);
    if (accepted_) metrics_.connections_open.fetch_sub(1, std::memory_order_relaxed);
  }

  void run(http::HttpRequest request) {
    room_id_ = room_of(request);
    beast::get_lowest_layer(ws_).expires_never();  // the websocket stream keeps its own timeouts
    websocket::stream_base::timeout timeouts{};
    timeouts.handshake_timeout = limits_.handshake_timeout;
    timeouts.idle_timeout = limits_.idle_timeout;
    timeouts.keep_alive_pings = true;
    ws_.set_option(timeouts);
    ws_.read_message_max(limits_.message_bytes);
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().set_option(net::ip::tcp::no_delay(true), ec);  // a state change waits for no ACK
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) { res.set(beast::http::field::server, "fayin"); }));
    ws_.async_accept(request, beast::bind_front_handler(&RoomSession::on_accept, this->shared_from_this()));
  }

  void send(std::shared_ptr<const std::string> text) override {
    net::post(ws_.get_executor(), [self = this->shared_from_this(), text = std::move(text)]() mutable { self->enqueue(std::move(text)); });
  }

  void close(std::uint16_t code, std::string_view reason) override {
    net::post(ws_.get_executor(), [self = this->shared_from_this(), code, reason = std::string(reason)] { self->close_now(code, reason); });
  }

 private:
  void fail(beast::error_code ec, const char* what) {
    if (ec == net::error::operation_aborted || ec == websocket::error::closed) return;
    spdlog::debug("room channel: {}: {}", what, ec.message());
  }

  void on_accept(beast::error_code ec) {
    if (ec) return fail(ec, "accept");
    accepted_ = true;
    metrics_.connections_open.fetch_add(1, std::memory_order_relaxed);  // counts towards max_connections
    if (!room_id_) return close_now(kCloseNotFound, "room: ?room=ID (a room id) is required");
    auto joined = hub_->connect(*room_id_, who_, this->shared_from_this());
    if (!joined) {
      const std::uint16_t code = joined.error();
      return close_now(code, code == kCloseNotFound    ? "no such room"
                             : code == kCloseForbidden ? "this room does not admit you"
                                                       : "server shutting down");
    }
    id_ = *joined;
    do_read();
  }

  void do_read() { ws_.async_read(buffer_, beast::bind_front_handler(&RoomSession::on_read, this->shared_from_this())); }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      if (id_) hub_->disconnect(*id_);
      return fail(ec, "read");
    }
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    try {  // nothing escapes an Asio handler
      if (!ws_.got_text())
        enqueue(ws::text_of(ws::error_message("bad_message", "room messages are JSON text; binary messages are not accepted")));
      else if (id_)  // not after a close
        hub_->receive(*id_, text);
    } catch (const std::exception& e) {
      spdlog::error("event=room_message_failed error=\"{}\"", e.what());
      enqueue(ws::text_of(ws::error_message("internal_error", "the server failed on this message")));
    }
    if (!closing_) do_read();
  }

  void enqueue(std::shared_ptr<const std::string> text) {
    if (closing_) return;
    if (queue_.size() >= limits_.max_queued) {
      // A member that cannot keep up is closed: its queue never grows past the bound.
      metrics_.viewers_closed_lagging.fetch_add(1, std::memory_order_relaxed);
      spdlog::info("event=room_member_closed reason=lagging queued={}", queue_.size());
      return close_now(kClosePolicy, "too many unread messages");
    }
    queue_.push_back(std::move(text));
    if (!writing_) do_write();
  }

  void do_write() {
    writing_ = true;
    ws_.text(true);
    ws_.async_write(net::buffer(*queue_.front()), beast::bind_front_handler(&RoomSession::on_write, this->shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t) {
    writing_ = false;
    if (ec) return fail(ec, "write");
    queue_.pop_front();
    if (!queue_.empty()) return do_write();
    if (closing_) do_close();
  }

  // Sends what is queued, then the close frame.
  void close_now(std::uint16_t code, std::string_view reason) {
    if (closing_) return;
    closing_ = true;
    close_reason_ = websocket::close_reason(static_cast<websocket::close_code>(code), beast::string_view(reason.data(), reason.size()));
    if (id_) {
      hub_->disconnect(*id_);
      id_.reset();
    }
    if (!writing_) return do_close();
    // The pending write may never finish (a member that stopped reading): give it a moment, then cut.
    timer_.expires_after(kCloseWait);
    timer_.async_wait([self = this->shared_from_this()](beast::error_code timer_ec) {
      if (!timer_ec && self->writing_) beast::get_lowest_layer(self->ws_).socket().close();
    });
  }

  void do_close() {
    if (close_sent_ || !ws_.is_open()) return;
    close_sent_ = true;
    timer_.cancel();
    ws_.async_close(close_reason_, [self = this->shared_from_this()](beast::error_code ec) {
      if (ec) self->fail(ec, "close");
    });
  }

  std::shared_ptr<RoomHub> hub_;
  http::Metrics& metrics_;
  const ChannelLimits limits_;
  const Identity who_;
  websocket::stream<Stream> ws_;
  net::steady_timer timer_;
  beast::flat_buffer buffer_;
  std::optional<std::int64_t> room_id_;
  std::optional<ConnectionId> id_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  bool writing_ = false;
  bool closing_ = false;
  bool close_sent_ = false;
  bool accepted_ = false;
  websocket::close_reason close_reason_;
};

template <class Stream>
void start(std::shared_ptr<RoomHub> hub, http::Metrics& metrics, const ChannelLimits& limits, std::any admitted, Stream&& stream,
           http::HttpRequest&& request) {
  Identity who = std::any_cast<Identity>(std::move(admitted));  // admit_with's, always an Identity
  std::make_shared<RoomSession<Stream>>(std::move(hub), metrics, limits, std::move(who), std::move(stream))->run(std::move(request));
}

}  // namespace

http::WebSocketHandlers room_websocket_handlers(std::shared_ptr<RoomHub> hub, http::Metrics& metrics, ChannelLimits limits,
                                                Identify identify) {
  http::WebSocketHandlers h;
  h.path = std::string(kLivePath);
  h.admit_with = [identify = std::move(identify)](const http::HttpRequest& r) -> std::expected<std::any, http::ApiResponse> {
    auto who = identify(r);
    if (!who) return std::unexpected(std::move(who.error()));
    return std::any(std::move(*who));
  };
  h.plain_admitted = [hub, &metrics, limits](beast::tcp_stream&& s, http::HttpRequest&& r, std::any who) {
    start(hub, metrics, limits, std::move(who), std::move(s), std::move(r));
  };
  h.tls_admitted = [hub, &metrics, limits](beast::ssl_stream<beast::tcp_stream>&& s, http::HttpRequest&& r, std::any who) {
    start(hub, metrics, limits, std::move(who), std::move(s), std::move(r));
  };
  return h;
}

}  // namespace fayin::rooms
