// One WebSocket viewer (Beast's chat-multi websocket_session): a read loop for control messages, a write
// queue of shared frame messages, and a seat on its thread's clock of its rate (ws/frame_clock.hpp), whose ticks
// ask the Playback what is due. Everything runs on the connection's thread (its strand, and the clock's ticks on
// the same single-threaded io_context); the hub only ever calls shut_down() and end_session(), which post onto it.
#include "ws/viewer_session.hpp"

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <deque>
#include <string>

#include "http/json_body.hpp"
#include "ws/frame_clock.hpp"
#include "ws/messages.hpp"
#include "ws/playback.hpp"

namespace fayin::ws {
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using nlohmann::json;

namespace {

// Control messages nest at most this deep (they are flat objects); deeper text is refused before parsing.
constexpr std::size_t kMaxControlDepth = 4;
// The kernel's send buffer of a viewer's socket. Left to autotuning it grows to megabytes, seconds of frames
// that a stalled viewer would appear to take; bounded, the send queue (and its drop rule) sees the stall.
// Linux doubles the value; 128 KiB is about 25 frames of the default head.
constexpr int kViewerSendBufferBytes = 128 * 1024;

// Replies waiting to be written; a viewer that sends faster than it reads is closed. (Frames are bounded by
// the drop rule, seek bursts by the keyframe interval, keyframes of a stalled viewer by the lag cut-off.)
constexpr std::size_t kMaxQueuedReplies = 64;
// A close that waits this long for a pending write (a viewer that stopped reading) cuts the connection.
constexpr auto kCloseWait = std::chrono::milliseconds(500);

// A client's number as a frame index, clamped before the cast (a double beyond size_t is undefined).
std::size_t frame_index(double value, std::size_t frame_count) {
  return static_cast<std::size_t>(std::clamp(value, 0.0, static_cast<double>(frame_count - 1)));
}

// The io_context a connection's executor runs on (http::Server gives each connection a strand of one).
net::io_context& io_context_of(const net::any_io_executor& executor) {
  if (const auto* strand = executor.target<net::strand<net::io_context::executor_type>>()) return strand->get_inner_executor().context();
  if (const auto* plain = executor.target<net::io_context::executor_type>()) return plain->context();
  throw std::logic_error("viewer: the connection's executor is not an io_context's");
}

template <class Stream>
class ViewerSession : public Viewer, public FrameTicked, public std::enable_shared_from_this<ViewerSession<Stream>> {
 public:
  ViewerSession(std::shared_ptr<StreamHub> hub, Stream&& stream, AdmittedSession session)
      : hub_(std::move(hub)),
        ws_(std::move(stream)),
        timer_(ws_.get_executor()),
        clocks_(FrameClocks::of(io_context_of(ws_.get_executor()))),
        session_(std::move(session)) {}

  ~ViewerSession() override {
    hub_->leave(this);
    if (!joined_) return;
    hub_->metrics().viewers_open.fetch_sub(1, std::memory_order_relaxed);
    hub_->metrics().connections_open.fetch_sub(1, std::memory_order_relaxed);
  }

  void run(http::HttpRequest request) {
    const ViewerLimits& limits = hub_->limits();
    beast::get_lowest_layer(ws_).expires_never();  // the websocket stream keeps its own timeouts
    websocket::stream_base::timeout timeouts{};
    timeouts.handshake_timeout = limits.handshake_timeout;
    timeouts.idle_timeout = limits.idle_timeout;
    timeouts.keep_alive_pings = true;
    ws_.set_option(timeouts);
    ws_.read_message_max(limits.message_bytes);
    // One frame, one WebSocket frame, one write: no fragmenting into 4 KiB pieces.
    ws_.auto_fragment(false);
    auto& socket = beast::get_lowest_layer(ws_).socket();
    beast::error_code ec;
    socket.set_option(net::ip::tcp::no_delay(true), ec);  // a frame waits for no ACK (Nagle) before it leaves
    socket.set_option(net::socket_base::send_buffer_size(kViewerSendBufferBytes), ec);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) { res.set(beast::http::field::server, "fayin"); }));
    ws_.async_accept(request, beast::bind_front_handler(&ViewerSession::on_accept, this->shared_from_this()));
  }

  void shut_down() override {
    net::post(ws_.get_executor(),
              [self = this->shared_from_this()] { self->close(websocket::close_code::going_away, "server shutting down"); });
  }

  void end_session() override {
    net::post(ws_.get_executor(), [self = this->shared_from_this()] {
      self->close(static_cast<websocket::close_code>(kCloseSessionEnded), "the session has ended; sign in again");
    });
  }

 private:
  void fail(beast::error_code ec, const char* what) {
    if (ec == net::error::operation_aborted || ec == websocket::error::closed) return;
    spdlog::debug("viewer: {}: {}", what, ec.message());
  }

  void on_accept(beast::error_code ec) {
    if (ec) return fail(ec, "accept");
    if (!hub_->join(this, this->weak_from_this(), session_)) return close(websocket::close_code::going_away, "server shutting down");
    hub_->metrics().viewers_open.fetch_add(1, std::memory_order_relaxed);
    hub_->metrics().connections_open.fetch_add(1, std::memory_order_relaxed);
    joined_ = true;
    do_read();
  }

  void do_read() { ws_.async_read(buffer_, beast::bind_front_handler(&ViewerSession::on_read, this->shared_from_this())); }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      FrameClocks::leave(*this);
      timer_.cancel();
      return fail(ec, "read");
    }
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    // Nothing escapes an Asio handler: a control message that throws is answered, not fatal.
    try {
      if (!ws_.got_text())
        enqueue_text(error_message("bad_message", "control messages are JSON text; binary messages are not accepted"));
      else
        handle(text);
    } catch (const std::exception& e) {
      spdlog::error("event=viewer_message_failed error=\"{}\"", e.what());
      enqueue_text(error_message("internal_error", "the server failed on this control message"));
    }
    if (!closing_) do_read();
  }

  void handle(const std::string& text) {
    if (http::find_nesting_over(text, kMaxControlDepth))
      return enqueue_text(error_message("bad_message", "control message nested deeper than " + std::to_string(kMaxControlDepth)));
    json m = json::parse(text, nullptr, false);
    if (m.is_discarded() || !m.is_object() || !m.contains("type") || !m["type"].is_string())
      return enqueue_text(error_message("bad_message", "a control message is a JSON object with a string 'type'"));
    const std::string type = m["type"];
    const auto now = Playback::Clock::now();
    auto number = [&m](const char* key, double fallback) -> std::optional<double> {
      if (!m.contains(key)) return fallback;
      if (!m[key].is_number()) return std::nullopt;
      return m[key].get<double>();
    };
    if (type == "play") {
      if (!m.contains("clip") || !m["clip"].is_string())
        return enqueue_text(error_message("bad_message", "play: 'clip' (a clip id) is required"));
      const std::string id = m["clip"];
      auto clip = hub_->cache().find(id);
      if (clip && clip->frame_count == 0) return enqueue_text(error_message("empty_clip", "play: clip '" + id + "' has no frames"));
      if (!clip)
        return enqueue_text(
            error_message("clip_not_found", "play: clip '" + id.substr(0, 64) + "' is not in the cache; POST /api/v1/clips first"));
      const auto speed = number("speed", 1.0);
      const auto from = number("frame", 0.0);
      if (!speed || !(*speed >= kMinSpeed && *speed <= kMaxSpeed))
        return enqueue_text(error_message("bad_message", "play: 'speed' must be a number in [0.05, 4]"));
      if (!from || !(*from >= 0)) return enqueue_text(error_message("bad_message", "play: 'frame' must be a number >= 0"));
      if (m.contains("loop") && !m["loop"].is_boolean())
        return enqueue_text(error_message("bad_message", "play: 'loop' must be true or false"));
      drop_queued_frames();
      last_on_time_ = now;
      const std::size_t frame = frame_index(*from, clip->frame_count);
      playback_.play(clip, *speed, m.value("loop", false), frame, on_clock(clip->request.fps * *speed, now));
      enqueue_text({{"type", "playing"},
                    {"clip", clip->id},
                    {"frames", clip->frame_count},
                    {"fps", clip->request.fps},
                    {"speed", playback_.speed()},
                    {"loop", playback_.loop()},
                    {"frame", frame},
                    {"keyframe_interval", clip->keyframe_interval},
                    {"vertex_count", clip->head->layout.vertex_count},
                    {"duration_ms", clip->timeline.duration_s * 1000.0}});
    } else if (type == "pause") {
      playback_.pause(now);
      enqueue_text({{"type", "paused"}, {"frame", playback_.next_frame()}});
    } else if (type == "resume") {
      last_on_time_ = now;
      playback_.resume(playback_.paused() ? on_clock(rate(), now) : now);
      enqueue_text({{"type", "resumed"}, {"frame", playback_.next_frame()}});
    } else if (type == "seek") {
      const auto frame = number("frame", -1.0);
      if (!playback_.clip()) return enqueue_text(error_message("not_playing", "seek: no clip is playing"));
      if (!frame || !(*frame >= 0)) return enqueue_text(error_message("bad_message", "seek: 'frame' must be a number >= 0"));
      drop_queued_frames();
      last_on_time_ = now;
      const std::size_t target = frame_index(*frame, playback_.clip()->frame_count);
      playback_.seek(target, on_clock(rate(), now));
      enqueue_text({{"type", "seeked"}, {"frame", target}});
    } else if (type == "speed") {
      const auto speed = number("speed", -1.0);
      if (!speed || !(*speed >= kMinSpeed && *speed <= kMaxSpeed))
        return enqueue_text(error_message("bad_message", "speed: 'speed' must be a number in [0.05, 4]"));
      playback_.set_speed(*speed, playback_.clip() ? on_clock(playback_.clip()->request.fps * *speed, now) : now);
      enqueue_text({{"type", "speed"}, {"speed", playback_.speed()}});
    } else if (type == "loop") {
      if (!m.contains("on") || !m["on"].is_boolean()) return enqueue_text(error_message("bad_message", "loop: 'on' must be true or false"));
      playback_.set_loop(m["on"].get<bool>());
      enqueue_text({{"type", "loop"}, {"on", playback_.loop()}});
    } else if (type == "stop") {
      drop_queued_frames();
      playback_.stop();
      enqueue_text({{"type", "stopped"}});
    } else {
      return enqueue_text(error_message("bad_message", "unknown control message type '" + type.substr(0, 32) + "'"));
    }
    schedule(now);
  }

  // The frames per second the playing clip's frames are due at.
  double rate() const { return playback_.clip()->request.fps * playback_.speed(); }

  // Seats the viewer on its thread's clock of rate_hz (a seated viewer keeps its seat) and gives the time to
  // anchor its frames at: the clock's last tick, so that its frames fall on the clock's ticks.
  Playback::Clock::time_point on_clock(double rate_hz, Playback::Clock::time_point now) {
    return clocks_.join(this->shared_from_this(), rate_hz, now);
  }

  // Frames not yet written belong to what played before this command; the viewer no longer wants them.
  void drop_queued_frames() {
    // The front message is being written when writing_: it stays.
    const auto first = queue_.begin() + (writing_ && !queue_.empty() ? 1 : 0);
    queue_.erase(std::remove_if(first, queue_.end(), [](const Outgoing& o) { return o.binary; }), queue_.end());
    queued_frames_ = 0;
    for (const Outgoing& o : queue_) queued_frames_ += o.binary ? 1 : 0;
  }

  // After a command: what is due now (a play's or seek's frames up to its target) goes at once; a playing
  // viewer keeps its seat on its rate's clock for the rest, and so does a paused one whose seek's frames are not
  // all made yet (a clip still being made); any other leaves it.
  void schedule(Playback::Clock::time_point now) {
    const auto next = playback_.next_time();
    if (next && *next <= now) send_due(now, now);
    if (!on_the_clock()) return FrameClocks::leave(*this);
    on_clock(rate(), now);
  }

  bool on_the_clock() const { return !closing_ && (playback_.playing() || playback_.flushing()); }

  // A tick of the clock the viewer sits on (on this connection's thread).
  void on_tick(Playback::Clock::time_point due, Playback::Clock::time_point now) override {
    if (!closing_) send_due(due, now);
    if (!on_the_clock()) FrameClocks::leave(*this);
  }

  // Queues the frames due by `due`; now: the time, for the lag rules.
  void send_due(Playback::Clock::time_point due_by, Playback::Clock::time_point now) {
    if (writing_ && now - write_started_ > hub_->limits().max_lag) return drop_lagging();
    const std::size_t limit = hub_->limits().max_queued_frames;
    Playback::Due due = playback_.advance(due_by, queued_frames_ < limit ? limit - queued_frames_ : 0);
    // Counted only when there is something to count: both network threads share the counter's cache line.
    if (due.dropped > 0) hub_->metrics().frames_dropped.fetch_add(due.dropped, std::memory_order_relaxed);
    // A viewer that has lost every delta for max_lag cannot keep up: close it rather than feed it keyframes.
    if (due.dropped == 0)
      last_on_time_ = now;
    else if (now - last_on_time_ > hub_->limits().max_lag)
      return drop_lagging();
    for (auto& f : due.frames) enqueue({std::move(f), true});
    if (due.ended) enqueue_text({{"type", "ended"}, {"clip", playback_.clip()->id}});
  }

  // A viewer whose write has been pending for max_lag cannot take even a close frame: cut the connection.
  void drop_lagging() {
    hub_->metrics().viewers_closed_lagging.fetch_add(1, std::memory_order_relaxed);
    spdlog::info("event=viewer_closed reason=lagging max_lag_ms={}", hub_->limits().max_lag.count());
    closing_ = true;
    FrameClocks::leave(*this);
    timer_.cancel();
    beast::get_lowest_layer(ws_).socket().close();
  }

  struct Outgoing {
    std::shared_ptr<const std::string> message;
    bool binary = false;
  };

  void enqueue_text(const json& j) { enqueue({ws::text_of(j), false}); }

  void enqueue(Outgoing o) {
    if (closing_) return;
    if (!o.binary && queue_.size() - queued_frames_ >= kMaxQueuedReplies) {
      hub_->metrics().viewers_closed_lagging.fetch_add(1, std::memory_order_relaxed);
      return close(websocket::close_code::policy_error, "too many unread messages");
    }
    queued_frames_ += o.binary ? 1 : 0;
    queue_.push_back(std::move(o));
    if (!writing_) do_write();
  }

  void do_write() {
    writing_ = true;
    write_started_ = Playback::Clock::now();
    const Outgoing& o = queue_.front();
    ws_.binary(o.binary);
    ws_.async_write(net::buffer(*o.message), beast::bind_front_handler(&ViewerSession::on_write, this->shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t bytes) {
    writing_ = false;
    if (ec) {
      FrameClocks::leave(*this);
      timer_.cancel();
      return fail(ec, "write");
    }
    if (queue_.front().binary) {
      --queued_frames_;
      hub_->metrics().frames_sent.fetch_add(1, std::memory_order_relaxed);
      hub_->metrics().bytes_sent.fetch_add(bytes, std::memory_order_relaxed);
    }
    queue_.pop_front();
    if (closing_) return do_close();
    if (!queue_.empty()) do_write();
  }

  void close(websocket::close_code code, const char* reason) {
    if (closing_) return;
    closing_ = true;
    close_reason_ = websocket::close_reason(code, reason);
    FrameClocks::leave(*this);
    timer_.cancel();
    if (!writing_) return do_close();
    // The pending write may never finish (a viewer that stopped reading): give it a moment, then cut.
    timer_.expires_after(kCloseWait);
    timer_.async_wait([self = this->shared_from_this()](beast::error_code ec) {
      if (!ec && self->writing_) beast::get_lowest_layer(self->ws_).socket().close();
    });
  }

  void do_close() {
    if (close_sent_ || !ws_.is_open()) return;
    close_sent_ = true;
    ws_.async_close(close_reason_, [self = this->shared_from_this()](beast::error_code ec) {
      if (ec) self->fail(ec, "close");
    });
  }

  std::shared_ptr<StreamHub> hub_;
  websocket::stream<Stream> ws_;
  net::steady_timer timer_;  // the close wait only: frames are paced by clocks_
  FrameClocks& clocks_;      // this thread's clocks
  beast::flat_buffer buffer_;
  Playback playback_;
  std::deque<Outgoing> queue_;
  std::size_t queued_frames_ = 0;
  bool writing_ = false;
  Playback::Clock::time_point write_started_;
  Playback::Clock::time_point last_on_time_;  // the last tick at which nothing was dropped
  bool closing_ = false;
  bool close_sent_ = false;
  bool joined_ = false;
  websocket::close_reason close_reason_;
  const AdmittedSession session_;  // the sign-in session it was admitted with
};

}  // namespace

void start_viewer(std::shared_ptr<StreamHub> hub, beast::tcp_stream&& stream, http::HttpRequest&& request, AdmittedSession session) {
  std::make_shared<ViewerSession<beast::tcp_stream>>(std::move(hub), std::move(stream), std::move(session))->run(std::move(request));
}

void start_viewer(std::shared_ptr<StreamHub> hub, beast::ssl_stream<beast::tcp_stream>&& stream, http::HttpRequest&& request,
                  AdmittedSession session) {
  std::make_shared<ViewerSession<beast::ssl_stream<beast::tcp_stream>>>(std::move(hub), std::move(stream), std::move(session))
      ->run(std::move(request));
}

namespace {

// What admit_with found, when it found a session (a std::any of another type, or none: no session to check).
AdmittedSession admitted_session(const std::any& admitted) {
  if (const auto* session = std::any_cast<AdmittedSession>(&admitted)) return *session;
  return {};
}

}  // namespace

http::WebSocketHandlers websocket_handlers(std::shared_ptr<StreamHub> hub) {
  http::WebSocketHandlers h;
  h.plain = [hub](beast::tcp_stream&& s, http::HttpRequest&& r) { start_viewer(hub, std::move(s), std::move(r)); };
  h.tls = [hub](beast::ssl_stream<beast::tcp_stream>&& s, http::HttpRequest&& r) { start_viewer(hub, std::move(s), std::move(r)); };
  h.plain_admitted = [hub](beast::tcp_stream&& s, http::HttpRequest&& r, std::any admitted) {
    start_viewer(hub, std::move(s), std::move(r), admitted_session(admitted));
  };
  h.tls_admitted = [hub](beast::ssl_stream<beast::tcp_stream>&& s, http::HttpRequest&& r, std::any admitted) {
    start_viewer(hub, std::move(s), std::move(r), admitted_session(admitted));
  };
  return h;
}

}  // namespace fayin::ws
